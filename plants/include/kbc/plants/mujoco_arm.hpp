// The two-link arm with MuJoCo integrating the plant: an independent check of the analytic model in
// two_link_arm.hpp. The servo is the same computed-torque law on the servo's own ArmModel; per sample it sets
// ctrl = τ and calls mj_step (timestep/sample_time) times, so τ is held exactly as in TwoLinkArmServo.
// Built only when CMake finds MuJoCo, which then defines KBC_HAVE_MUJOCO. No MuJoCo type appears here.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "kbc/control/subsystem.hpp"
#include "kbc/plants/two_link_arm.hpp"

namespace kbc {

class MujocoArm final : public Subsystem {
 public:
  // Loads an MJCF file with two hinge joints, each driven by a plain motor of gear 1 without control limits
  // (plants/models/two_link_arm.xml). sample_time must be a whole number of the file's timesteps.
  // Throws std::runtime_error if the file does not load, std::invalid_argument if it is not such an arm.
  MujocoArm(const std::string& mjcf_path, ComputedTorqueServo servo, double sample_time = 0.01,
            const Eigen::Vector2d& initial_q = Eigen::Vector2d::Zero());
  ~MujocoArm() override;
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  const ComputedTorqueServo& servo() const { return servo_; }
  double sample_time() const { return sample_time_; }
  double timestep() const;  // the MJCF's <option timestep>
  int timesteps_per_sample() const { return timesteps_per_sample_; }

  int axes() const override { return 2; }
  std::string axis_name(int axis) const override;               // the MJCF joint names
  std::unique_ptr<SubsystemState> make_state() const override;  // at rest at initial_q, time 0
  void output(const SubsystemState& state, double* outputs) const override;
  void step(SubsystemState& state, const double* references) const override;

  // MuJoCo's own dynamics at (q, q̇): H from mj_fullM(qM) and c + G from qfrc_bias after mj_forward.
  // Uses `scratch` (a state from make_state) as workspace and leaves it at (q, q̇). For checking ArmModel.
  struct Dynamics {
    Eigen::Matrix2d inertia;
    Eigen::Vector2d bias;
  };
  Dynamics dynamics(SubsystemState& scratch, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const;

  struct Model;  // the loaded mjModel, shared with every state so a state may outlive this object

 private:
  std::shared_ptr<const Model> model_;
  ComputedTorqueServo servo_;
  double sample_time_;
  int timesteps_per_sample_;
  Eigen::Vector2d initial_q_;
  std::array<std::string, 2> joint_names_;
};

}  // namespace kbc
