// Reading the subsystem of a scenario (plant + servo), one function per kind of plant (internal to the
// scenario loader).
#pragma once

#include <memory>
#include <string>

#include "kbc/control/subsystem.hpp"
#include "kbc/plants/two_link_arm.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::sim::scenario_plants {

// plant: {type: arx, a, b, noise: {std, seed}, initial_output, changes: [{at, a, b}]};
// servo: {type: proportional, kp}; sensor (the scenario's top-level key, or null): {noise: {std, seed}}.
// steps: the scenario's, which bounds a change's `at` (0: not known, not checked).
std::shared_ptr<const Subsystem> arx(yaml::Reader& in, const YAML::Node& plant, const YAML::Node& servo,
                                     const YAML::Node* sensor, long steps);

// plant: {type: two_link_arm, links: [{length, com, mass, inertia}, {...}], gravity, initial, substeps}
// or {type: mujoco, model: FILE.xml, initial}; servo: {type: computed_torque, kp, kd, model: {links, gravity}}
// sensor as for arx (two_link_arm only: the MuJoCo arm has no sensor model).
// Makes the MuJoCo arm: set by use_mujoco_arm() (mujoco_plant.hpp, in kbc_sim_mujoco, which links MuJoCo);
// null, plant type 'mujoco' is refused with a message saying so.
using MujocoMaker = std::shared_ptr<const Subsystem> (*)(const std::string& model, const ComputedTorqueServo& servo,
                                                         double sample_time, const Eigen::Vector2d& initial);
extern MujocoMaker mujoco_maker;

std::shared_ptr<const Subsystem> arm(yaml::Reader& in, const YAML::Node& plant, const YAML::Node& servo,
                                     const YAML::Node* sensor, double sample_time, const std::string& scenario_file);

}  // namespace kbc::sim::scenario_plants
