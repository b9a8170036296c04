// The plant and predictor types (registry.hpp): kbc's own, and those a host registers.
#include "kbc/sim/registry.hpp"

#include <algorithm>
#include <mutex>

#include "registry_internal.hpp"
#include "scenario_plants.hpp"

namespace kbc::sim {

namespace {

const YAML::Node* node_or_null(const ConfigNode* node) { return node ? &node->impl().node : nullptr; }

std::vector<PlantType> builtin_plants() {
  PlantFactory arx = [](const PlantContext& c) {
    return scenario_plants::arx(*c.plant.impl().reader, c.plant.impl().node, c.servo.impl().node,
                                node_or_null(c.sensor), c.steps);
  };
  PlantFactory arm = [](const PlantContext& c) {
    return scenario_plants::arm(*c.plant.impl().reader, c.plant.impl().node, c.servo.impl().node,
                                node_or_null(c.sensor), c.sample_time, c.scenario_file);
  };
  return {
      {"arx", {"proportional"}, arx}, {"two_link_arm", {"computed_torque"}, arm}, {"mujoco", {"computed_torque"}, arm}};
}

struct Registry {
  std::mutex mutex;  // a sweep loads scenarios on several threads
  std::vector<PlantType> plants = builtin_plants();
  std::vector<std::pair<std::string, PredictorFactory>> predictors;
  std::vector<const CompiledRuleBase*> compiled;
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

void register_plant(const std::string& type, std::vector<std::string> servo_types, PlantFactory factory) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  PlantType entry{type, std::move(servo_types), std::move(factory)};
  auto it = std::find_if(r.plants.begin(), r.plants.end(), [&](const PlantType& p) { return p.type == type; });
  if (it != r.plants.end()) *it = std::move(entry);
  else r.plants.push_back(std::move(entry));
}

void register_predictor(const std::string& type, PredictorFactory factory) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = std::find_if(r.predictors.begin(), r.predictors.end(), [&](const auto& p) { return p.first == type; });
  if (it != r.predictors.end()) it->second = std::move(factory);
  else r.predictors.emplace_back(type, std::move(factory));
}

void register_compiled_rules(std::vector<const CompiledRuleBase*> compiled) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.compiled = std::move(compiled);
}

std::vector<const CompiledRuleBase*> compiled_rules() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.compiled;
}

std::vector<std::string> plant_types() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> types;
  for (const auto& p : r.plants) types.push_back(p.type);
  return types;
}

std::vector<std::string> servo_types() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> types;
  for (const auto& p : r.plants)
    for (const auto& s : p.servos)
      if (std::find(types.begin(), types.end(), s) == types.end()) types.push_back(s);
  return types;
}

std::vector<std::string> predictor_types() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> types{"self_tuning", "oracle"};
  for (const auto& p : r.predictors) types.push_back(p.first);
  return types;
}

std::optional<PlantType> find_plant(const std::string& type) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& p : r.plants)
    if (p.type == type) return p;
  return std::nullopt;
}

std::optional<PredictorFactory> find_predictor(const std::string& type) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& p : r.predictors)
    if (p.first == type) return p.second;
  return std::nullopt;
}

}  // namespace kbc::sim
