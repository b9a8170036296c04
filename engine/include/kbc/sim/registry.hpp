// The plant and predictor types a scenario file can name (plant: {type: ...}, predictor: {type: ...}).
// kbc's own are registered from the start (arx, two_link_arm, mujoco; self_tuning, oracle); a host adds
// its own before it loads a scenario:
//   kbc::sim::register_plant("tank", {"proportional"}, [](const kbc::sim::PlantContext& c) { ... });
// An unknown type is refused with a "did you mean" among the registered ones, which `kbc validate` and
// the error's list of known types show. Registering a type again replaces its factory.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kbc/control/predictor.hpp"
#include "kbc/control/subsystem.hpp"
#include "kbc/sim/config_node.hpp"

namespace kbc {
struct CompiledRuleBase;  // kbc/rules/compiled.hpp
}  // namespace kbc

namespace kbc::sim {

// What a plant factory gets: the scenario's `plant:` and `servo:` maps (their `type` keys included, the
// servo's checked to be one the plant takes) and the top-level `sensor:` (nullptr when absent).
struct PlantContext {
  const ConfigNode& plant;
  const ConfigNode& servo;
  const ConfigNode* sensor;
  double sample_time;
  long steps;                        // the scenario's steps (0: not known yet)
  const std::string& scenario_file;  // for paths relative to it
};
// Returns the subsystem (plant + servo), or nullptr after reporting what is wrong on the nodes. An
// exception it throws is reported at `plant:` as an error.
using PlantFactory = std::function<std::shared_ptr<const Subsystem>(const PlantContext&)>;
// `servo_types`: the servo.type values this plant takes.
void register_plant(const std::string& type, std::vector<std::string> servo_types, PlantFactory factory);

// What a predictor factory gets: the scenario's `predictor:` map (its `type` included; the factory checks
// the other keys) and the subsystem the scenario built. The predictor's horizon() is the scenario's.
struct PredictorContext {
  const ConfigNode& predictor;
  std::shared_ptr<const Subsystem> subsystem;
};
using PredictorFactory = std::function<std::shared_ptr<const Predictor>(const PredictorContext&)>;
void register_predictor(const std::string& type, PredictorFactory factory);

// Compiled rule bases (kbc compile, kbc_compile_rules() of kbc::codegen) offered to every controller a scenario
// builds: the engine runs the one made from the scenario's rule base and interprets any other. By default there
// are none (the kbc program registers none: it interprets every rule base); a host opts in.
void register_compiled_rules(std::vector<const CompiledRuleBase*> compiled);
std::vector<const CompiledRuleBase*> compiled_rules();

std::vector<std::string> plant_types();      // in the order registered
std::vector<std::string> servo_types();      // every servo type some plant takes
std::vector<std::string> predictor_types();  // self_tuning, oracle, then the host's

}  // namespace kbc::sim
