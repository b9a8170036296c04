// Reading the subsystem of a scenario (plant + servo), one function per kind of plant (internal to the
// scenario loader).
#pragma once

#include <memory>
#include <string>

#include "kbc/control/subsystem.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::scenario_plants {

// plant: {type: arx, a, b, noise: {std, seed}, initial_output}; servo: {type: proportional, kp}
std::shared_ptr<const Subsystem> arx(yaml::Reader& in, const YAML::Node& plant, const YAML::Node& servo);

// plant: {type: two_link_arm, links: [{length, com, mass, inertia}, {...}], gravity, initial, substeps}
// or {type: mujoco, model: FILE.xml, initial}; servo: {type: computed_torque, kp, kd, model: {links, gravity}}
std::shared_ptr<const Subsystem> arm(yaml::Reader& in, const YAML::Node& plant, const YAML::Node& servo,
                                     double sample_time, const std::string& scenario_file);

}  // namespace kbc::scenario_plants
