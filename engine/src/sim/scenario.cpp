// Scenario loading: strict keys, located errors, relative paths resolved against the scenario file. This file:
// the file itself, plant and servo, controller, faults and the checks after loading; the predictor and the
// trajectory sections are in scenario_predictor.cpp and scenario_trajectory.cpp (ScenarioLoader, scenario_loader.hpp).
#include "kbc/sim/scenario.hpp"
#include "registry_internal.hpp"
#include "scenario_loader.hpp"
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

namespace detail {

namespace fs = std::filesystem;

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

void ScenarioLoader::load(const YAML::Node& root) {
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

void ScenarioLoader::faults(const YAML::Node& node) {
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

bool ScenarioLoader::fault_bounds(const YAML::Node& node, FaultSpec& f) {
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

bool ScenarioLoader::looks_like_rule_file(const YAML::Node& root) {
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

bool ScenarioLoader::readable(const std::string& path, const YAML::Node& reference, const std::string& what) {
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

bool ScenarioLoader::has_type(const YAML::Node& node, const std::string& what) {
  if (!node.IsMap()) {
    in_.error(node, what + " must be a map with a 'type'");
    return false;
  }
  if (!Reader::get(node, "type")) {
    in_.error(node, what + ": missing required key 'type'");
    return false;
  }
  return true;
}

std::optional<std::string> ScenarioLoader::named_file(const YAML::Node& node, const std::string& what,
                                                      const std::string& noun, const std::string& kind) {
  auto rel = in_.text(node, what);
  if (!rel) return std::nullopt;
  if (rel->empty()) {
    in_.error(node, what + " is empty; name the " + noun);
    return std::nullopt;
  }
  std::string path = resolve(in_, node, out_.file, *rel);
  if (!readable(path, node, kind)) return std::nullopt;
  return path;
}

std::optional<std::string> ScenarioLoader::type_of(const YAML::Node& node, const std::string& what,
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

double ScenarioLoader::number_or(const YAML::Node& map, const char* key, double fallback, const std::string& what) {
  if (auto v = Reader::get(map, key)) return in_.number(*v, what + "." + key).value_or(fallback);
  return fallback;
}

void ScenarioLoader::subsystem(const YAML::Node& plant, const YAML::Node& servo, const YAML::Node* sensor) {
  if (!has_type(plant, "plant")) return;
  auto plant_type = type_of(plant, "plant", plant_types());
  if (!has_type(servo, "servo")) return;
  auto servo_type = type_of(servo, "servo", servo_types());
  if (!plant_type || !servo_type) return;
  plant_type_ = *plant_type;
  servo_type_ = *servo_type;
  const std::optional<PlantType> entry = find_plant(*plant_type);
  if (!entry) return;
  if (std::find(entry->servos.begin(), entry->servos.end(), *servo_type) == entry->servos.end()) {
    std::string takes;
    for (const auto& s : entry->servos) takes += (takes.empty() ? "" : " or ") + s;
    in_.error(*Reader::get(servo, "type"), "servo type '" + *servo_type + "' does not fit plant type '" + *plant_type +
                                               "' (" + *plant_type + " takes " + takes + ")");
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

void ScenarioLoader::controller(const YAML::Node& node) {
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
  const auto path = named_file(rules_node, "controller.rules", "rule file", "rules file");
  if (!path) return;
  out_.rules = RuleBase::load_file(*path, in_.diagnostics());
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

void ScenarioLoader::check_length() {
  if (!out_.trajectory || out_.trajectory->length() < 0) return;
  const long needed = out_.steps + out_.predictor.horizon;  // Xd(k+d) for k = T-1, and Xd(T)
  if (out_.trajectory->length() < needed)
    in_.diagnostics().error(csv_where_, "trajectory " + csv_path_ + " has " +
                                            std::to_string(out_.trajectory->length()) + " rows; the run reads " +
                                            std::to_string(needed) + " (steps + horizon); add rows or lower steps");
}

void ScenarioLoader::check_finite() {
  if (!out_.trajectory || !out_.subsystem || trajectory_where_.size() != static_cast<std::size_t>(axes())) return;
  const long last = out_.steps + out_.predictor.horizon - 1;
  bool ok = true;
  for (int a = 0; a < axes(); ++a) {
    const double bound = out_.trajectory->magnitude_bound(a, last);
    if (bound <= max_signal_magnitude) continue;
    const std::string which = axes() > 1 ? " of axis " + out_.subsystem->axis_name(a) : std::string();
    const std::string values = std::isfinite(bound) ? "reach " + number_text(bound) : std::string("are not all finite");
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
}  // namespace detail

namespace {

namespace fs = std::filesystem;
using detail::ScenarioLoader;
using yaml::Reader;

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
