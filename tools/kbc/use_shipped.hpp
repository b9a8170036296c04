// What the kbc program (and the tests, which run scenarios as it does) gives kbc::sim before it loads a
// scenario: plant type 'mujoco' where kbc is built with MuJoCo (mujoco_plant.hpp). Rule bases are not
// special: every one, shipped or edited, is interpreted (a host may register code it generated itself with
// kbc::codegen, register_compiled_rules).
#pragma once

#include "kbc/sim/registry.hpp"
#ifdef KBC_HAVE_MUJOCO
#include "mujoco_plant.hpp"
#endif

namespace kbc {

inline void use_shipped_plants() {
#ifdef KBC_HAVE_MUJOCO
  sim::use_mujoco_arm();
#endif
}

}  // namespace kbc
