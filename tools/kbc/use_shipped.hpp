// What the kbc program (and the tests, which run scenarios as it does) gives kbc::sim before it loads a
// scenario: the shipped compiled rules (shipped_rules.hpp), and plant type 'mujoco' where kbc is built with
// MuJoCo (mujoco_plant.hpp).
#pragma once

#include "kbc/sim/registry.hpp"
#include "shipped_rules.hpp"
#ifdef KBC_HAVE_MUJOCO
#include "mujoco_plant.hpp"
#endif

namespace kbc {

inline void use_shipped_rules_and_plants() {
  sim::register_compiled_rules(shipped_compiled_rules());
#ifdef KBC_HAVE_MUJOCO
  sim::use_mujoco_arm();
#endif
}

}  // namespace kbc
