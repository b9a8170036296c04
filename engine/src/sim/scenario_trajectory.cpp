// Scenario loading: the trajectory section: formulas, segments, CSV files (ScenarioLoader, scenario_loader.hpp).
#include "scenario_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "kbc/predictors/oracle.hpp"
#include "kbc/sim/nominal_prior.hpp"
#include "registry_internal.hpp"
#include "trajectory_segments.hpp"

namespace kbc::sim::detail {

void ScenarioLoader::trajectory(const YAML::Node& node) {
  if (node.IsMap() && !Reader::get(node, "type") && out_.subsystem && out_.subsystem->axes() > 1) {
    if (!in_.check_open_map(node, "trajectory")) return;
    std::vector<FormulaSpec> specs;
    std::vector<std::shared_ptr<const Trajectory>> parts;  // per axis, where some axis has segments
    bool ok = true;
    for (int a = 0; a < axes(); ++a) {
      const std::string name = out_.subsystem->axis_name(a);
      auto axis = Reader::get(node, name);
      if (!axis) {
        in_.error(node, "trajectory: missing the trajectory of axis '" + name + "'");
        ok = false;
        continue;
      }
      if (is_segments(*axis)) {
        parts.resize(static_cast<std::size_t>(axes()));
        if (!(parts[static_cast<std::size_t>(a)] = read_segments(in_, *axis, "trajectory." + name, out_.sample_time)))
          ok = false;
        specs.emplace_back();
        continue;
      }
      auto spec = formula(*axis, "trajectory." + name);
      if (spec) specs.push_back(*spec);
      else ok = false;
      trajectory_where_.push_back(in_.where(*axis));
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      bool known = false;
      for (int a = 0; a < axes(); ++a) known = known || it->first.Scalar() == out_.subsystem->axis_name(a);
      if (known) continue;
      std::vector<std::string> axis_names;
      for (int a = 0; a < axes(); ++a) axis_names.push_back(out_.subsystem->axis_name(a));
      in_.error(it->first, "trajectory: the subsystem has no axis '" + it->first.Scalar() + "'" +
                               yaml::did_you_mean(it->first.Scalar(), axis_names));
      ok = false;
    }
    if (ok && !parts.empty()) {
      for (std::size_t a = 0; a < parts.size(); ++a)
        if (!parts[a])
          parts[a] = std::make_shared<FormulaTrajectory>(std::vector<FormulaSpec>{specs[a]}, out_.sample_time);
      out_.trajectory = std::make_shared<AxesTrajectory>(std::move(parts));
    } else if (ok) {
      out_.trajectory = std::make_shared<FormulaTrajectory>(specs, out_.sample_time);
    }
    return;
  }
  if (!node.IsMap() || !Reader::get(node, "type")) {
    in_.error(node, "trajectory must be a map with a 'type' (step, ramp, parabola, sine, segments or csv)" +
                        std::string(axes() > 1 ? ", or one such map per axis name" : ""));
    return;
  }
  trajectory_where_.assign(static_cast<std::size_t>(axes()), in_.where(node));
  if (Reader::get(node, "type")->Scalar() == "csv") return csv(node);
  if (is_segments(node)) {
    out_.trajectory = read_segments(in_, node, "trajectory", out_.sample_time);
    return;
  }
  if (auto spec = formula(node, "trajectory"))
    out_.trajectory = std::make_shared<FormulaTrajectory>(std::vector<FormulaSpec>(axes(), *spec), out_.sample_time);
}

std::optional<FormulaSpec> ScenarioLoader::formula(const YAML::Node& node, const std::string& what) {
  if (!node.IsMap() || !Reader::get(node, "type")) {
    in_.error(node, what + " must be a map with a 'type' (step, ramp, parabola, sine or segments)");
    return std::nullopt;
  }
  auto type = type_of(node, what, {"step", "ramp", "parabola", "sine", "segments", "csv"});
  if (!type) return std::nullopt;
  if (*type == "csv") {
    in_.error(node, what + ": a CSV trajectory covers all axes (one column each)");
    return std::nullopt;
  }
  using Shape = FormulaSpec::Shape;
  FormulaSpec s;
  bool ok = true;
  if (*type == "sine") {
    s.type = Shape::sine;
    ok = in_.check_map(node, what, {"type", "amplitude", "period"}, {"offset", "phase"});
  } else if (*type == "step") {
    s.type = Shape::step;
    ok = in_.check_map(node, what, {"type", "amplitude"}, {"period", "offset", "start"});
  } else if (*type == "ramp") {
    s.type = Shape::ramp;
    ok = in_.check_map(node, what, {"type", "slope"}, {"offset", "start"});
  } else {
    s.type = Shape::parabola;
    ok = in_.check_map(node, what, {"type", "coefficient"}, {"offset", "start"});
  }
  s.amplitude = number_or(node, "amplitude", 0, what);
  s.period = number_or(node, "period", 0, what);
  s.offset = number_or(node, "offset", 0, what);
  s.slope = number_or(node, "slope", 0, what);
  s.coefficient = number_or(node, "coefficient", 0, what);
  s.start = number_or(node, "start", 0, what);
  s.phase = number_or(node, "phase", 0, what);
  if (auto p = Reader::get(node, "period"); p && !(s.period > 0)) {
    in_.error(*p, what + ".period must be greater than 0");
    ok = false;
  }
  if (!ok) return std::nullopt;
  return s;
}

bool ScenarioLoader::is_segments(const YAML::Node& node) {
  auto t = node.IsMap() ? Reader::get(node, "type") : std::nullopt;
  return t && t->IsScalar() && t->Scalar() == "segments";
}

void ScenarioLoader::csv(const YAML::Node& node) {
  if (!in_.check_map(node, "trajectory", {"type", "path"}, {})) return;
  const YAML::Node path_node = *Reader::get(node, "path");
  const auto named = named_file(path_node, "trajectory.path", "CSV file", "trajectory file");
  if (!named) return;
  const std::string& path = *named;
  if (!out_.subsystem) return;  // its axes name the columns; what is wrong with the plant is reported
  std::vector<std::string> names;
  for (int a = 0; a < axes(); ++a) names.push_back(out_.subsystem->axis_name(a));
  out_.trajectory = read_csv_trajectory(path, names, out_.sample_time, in_.diagnostics());
  csv_where_ = in_.where(node);
  csv_path_ = path;
}
}  // namespace kbc::sim::detail
