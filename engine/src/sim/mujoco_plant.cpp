// use_mujoco_arm() (mujoco_plant.hpp): the scenario loader's maker of the MuJoCo arm.
#include "mujoco_plant.hpp"

#include "kbc/plants/mujoco_arm.hpp"
#include "scenario_plants.hpp"

namespace kbc::sim {

void use_mujoco_arm() {
  scenario_plants::mujoco_maker = [](const std::string& model, const ComputedTorqueServo& servo, double sample_time,
                                     const Eigen::Vector2d& initial) -> std::shared_ptr<const Subsystem> {
    return std::make_shared<MujocoArm>(model, servo, sample_time, initial);
  };
}

}  // namespace kbc::sim
