// Scenario loading: strict keys, located errors, relative paths resolved against the scenario file.
#include "kbc/sim/scenario.hpp"
#include "registry_internal.hpp"
#include "trajectory_segments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kbc/predictors/oracle.hpp"
#include "kbc/sim/nominal_prior.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::sim {

namespace {

namespace fs = std::filesystem;
using yaml::Reader;

std::string resolve(const std::string& scenario_file, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return relative;
  return (fs::path(scenario_file).parent_path() / p).lexically_normal().string();
}

// A path written in the scenario file is relative to that file; one given on the command line (--set, --grid)
// is relative to the current directory, as a path typed in a shell is.
std::string resolve(const Reader& in, const YAML::Node& written, const std::string& scenario_file,
                    const std::string& relative) {
  return on_command_line(in.where(written)) ? relative : resolve(scenario_file, relative);
}

class ScenarioLoader {
 public:
  ScenarioLoader(Reader& in, Scenario& out) : in_(in), out_(out) {}

  void load(const YAML::Node& root) {
    if (looks_like_rule_file(root)) return;
    in_.check_map(root, "scenario", {"steps", "plant", "servo", "trajectory", "predictor", "controller"},
                  {"name", "description", "sample_time", "faults", "sensor"});
    if (!root.IsMap()) return;
    out_.name = fs::path(out_.file).stem().string();
    if (auto v = Reader::get(root, "name")) {
      out_.name = in_.text(*v, "name").value_or(out_.name);
      const auto control = [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; };
      if (std::any_of(out_.name.begin(), out_.name.end(), control))
        in_.warning(*v, "name contains a control character (a newline, a tab, ...); the plots show it as a space");
    }
    if (auto v = Reader::get(root, "description")) out_.description = in_.text(*v, "description").value_or("");
    if (auto v = Reader::get(root, "steps")) {
      auto steps = in_.integer(*v, "steps");
      if (steps && (*steps < 1 || *steps > max_scenario_steps))
        in_.error(*v, "steps must be between 1 and " + std::to_string(max_scenario_steps));
      else if (steps) out_.steps = *steps;
    }
    if (auto v = Reader::get(root, "sample_time")) {
      auto dt = in_.number(*v, "sample_time");
      if (dt && !(*dt > 0)) in_.error(*v, "sample_time must be greater than 0");
      else if (dt) out_.sample_time = *dt;
    }
    const auto plant = Reader::get(root, "plant");
    const auto servo = Reader::get(root, "servo");
    const auto sensor = Reader::get(root, "sensor");
    if (plant && servo) subsystem(*plant, *servo, sensor ? &*sensor : nullptr);
    if (auto v = Reader::get(root, "predictor")) predictor(*v);
    if (auto v = Reader::get(root, "trajectory")) trajectory(*v);
    if (auto v = Reader::get(root, "controller")) controller(*v);
    if (auto v = Reader::get(root, "faults")) faults(*v);
  }

  void faults(const YAML::Node& node) {
    if (!node.IsSequence()) {
      in_.error(node, "faults must be a list of {kind, from, to, axis, value}");
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!in_.check_map(*it, "fault", {"kind", "from", "to"}, {"axis", "value", "low", "high"})) continue;
      FaultSpec f;
      auto kind = in_.text(*Reader::get(*it, "kind"), "fault kind");
      const auto parsed = kind ? parse_fault_kind(*kind) : std::nullopt;
      if (kind && !parsed) {
        in_.error(*Reader::get(*it, "kind"),
                  "unknown fault kind '" + *kind + "'" + yaml::did_you_mean(*kind, fault_kind_names()));
        continue;
      }
      if (!parsed) continue;
      f.kind = *parsed;
      auto from = in_.integer(*Reader::get(*it, "from"), "fault from");
      auto to = in_.integer(*Reader::get(*it, "to"), "fault to");
      if (!from || !to) continue;
      if (*from < 0 || *to <= *from) {
        in_.error(*it, "a fault needs 0 <= from < to");
        continue;
      }
      f.from = *from;
      f.to = *to;
      if (auto a = Reader::get(*it, "axis")) {
        auto v = in_.integer(*a, "fault axis");
        if (v && (*v < 0 || *v >= axes())) {
          in_.error(*a, "fault axis out of range");
          continue;
        }
        f.axis = static_cast<int>(v.value_or(-1));
      }
      if (auto v = Reader::get(*it, "value")) {
        f.has_value = true;
        f.value = in_.number(*v, "fault value").value_or(f.value);
      }
      if (fault_bounds(*it, f)) out_.faults.push_back(f);
    }
  }

  // The keys each sensor fault needs: sensor_bias a value, sensor_saturate low < high, no other kind
  // low or high.
  bool fault_bounds(const YAML::Node& node, FaultSpec& f) {
    const std::string name = to_string(f.kind);
    const auto low = Reader::get(node, "low"), high = Reader::get(node, "high");
    if (f.kind != FaultKind::sensor_saturate) {
      if (low || high) {
        in_.error(low ? *low : *high, "fault " + name + " takes no low or high (sensor_saturate does)");
        return false;
      }
      if (f.kind == FaultKind::sensor_bias && !f.has_value) {
        in_.error(node, "fault sensor_bias needs a value: the offset added to the measurement");
        return false;
      }
      return true;
    }
    if (f.has_value) {
      in_.error(*Reader::get(node, "value"), "fault sensor_saturate takes low and high, not a value");
      return false;
    }
    if (!low || !high) {
      in_.error(node, "fault sensor_saturate needs low and high: the range the reading is clamped to");
      return false;
    }
    auto l = in_.number(*low, "fault low"), h = in_.number(*high, "fault high");
    if (!l || !h) return false;
    if (!(*l < *h)) {
      in_.error(*low, "fault sensor_saturate needs low < high");
      return false;
    }
    f.low = *l;
    f.high = *h;
    return true;
  }

 private:
  // `kbc validate` reads a file as a rule base only when a line starts with `rules:`; a rule file
  // without one would otherwise get a list of every scenario key as missing.
  bool looks_like_rule_file(const YAML::Node& root) {
    if (!root.IsMap() || Reader::get(root, "steps") || Reader::get(root, "controller")) return false;
    for (const char* key : {"rules", "kbc", "templates", "functions", "groups", "require"}) {
      if (!Reader::get(root, key)) continue;
      in_.error(root, std::string("this looks like a rule file (it has '") + key +
                          "'), but it has no top-level 'rules:' line, so it was read as a scenario;"
                          " a rule file needs its list of rules under 'rules:' at the start of a line");
      return true;
    }
    return false;
  }

  // A file the scenario refers to must exist and be readable. It is reported at the reference, as
  // missing input (exit 66): the scenario names it, but the fault may be elsewhere.
  bool readable(const std::string& path, const YAML::Node& reference, const std::string& what) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    std::string why;
    if (!fs::exists(status)) why = "no such file";
    else if (fs::is_directory(status)) why = "it is a directory";
    else if (!fs::is_regular_file(status)) why = "it is not a regular file";  // a device may never end
    else if (!std::ifstream(path)) why = "permission denied or unreadable";
    if (why.empty()) return true;
    const std::string written = reference.IsScalar() ? reference.Scalar() : path;
    in_.diagnostics().missing_input(in_.where(reference), "cannot open " + what + " '" + written + "'" +
                                                              (written == path ? "" : " (" + path + ")") + ": " + why);
    return false;
  }

  std::optional<std::string> type_of(const YAML::Node& node, const std::string& what,
                                     const std::vector<std::string>& known) {
    auto t = Reader::get(node, "type");
    if (!node.IsMap() || !t) return std::nullopt;  // check_map reports it
    auto type = in_.text(*t, what + ".type");
    if (!type) return std::nullopt;
    if (std::find(known.begin(), known.end(), *type) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      in_.error(*t,
                what + ": unknown type '" + *type + "'" + yaml::did_you_mean(*type, known) + " (known: " + list + ")");
      return std::nullopt;
    }
    return type;
  }

  double number_or(const YAML::Node& map, const char* key, double fallback, const std::string& what) {
    if (auto v = Reader::get(map, key)) return in_.number(*v, what + "." + key).value_or(fallback);
    return fallback;
  }

  void subsystem(const YAML::Node& plant, const YAML::Node& servo, const YAML::Node* sensor) {
    if (!plant.IsMap()) {
      in_.error(plant, "plant must be a map with a 'type'");
      return;
    }
    if (!Reader::get(plant, "type")) {
      in_.error(plant, "plant: missing required key 'type'");
      return;
    }
    auto plant_type = type_of(plant, "plant", plant_types());
    if (!servo.IsMap()) {
      in_.error(servo, "servo must be a map with a 'type'");
      return;
    }
    if (!Reader::get(servo, "type")) {
      in_.error(servo, "servo: missing required key 'type'");
      return;
    }
    auto servo_type = type_of(servo, "servo", servo_types());
    if (!plant_type || !servo_type) return;
    plant_type_ = *plant_type;
    servo_type_ = *servo_type;
    const std::optional<PlantType> entry = find_plant(*plant_type);
    if (!entry) return;
    if (std::find(entry->servos.begin(), entry->servos.end(), *servo_type) == entry->servos.end()) {
      std::string takes;
      for (const auto& s : entry->servos) takes += (takes.empty() ? "" : " or ") + s;
      in_.error(*Reader::get(servo, "type"), "servo type '" + *servo_type + "' does not fit plant type '" +
                                                 *plant_type + "' (" + *plant_type + " takes " + takes + ")");
      return;
    }
    const ConfigNode plant_node = view(in_, plant), servo_node = view(in_, servo);
    const std::optional<ConfigNode> sensor_node = sensor ? std::optional<ConfigNode>(view(in_, *sensor)) : std::nullopt;
    try {
      out_.subsystem = entry->make(
          {plant_node, servo_node, sensor_node ? &*sensor_node : nullptr, out_.sample_time, out_.steps, out_.file});
    } catch (const std::exception& e) {  // a host's factory
      in_.error(plant, std::string("plant: ") + e.what());
    }
    out_.plant_where = in_.where(plant);
  }

  void predictor(const YAML::Node& node) {
    if (auto t = node.IsMap() ? Reader::get(node, "type") : std::nullopt; t && t->IsScalar())
      if (auto factory = find_predictor(t->Scalar())) return registered_predictor(node, t->Scalar(), *factory);
    const bool keys_ok = in_.check_map(
        node, "predictor", {"type"},
        {"horizon",          "output_order",   "input_order", "delay",           "forgetting",   "initial_covariance",
         "covariance_limit", "iteration",      "warmup",      "trust_ratio",     "trust_window", "outlier_gate",
         "outlier_limit",    "stale_gate",     "coupling",    "offset",          "model",        "trust",
         "trust_samples",    "trust_variance", "prior",       "prior_covariance"});
    auto type = type_of(node, "predictor", predictor_types());  // a mistyped host type gets its did-you-mean too
    if (!type || !keys_ok) return;
    PredictorSpec& p = out_.predictor;
    p.type = *type;
    auto int_in = [&](const char* key, int low, int high, int& target) {
      auto v = Reader::get(node, key);
      if (!v) return;
      auto i = in_.integer(*v, std::string("predictor.") + key);
      if (!i) return;
      if (*i < low || *i > high)
        in_.error(*v, std::string("predictor.") + key + " must be between " + std::to_string(low) + " and " +
                          std::to_string(high));
      else target = static_cast<int>(*i);
    };
    int_in("horizon", 1, 8, p.horizon);
    SelfTuningOptions& st = p.self_tuning;
    int_in("output_order", 1, 6, st.output_order);
    int_in("input_order", 1, 6, st.input_order);
    int_in("delay", 1, 4, st.delay);
    int_in("warmup", 1, 1000000, st.warmup);
    st.horizon = p.horizon;
    if (st.output_order + st.input_order > max_rls_parameters)
      in_.error(node, "predictor: output_order + input_order must be at most " + std::to_string(max_rls_parameters));
    if (st.delay > p.horizon)
      in_.error(node, "predictor: delay " + std::to_string(st.delay) + " exceeds horizon " + std::to_string(p.horizon) +
                          "; the reference chosen now would not reach the predicted output");
    auto positive = [&](const char* key, double& target, double high) {
      auto v = Reader::get(node, key);
      if (!v) return;
      auto x = in_.number(*v, std::string("predictor.") + key);
      if (x && (!(*x > 0) || *x > high)) in_.error(*v, std::string("predictor.") + key + " is out of range");
      else if (x) target = *x;
    };
    positive("forgetting", st.rls.forgetting, 1.0);
    positive("initial_covariance", st.rls.initial_covariance, 1e12);
    positive("covariance_limit", st.rls.covariance_limit, 1e15);
    positive("trust_ratio", st.trust_ratio, 1e6);
    positive("trust_window", st.trust_window, 1.0);
    positive("trust_variance", st.trust_variance, 1e12);
    positive("prior_covariance", st.prior_covariance, 1e12);
    if (st.trust_window >= 1.0)
      in_.error(*Reader::get(node, "trust_window"),
                "predictor.trust_window must be below 1 (a window of weight 1 never forgets)");
    if (auto v = Reader::get(node, "outlier_gate")) {  // 0: off
      auto x = in_.number(*v, "predictor.outlier_gate");
      if (x && (!(*x >= 0) || *x > 1e6))
        in_.error(*v, "predictor.outlier_gate must be 0 (off) or up to 1e6 RMS errors");
      else if (x) st.outlier_gate = *x;
    }
    int_in("outlier_limit", 0, 1000000, st.outlier_limit);
    int_in("trust_samples", 0, max_trust_samples, st.trust_samples);
    if (auto t = Reader::get(node, "trust")) {
      auto s = in_.text(*t, "predictor.trust");
      if (s && *s == "window") st.trust = TrustRule::window;
      else if (s && *s == "naive") st.trust = TrustRule::naive;
      else if (s)
        in_.error(
            *t,
            "predictor.trust must be 'window' (the model now against the servo) or 'naive' (against X(k+1) = X(k))");
    }
    if (auto g = Reader::get(node, "stale_gate"))
      st.stale_gate = in_.boolean(*g, "predictor.stale_gate").value_or(true);
    if (auto c = Reader::get(node, "coupling")) st.coupling = in_.boolean(*c, "predictor.coupling").value_or(false);
    if (auto o = Reader::get(node, "offset")) st.offset = in_.boolean(*o, "predictor.offset").value_or(false);
    if (st.output_order + st.input_order * (st.coupling ? axes() : 1) + (st.offset ? 1 : 0) > max_rls_parameters)
      in_.error(node, "predictor: output_order + input_order (x axes with coupling) + offset must be at most " +
                          std::to_string(max_rls_parameters) + " parameters");
    if (auto it = Reader::get(node, "iteration")) {
      auto s = in_.text(*it, "predictor.iteration");
      if (s && *s == "affine") st.iteration = IterationRule::affine;
      else if (s && *s == "eq6") st.iteration = IterationRule::eq6;
      else if (s)
        in_.error(*it, "predictor.iteration must be 'affine' (exact increment) or 'eq6' (the paper's eq. (6))");
    }
    if (auto m = Reader::get(node, "model")) {
      auto s = in_.text(*m, "predictor.model");
      if (s && *s == "positional") st.model = ModelForm::positional;
      else if (s && *s == "incremental") st.model = ModelForm::incremental;
      else if (s)
        in_.error(*m, "predictor.model must be 'positional' (ARX in X, Xr) or 'incremental' (ARX in their increments)");
    }
    if (auto v = Reader::get(node, "prior")) prior(*v, st);  // after the orders: they fix its size
  }

  // predictor.prior: `nominal`; a list of numbers (every axis's θ(0)); a list of such lists, one per axis;
  // or a map from axis names to lists or `nominal`. Every problem is reported at its node.
  void prior(const YAML::Node& node, SelfTuningOptions& st) {
    if (!out_.subsystem) return;  // the plant's problems are reported
    const int n = self_tuning_parameters(axes(), st);
    const std::string layout = "output_order " + std::to_string(st.output_order) + " + input_order " +
                               std::to_string(st.input_order) + (st.coupling ? " x " + std::to_string(axes()) : "") +
                               (st.offset ? " + offset" : "");
    std::optional<NominalPrior> nominal;  // computed once, for every `nominal` of the node
    auto one = [&](const YAML::Node& value, const std::string& what, int axis) -> std::optional<std::vector<double>> {
      if (value.IsScalar() && value.Scalar() == "nominal") {
        if (!nominal) nominal = nominal_prior(*out_.subsystem, st);
        if (!nominal->known) {
          in_.error(value, what + ": nominal is not known for plant '" + plant_type_ + "' with servo '" + servo_type_ +
                               "': " + nominal->error);
          return std::nullopt;
        }
        if (nominal->theta.empty()) {
          in_.error(value, what + ": nominal: " + nominal->error);
          return std::nullopt;
        }
        return nominal->theta[static_cast<std::size_t>(std::max(axis, 0))];
      }
      if (value.IsScalar() && !yaml::parse_finite_number(value.Scalar())) {
        in_.error(value, what + " must be 'nominal' or a list of numbers, got " + yaml::describe(value) +
                             yaml::did_you_mean(value.Scalar(), {"nominal"}));
        return std::nullopt;
      }
      auto theta = in_.numbers(value, what);
      if (!theta) return std::nullopt;
      if (theta->size() != static_cast<std::size_t>(n)) {
        in_.error(value, what + " has " + std::to_string(theta->size()) + " numbers; the model has " +
                             std::to_string(n) + " parameters (" + layout + ")");
        return std::nullopt;
      }
      return theta;
    };
    std::vector<std::vector<double>> models;
    bool ok = true;
    // A list holding lists or `nominal` is one model per axis; any other list is one model.
    const bool list_of_numbers = node.IsSequence() && std::none_of(node.begin(), node.end(), [](const YAML::Node& x) {
                                   return x.IsSequence() || (x.IsScalar() && x.Scalar() == "nominal");
                                 });
    if (node.IsScalar() || list_of_numbers) {  // one model for every axis
      auto theta = one(node, "predictor.prior", -1);
      if (!theta) return;
      if (node.IsScalar()) models = nominal->theta;  // each axis its own nominal loop
      else models.push_back(*theta);
    } else if (node.IsSequence()) {  // one per axis
      if (node.size() != static_cast<std::size_t>(axes())) {
        in_.error(node, "predictor.prior gives " + std::to_string(node.size()) + " models; the plant has " +
                            std::to_string(axes()) + " axes (give one list per axis, or one list for all)");
        return;
      }
      for (std::size_t a = 0; a < node.size(); ++a) {
        auto theta = one(node[a], "predictor.prior of axis " + out_.subsystem->axis_name(static_cast<int>(a)),
                         static_cast<int>(a));
        ok = ok && theta;
        if (theta) models.push_back(*theta);
      }
    } else if (node.IsMap()) {  // by axis name; an axis not named starts without a prior
      std::vector<std::string> names;
      for (int a = 0; a < axes(); ++a) names.push_back(out_.subsystem->axis_name(a));
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
        if (std::find(names.begin(), names.end(), key) != names.end()) continue;
        in_.error(it->first, "predictor.prior: unknown axis '" + key + "'" + yaml::did_you_mean(key, names));
        ok = false;
      }
      models.assign(static_cast<std::size_t>(axes()), {});
      for (int a = 0; a < axes(); ++a)
        if (auto v = Reader::get(node, names[static_cast<std::size_t>(a)])) {
          auto theta = one(*v, "predictor.prior." + names[static_cast<std::size_t>(a)], a);
          ok = ok && theta;
          if (theta) models[static_cast<std::size_t>(a)] = *theta;
        }
    } else {
      in_.error(node, "predictor.prior must be 'nominal' or a list of numbers, got " + yaml::describe(node));
      return;
    }
    if (ok) st.prior = std::move(models);
  }

  // A host's predictor (registry.hpp): its factory reads the map; its horizon() is the scenario's.
  void registered_predictor(const YAML::Node& node, const std::string& type, const PredictorFactory& factory) {
    if (!out_.subsystem) return;  // the plant's problems are reported
    std::shared_ptr<const Predictor> made;
    try {
      made = factory({view(in_, node), out_.subsystem});
    } catch (const std::exception& e) {
      in_.error(node, "predictor: " + std::string(e.what()));
      return;
    }
    if (!made) return;  // reported by the factory
    if (made->horizon() < 1 || made->horizon() > 8) {
      in_.error(node, "predictor: type '" + type + "' has horizon " + std::to_string(made->horizon()) +
                          "; it must be between 1 and 8");
      return;
    }
    out_.predictor.type = type;
    out_.predictor.horizon = made->horizon();
    out_.predictor.registered = std::move(made);
  }

  // One trajectory for every axis ({type: ...}), or one per axis by name ({q1: {type: ...}, q2: {...}}).
  void trajectory(const YAML::Node& node) {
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

  std::optional<FormulaSpec> formula(const YAML::Node& node, const std::string& what) {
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

  int axes() const { return out_.subsystem ? out_.subsystem->axes() : 1; }
  static bool is_segments(const YAML::Node& node) {
    auto t = node.IsMap() ? Reader::get(node, "type") : std::nullopt;
    return t && t->IsScalar() && t->Scalar() == "segments";
  }

  // CSV: a header naming the axes (and optionally k and t), one row per sample from k = 0 (trajectory.hpp).
  void csv(const YAML::Node& node) {
    if (!in_.check_map(node, "trajectory", {"type", "path"}, {})) return;
    const YAML::Node path_node = *Reader::get(node, "path");
    auto rel = in_.text(path_node, "trajectory.path");
    if (!rel) return;
    if (rel->empty()) {
      in_.error(path_node, "trajectory.path is empty; name the CSV file");
      return;
    }
    const std::string path = resolve(in_, path_node, out_.file, *rel);
    if (!readable(path, path_node, "trajectory file")) return;
    if (!out_.subsystem) return;  // its axes name the columns; what is wrong with the plant is reported
    std::vector<std::string> names;
    for (int a = 0; a < axes(); ++a) names.push_back(out_.subsystem->axis_name(a));
    out_.trajectory = read_csv_trajectory(path, names, out_.sample_time, in_.diagnostics());
    csv_where_ = in_.where(node);
    csv_path_ = path;
  }

  void controller(const YAML::Node& node) {
    if (!in_.check_map(node, "controller", {"rules"},
                       {"parameters", "max_firings", "direct_groups", "operator", "output_range", "time_budget"}))
      return;
    out_.controller.engine.compiled =
        compiled_rules();  // a host's registered compiled rule bases; the engine takes the one for its rules, if any
    if (auto direct = Reader::get(node, "direct_groups"))
      if (auto v = in_.boolean(*direct, "controller.direct_groups")) out_.controller.engine.direct_groups = *v;
    if (auto budget = Reader::get(node, "time_budget")) {
      auto v = in_.number(*budget, "controller.time_budget");
      if (v && !(*v > 0)) in_.error(*budget, "controller.time_budget is a time in seconds, greater than 0");
      else if (v) out_.controller.time_budget = *v;
    }
    if (auto range = Reader::get(node, "output_range")) {
      auto v = in_.numbers(*range, "controller.output_range");
      if (v && (v->size() != 2 || !((*v)[0] < (*v)[1])))
        in_.error(*range, "controller.output_range is [low, high] with low < high");
      else if (v) {
        out_.controller.output_low = (*v)[0];
        out_.controller.output_high = (*v)[1];
      }
    }
    if (auto op = Reader::get(node, "operator")) {
      if (in_.check_map(*op, "controller.operator", {"factor"}, {})) {
        auto f = in_.number(*Reader::get(*op, "factor"), "controller.operator.factor");
        if (f && !(*f >= 1)) in_.error(*op, "controller.operator.factor must be 1 (keep the bound) or more");
        else if (f) out_.operator_factor = *f;
      }
    }
    const YAML::Node rules_node = *Reader::get(node, "rules");
    auto rel = in_.text(rules_node, "controller.rules");
    if (!rel) return;
    if (rel->empty()) {
      in_.error(rules_node, "controller.rules is empty; name the rule file");
      return;
    }
    const std::string path = resolve(in_, rules_node, out_.file, *rel);
    if (readable(path, rules_node, "rules file")) out_.rules = RuleBase::load_file(path, in_.diagnostics());
    if (auto cap = Reader::get(node, "max_firings")) {
      auto v = in_.integer(*cap, "controller.max_firings");
      if (v && (*v < 1 || *v > 1000000)) in_.error(*cap, "controller.max_firings must be between 1 and 1000000");
      else if (v) out_.controller.engine.max_firings_per_run = static_cast<int>(*v);
    }
    if (!out_.rules) return;
    out_.parameters = out_.rules->default_parameters();
    if (auto params = Reader::get(node, "parameters")) {
      if (!in_.check_open_map(*params, "controller.parameters")) return;
      std::vector<std::string> names;
      for (const auto& p : out_.rules->parameters) names.push_back(p.name);
      for (auto it = params->begin(); it != params->end(); ++it) {
        const std::string& name = it->first.Scalar();
        auto index = out_.rules->find_parameter(name);
        if (!index) {
          in_.error(it->first, "controller.parameters: the rule base has no parameter '" + name + "'" +
                                   yaml::did_you_mean(name, names));
          continue;
        }
        if (auto v = in_.number(it->second, "parameter " + name)) out_.parameters[*index] = {*v, in_.where(it->second)};
      }
    }
    out_.rules->check_parameters(out_.parameters, in_.diagnostics());
  }

 public:
  void check_length() {
    if (!out_.trajectory || out_.trajectory->length() < 0) return;
    const long needed = out_.steps + out_.predictor.horizon;  // Xd(k+d) for k = T-1, and Xd(T)
    if (out_.trajectory->length() < needed)
      in_.diagnostics().error(csv_where_, "trajectory " + csv_path_ + " has " +
                                              std::to_string(out_.trajectory->length()) + " rows; the run reads " +
                                              std::to_string(needed) + " (steps + horizon); add rows or lower steps");
  }

  // Values a run would square and sum must stay finite: every Xd(k) it reads (k = 0 .. steps + horizon - 1,
  // with steps and horizon as --steps and --set left them) within max_signal_magnitude, reported at the
  // axis's trajectory; and the servo alone (Xr = Xd) over its first baseline_check_samples samples, reported
  // at the plant. A run checks the rest of the servo alone before it starts (runner.cpp).
  void check_finite() {
    if (!out_.trajectory || !out_.subsystem || trajectory_where_.size() != static_cast<std::size_t>(axes())) return;
    const long last = out_.steps + out_.predictor.horizon - 1;
    bool ok = true;
    for (int a = 0; a < axes(); ++a) {
      const double bound = out_.trajectory->magnitude_bound(a, last);
      if (bound <= max_signal_magnitude) continue;
      const std::string which = axes() > 1 ? " of axis " + out_.subsystem->axis_name(a) : std::string();
      const std::string values =
          std::isfinite(bound) ? "reach " + number_text(bound) : std::string("are not all finite");
      in_.diagnostics().error(trajectory_where_[a], "trajectory" + which + ": its values over the " +
                                                        std::to_string(last + 1) + " samples the run reads " + values +
                                                        "; they must be finite and within +-1e100");
      ok = false;
    }
    if (!ok) return;
    const long samples = std::min(out_.steps, baseline_check_samples);
    if (auto overflow = baseline_overflow(*out_.subsystem, *out_.trajectory, samples))
      in_.diagnostics().error(out_.plant_where, overflow->message(*out_.subsystem));
  }

 private:
  Reader& in_;
  Scenario& out_;
  SourceLocation csv_where_;
  std::string csv_path_;
  std::vector<SourceLocation> trajectory_where_;  // per axis: its trajectory's map
  std::string plant_type_, servo_type_;           // the subsystem's, for predictor.prior's messages
};

// The value under `key` in the map `node`, with its key; nullopt when there is none.
std::optional<std::pair<YAML::Node, YAML::Node>> entry(const YAML::Node& node, const std::string& key) {
  for (auto it = node.begin(); it != node.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return std::make_pair(it->first, it->second);
  return std::nullopt;
}

// Applies one --set to the document, creating maps on the way. What it puts in (the value, and keys and
// maps it creates) is reported at the option, not in the file.
bool apply_override(Reader& reader, YAML::Node& root, const Override& o) {
  const std::string option = o.option.empty() ? "--set " + o.path + "=" + o.value : o.option;
  const SourceLocation where{option, 0, 0};
  Diagnostics& diagnostics = reader.diagnostics();
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    diagnostics.error(where, "value '" + o.value + "' is not valid YAML: " + e.msg);
    return false;
  }
  std::vector<std::string> keys;
  std::stringstream ss(o.path);
  std::string key;
  while (std::getline(ss, key, '.')) keys.push_back(key);
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (!node.IsMap()) {  // at i == 0 the scenario itself, e.g. a list
      diagnostics.error(where, (i == 0 ? std::string("the scenario") : "'" + keys[i - 1] + "'") + " is not a map");
      return false;
    }
    YAML::Node child = node[keys[i]];
    if (!child.IsDefined() || child.IsNull()) node[keys[i]] = YAML::Node(YAML::NodeType::Map);
    const auto made = entry(node, keys[i]);
    if (!made) {
      diagnostics.error(where, "cannot set '" + keys[i] + "'");
      return false;
    }
    if (made->first.Mark().is_null()) reader.add_command_line_node(made->first, option);
    if (made->second.Mark().is_null()) reader.add_command_line_node(made->second, option);
    node.reset(made->second);
  }
  if (!node.IsMap()) {
    diagnostics.error(where, "cannot set '" + keys.back() + "': its parent is not a map");
    return false;
  }
  node[keys.back()] = value;
  const auto made = entry(node, keys.back());
  if (made && made->first.Mark().is_null()) reader.add_command_line_node(made->first, option);
  reader.add_command_line_node(value, option, o.value);
  return true;
}

// Builds the controller once, as a run will, so that `kbc validate` also refuses a rule base whose
// `controller:` bindings do not fit its templates (a run would fail on it with exit 65). Declared
// host functions other than `predict` get stand-ins here: which ones a run provides is the
// runner's business. Only errors are kept; warnings would repeat at the run.
void check_controller(const Scenario& scenario, Diagnostics& diagnostics) {
  if (!scenario.rules || !scenario.subsystem || !scenario.trajectory) return;
  ControllerOptions options = scenario.controller;
  const Binding* predict = scenario.rules->find_binding("predict");
  const std::string predict_name = predict ? predict->value : "predict";
  for (const auto& f : scenario.rules->functions)
    if (f.name != predict_name) options.functions.emplace_back(f.name, [](const double*, int) { return 0.0; });
  Diagnostics local;
  Controller::create(scenario.rules, make_predictor(scenario), scenario.subsystem->axes(), scenario.parameters, options,
                     local);
  for (const auto& d : local.items())
    if (d.severity == Severity::error) diagnostics.error(d.where, d.message);
}

}  // namespace

std::string BaselineOverflow::message(const Subsystem& plant) const {
  return "plant: the servo alone (Xr = Xd) gives X = " + number_text(value) + " on axis " + plant.axis_name(axis) +
         " at k = " + std::to_string(sample) +
         "; outputs must stay finite and within +-1e100 (the plant's coefficients, gains or"
         " initial output make the run overflow)";
}

std::optional<BaselineOverflow> baseline_overflow(const Subsystem& plant, const Trajectory& xd, long samples) {
  const int axes = plant.axes();
  std::vector<double> y(static_cast<std::size_t>(axes)), r(static_cast<std::size_t>(axes));
  auto state = plant.make_state();
  for (long k = 0; k <= samples; ++k) {
    plant.output(*state, y.data());
    for (int a = 0; a < axes; ++a)
      if (!(std::fabs(y[a]) <= max_signal_magnitude)) return BaselineOverflow{k, a, y[a]};
    if (k == samples) break;
    for (int a = 0; a < axes; ++a) r[a] = xd.value(a, k);
    plant.step(*state, r.data());
  }
  return std::nullopt;
}

bool on_command_line(const SourceLocation& where) { return where.line == 0 && where.file.rfind("--", 0) == 0; }

std::optional<Override> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return std::nullopt;
  Override o{text.substr(0, eq), text.substr(eq + 1)};
  if (o.path.front() == '.' || o.path.back() == '.' || o.path.find("..") != std::string::npos) return std::nullopt;
  return o;
}

std::optional<Scenario> load_scenario(const std::string& path, const std::vector<Override>& overrides,
                                      Diagnostics& diagnostics) {
  Diagnostics local;
  Reader reader(path, local);
  auto root = reader.parse_file();
  // On the document itself, not a YAML::Clone of it, which would lose every node's place in the file.
  if (root)
    for (const auto& o : overrides) apply_override(reader, *root, o);
  Scenario scenario;
  scenario.file = path;
  if (root) {  // read on after problems such as duplicate keys, to report the others too
    ScenarioLoader loader(reader, scenario);
    loader.load(*root);
    loader.check_length();
    if (!local.has_errors()) loader.check_finite();
    if (!local.has_errors()) check_controller(scenario, local);
  }
  diagnostics.append(local);
  if (local.has_errors()) return std::nullopt;
  return scenario;
}

std::shared_ptr<const Predictor> make_predictor(const Scenario& scenario) {
  if (scenario.predictor.registered) return scenario.predictor.registered;
  if (scenario.predictor.type == "oracle")
    return std::make_shared<OraclePredictor>(scenario.subsystem, scenario.predictor.horizon);
  return std::make_shared<SelfTuningPredictor>(scenario.subsystem->axes(), scenario.predictor.self_tuning);
}

}  // namespace kbc::sim
