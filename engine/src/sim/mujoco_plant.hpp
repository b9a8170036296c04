// Plant type 'mujoco' (MujocoArm) for scenarios: kbc_sim_mujoco, built only with MuJoCo, so that kbc::sim
// itself never needs it. The kbc program and the tests call it once before loading scenarios.
#pragma once

namespace kbc::sim {

void use_mujoco_arm();

}  // namespace kbc::sim
