// The subsystems a scenario can name (see scenario_plants.hpp).
#include "scenario_plants.hpp"
#include "kbc/sim/scenario.hpp"  // on_command_line

#include <filesystem>

#include "kbc/plants/arx_servo.hpp"
#include "kbc/plants/two_link_arm.hpp"

namespace kbc::sim::scenario_plants {

using yaml::Reader;

MujocoMaker mujoco_maker = nullptr;

namespace {
double number_or(Reader& in, const YAML::Node& map, const char* key, double fallback, const std::string& what) {
  if (auto v = Reader::get(map, key)) return in.number(*v, what + "." + key).value_or(fallback);
  return fallback;
}

// links: [{length, com, mass, inertia}, {...}] and gravity, into an ArmModel.
std::optional<ArmModel> arm_model(Reader& in, const YAML::Node& map, const std::string& what) {
  ArmModel model = ArmModel::paper();
  auto links = Reader::get(map, "links");
  if (!links) return model;
  if (!links->IsSequence() || links->size() != 2) {
    in.error(*links, what + ".links must list the two links");
    return std::nullopt;
  }
  bool ok = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node link = (*links)[i];
    const std::string lw = what + ".links[" + std::to_string(i) + "]";
    if (!in.check_map(link, lw, {"length", "com", "mass", "inertia"}, {})) {
      ok = false;
      continue;
    }
    ArmLink& l = model.links[i];
    l.length = number_or(in, link, "length", l.length, lw);
    l.com = number_or(in, link, "com", l.com, lw);
    l.mass = number_or(in, link, "mass", l.mass, lw);
    l.inertia = number_or(in, link, "inertia", l.inertia, lw);
  }
  model.gravity = number_or(in, map, "gravity", model.gravity, what);
  if (!ok) return std::nullopt;
  try {
    validate(model);
  } catch (const std::invalid_argument& e) {
    in.error(*links, what + ": " + e.what());
    return std::nullopt;
  }
  return model;
}

std::optional<Eigen::Vector2d> initial_q(Reader& in, const YAML::Node& plant) {
  auto node = Reader::get(plant, "initial");
  if (!node) return Eigen::Vector2d::Zero();
  auto v = in.numbers(*node, "plant.initial");
  if (!v || v->size() != 2) {
    if (v) in.error(*node, "plant.initial lists q1 and q2");
    return std::nullopt;
  }
  return Eigen::Vector2d((*v)[0], (*v)[1]);
}

// {std, seed} into `std` and `seed`: false (reported) when a value is wrong.
bool noise_of(Reader& in, const YAML::Node& noise, const std::string& what, double& std, std::uint64_t& seed) {
  if (!in.check_map(noise, what, {"std"}, {"seed"})) return false;
  bool ok = true;
  if (auto v = in.number(*Reader::get(noise, "std"), what + ".std")) {
    if (*v < 0) {
      in.error(*Reader::get(noise, "std"), what + ".std must be 0 or more");
      ok = false;
    } else std = *v;
  } else {
    ok = false;
  }
  if (auto s = Reader::get(noise, "seed")) {
    auto v = in.integer(*s, what + ".seed");
    if (v && *v < 0) {
      in.error(*s, what + ".seed must be 0 or more");
      ok = false;
    } else if (v) seed = static_cast<std::uint64_t>(*v);
    else ok = false;
  }
  return ok;
}

// sensor: {noise: {std, seed}}: the servo's position sensor.
std::optional<SensorNoise> sensor_of(Reader& in, const YAML::Node* sensor) {
  SensorNoise noise;
  if (!sensor) return noise;
  if (!in.check_map(*sensor, "sensor", {"noise"}, {})) return std::nullopt;
  if (!noise_of(in, *Reader::get(*sensor, "noise"), "sensor.noise", noise.std, noise.seed)) return std::nullopt;
  return noise;
}

// changes: [{at, a, b}]: from sample `at` on, the plant's coefficients (a or b left out: as before).
bool changes_of(Reader& in, const YAML::Node& node, long steps, ArxServoModel& model) {
  if (!node.IsSequence()) {
    in.error(node, "plant.changes must be a list of {at, a, b}");
    return false;
  }
  bool ok = true;
  long previous = -1;
  const std::vector<double>*a = &model.a, *b = &model.b;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node change = node[i];
    const std::string what = "plant.changes[" + std::to_string(i) + "]";
    if (!in.check_map(change, what, {"at"}, {"a", "b"})) {
      ok = false;
      continue;
    }
    if (!Reader::get(change, "a") && !Reader::get(change, "b")) {
      in.error(change, what + " changes nothing: give its new 'a', 'b' or both");
      ok = false;
      continue;
    }
    ArxCoefficientChange c;
    const YAML::Node at = *Reader::get(change, "at");
    if (auto k = in.integer(at, what + ".at")) {
      if (*k < 0 || (steps > 0 && *k > steps)) {
        in.error(at, what + ".at must be a sample between 0 and steps (" + std::to_string(steps) + ")");
        ok = false;
      } else if (*k <= previous) {
        in.error(at, what + ".at must come after the previous change's (" + std::to_string(previous) + ")");
        ok = false;
      }
      c.at = static_cast<long>(*k);
      previous = std::max(previous, c.at);
    } else {
      ok = false;
    }
    c.a = *a;
    c.b = *b;
    for (const char* key : {"a", "b"}) {
      auto v = Reader::get(change, key);
      if (!v) continue;
      auto values = in.numbers(*v, what + "." + key);
      const std::vector<double>& old = *key == 'a' ? model.a : model.b;
      if (!values) {
        ok = false;
        continue;
      }
      if (values->size() != old.size()) {
        in.error(*v, what + "." + key + " has " + std::to_string(values->size()) + " coefficients; the plant's " + key +
                         " has " + std::to_string(old.size()) + " (a change keeps the plant's orders)");
        ok = false;
        continue;
      }
      (*key == 'a' ? c.a : c.b) = *values;
    }
    model.changes.push_back(std::move(c));
    a = &model.changes.back().a;
    b = &model.changes.back().b;
  }
  return ok;
}
}  // namespace

std::shared_ptr<const Subsystem> arx(Reader& in, const YAML::Node& plant, const YAML::Node& servo,
                                     const YAML::Node* sensor, long steps) {
  ArxServoModel model;
  bool ok = in.check_map(plant, "plant", {"type", "a", "b"}, {"noise", "initial_output", "changes"});
  ok = in.check_map(servo, "servo", {"type", "kp"}, {}) && ok;
  if (auto a = Reader::get(plant, "a")) {
    if (auto v = in.numbers(*a, "plant.a")) model.a = *v;
    else ok = false;
  }
  if (auto b = Reader::get(plant, "b")) {
    if (auto v = in.numbers(*b, "plant.b")) model.b = *v;
    else ok = false;
    if (ok && model.b.empty()) {
      in.error(*b, "plant.b needs at least one coefficient");
      ok = false;
    }
  }
  if (model.a.size() > 8 || model.b.size() > 8) {
    in.error(plant, "plant orders above 8 are not supported");
    ok = false;
  }
  model.initial_output = number_or(in, plant, "initial_output", 0.0, "plant");
  if (auto noise = Reader::get(plant, "noise")) {
    if (in.check_map(*noise, "plant.noise", {"std"}, {"seed"})) {
      model.noise_std = number_or(in, *noise, "std", 0.0, "plant.noise");
      if (model.noise_std < 0) {
        in.error(*noise, "plant.noise.std must be 0 or more");
        ok = false;
      }
      if (auto seed = Reader::get(*noise, "seed")) {
        auto s = in.integer(*seed, "plant.noise.seed");
        if (s && *s < 0) in.error(*seed, "plant.noise.seed must be 0 or more");
        model.noise_seed = static_cast<std::uint64_t>(s.value_or(1));
      }
    }
  }
  if (auto kp = Reader::get(servo, "kp")) model.kp = in.number(*kp, "servo.kp").value_or(0.0);
  if (auto changes = Reader::get(plant, "changes"); changes && ok) {
    model.changes.reserve(changes->size());  // changes_of keeps pointers into it
    ok = changes_of(in, *changes, steps, model);
  }
  auto noise = sensor_of(in, sensor);
  if (!ok || !noise) return nullptr;
  model.sensor = *noise;
  return std::make_shared<ArxServo>(model);
}

std::shared_ptr<const Subsystem> arm(Reader& in, const YAML::Node& plant, const YAML::Node& servo,
                                     const YAML::Node* sensor, double sample_time, const std::string& scenario_file) {
  const std::string type = Reader::get(plant, "type")->Scalar();
  bool ok = type == "two_link_arm" ? in.check_map(plant, "plant", {"type"}, {"links", "gravity", "initial", "substeps"})
                                   : in.check_map(plant, "plant", {"type", "model"}, {"initial"});
  ok = in.check_map(servo, "servo", {"type"}, {"kp", "kd", "model"}) && ok;
  ComputedTorqueServo ct;
  ct.kp = number_or(in, servo, "kp", ct.kp, "servo");
  ct.kd = number_or(in, servo, "kd", ct.kd, "servo");
  if (auto m = Reader::get(servo, "model")) {
    if (!in.check_map(*m, "servo.model", {}, {"links", "gravity"})) ok = false;
    else if (auto model = arm_model(in, *m, "servo.model")) ct.model = *model;
    else ok = false;
  }
  auto q0 = initial_q(in, plant);
  std::optional<SensorNoise> noise;
  if (sensor && type != "two_link_arm") {
    in.error(*sensor,
             "sensor: plant type '" + type + "' has no sensor model (sensor noise is for arx and two_link_arm)");
  } else {
    noise = sensor_of(in, sensor);
  }
  if (!ok || !q0 || !noise) return nullptr;
  try {
    if (type == "two_link_arm") {
      auto model = arm_model(in, plant, "plant");
      if (!model) return nullptr;
      int substeps = 10;
      if (auto s = Reader::get(plant, "substeps")) {
        auto v = in.integer(*s, "plant.substeps");
        if (!v || *v < 1 || *v > 1000) {
          in.error(*s, "plant.substeps must be between 1 and 1000");
          return nullptr;
        }
        substeps = static_cast<int>(*v);
      }
      return std::make_shared<TwoLinkArmServo>(*model, ct, sample_time, substeps, *q0, *noise);
    }
    const YAML::Node model_node = *Reader::get(plant, "model");
    auto file = in.text(model_node, "plant.model");
    if (!file) return nullptr;
    const std::filesystem::path p(*file);
    const bool from_file = !on_command_line(in.where(model_node));  // a --set path is the current directory's
    const std::string path = p.is_absolute() || !from_file
                                 ? *file
                                 : (std::filesystem::path(scenario_file).parent_path() / p).lexically_normal().string();
    if (mujoco_maker) {
      if (!std::filesystem::exists(path)) {
        in.diagnostics().missing_input({path, 0, 0}, "cannot open the MuJoCo model (from " + scenario_file + ")");
        return nullptr;
      }
      return mujoco_maker(path, ct, sample_time, *q0);
    }
    in.error(plant, "plant type 'mujoco' needs kbc built with MuJoCo (Debian libmujoco-dev); " + path + " not loaded");
    return nullptr;
  } catch (const std::exception& e) {
    in.error(plant, std::string("plant: ") + e.what());
    return nullptr;
  }
}

}  // namespace kbc::sim::scenario_plants
