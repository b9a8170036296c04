// The planar two-link arm of Section VI (Fig. 7) under a computed-torque servo that sees only the position
// reference r. Conventions are Spong's planar elbow (notes/control-theory.md §4): angles from +x, q2 relative
// to link 1, gravity along -y, each link's inertia about its centre of mass.
//
// Pinocchio style: an immutable ArmModel and pure functions of (model, q, q̇) returning fixed-size Eigen
// values, so the servo's inaccurate model is just another ArmModel and nothing here allocates.
#pragma once

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "kbc/control/subsystem.hpp"
#include "kbc/plants/sensor_noise.hpp"

namespace kbc {

struct ArmLink {
  double length = 1.0;   // l_i: joint to next joint
  double com = 0.5;      // l_ci: joint to centre of mass
  double mass = 1.0;     // m_i
  double inertia = 0.0;  // I_i about the centre of mass (z axis)
};

struct ArmModel {
  std::array<ArmLink, 2> links{};
  double gravity = 9.81;  // g along -y

  // Fig. 7: m1 20, m2 10, l1 = l2 = 1, lc1 = lc2 = 0.5, I1 0.8, I2 0.2, g 9.81.
  static ArmModel paper();
};

// Throws std::invalid_argument naming the first parameter that is not physical: lengths and masses must be
// > 0, com >= 0, inertias > 0 (which keeps H positive definite at every q), all finite. The subsystems'
// constructors call it, so a bad scenario fails when it loads, not in a step.
void validate(const ArmModel& model);

// H(q), symmetric positive definite.
Eigen::Matrix2d inertia(const ArmModel& model, const Eigen::Vector2d& q);
// c(q, q̇): Coriolis and centrifugal torques, c1 = h(2 q̇1 q̇2 + q̇2²), c2 = -h q̇1², h = -m2 l1 lc2 sin q2.
Eigen::Vector2d coriolis(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd);
// G(q) = ∂V/∂q.
Eigen::Vector2d gravity_torque(const ArmModel& model, const Eigen::Vector2d& q);
// c(q, q̇) + G(q), what MuJoCo calls qfrc_bias.
Eigen::Vector2d bias(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd);
// q̈ = H(q)⁻¹ (τ - c - G).
Eigen::Vector2d forward_dynamics(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                 const Eigen::Vector2d& torque);
// ½ q̇ᵀ H q̇ + V(q), V measured from y = 0 at the shoulder. Conserved when τ = 0.
double mechanical_energy(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd);

// Integrates H q̈ + c + G = τ over `duration` with τ held, in `substeps` fixed RK4 steps (Boost.Odeint).
// Advances q and q̇ in place; no allocation.
void integrate_held_torque(const ArmModel& model, const Eigen::Vector2d& torque, double duration, int substeps,
                           Eigen::Vector2d& q, Eigen::Vector2d& qd);

// The servo: its own (possibly inaccurate) model Ĥ, ĉ, Ĝ and PD gains. Defaults are the paper's
// Kp = 986.96 = (10π)², Kd = 62.83 = 2·10π: a critically damped error at ωn = 10π rad/s when Ĥ = H.
struct ComputedTorqueServo {
  ArmModel model = ArmModel::paper();
  double kp = 986.96;
  double kd = 62.83;
};

// τ = Ĥ(q) (Kp (r - q) - Kd q̇) + ĉ(q, q̇) + Ĝ(q): the position-reference-only form (no q̇_d, q̈_d).
Eigen::Vector2d computed_torque(const ComputedTorqueServo& servo, const Eigen::Vector2d& reference,
                                const Eigen::Vector2d& q, const Eigen::Vector2d& qd);

class TwoLinkArmState final : public SubsystemState {
 public:
  std::unique_ptr<SubsystemState> clone() const override { return std::make_unique<TwoLinkArmState>(*this); }
  void assign(const SubsystemState& other) override { *this = static_cast<const TwoLinkArmState&>(other); }
  bool save(StateWriter& out) const override;
  bool load(StateReader& in) override;

  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  Eigen::Vector2d qd = Eigen::Vector2d::Zero();
  double time = 0.0;
  long sample = 0;  // k
};

// Subsystem with axes q1, q2 (outputs and references in radians). Each step holds r, computes τ once from
// the servo's model, holds τ and integrates the true plant one sample with `substeps` RK4 steps.
// With a sensor, the servo computes τ from the measured q + n(k) (its q̇ stays exact) and measure()
// returns q + n(k); output() stays the true q.
class TwoLinkArmServo final : public Subsystem {
 public:
  // Throws std::invalid_argument for a non-physical model, sample_time <= 0 or substeps < 1.
  TwoLinkArmServo(ArmModel plant, ComputedTorqueServo servo, double sample_time, int substeps = 10,
                  const Eigen::Vector2d& initial_q = Eigen::Vector2d::Zero(), SensorNoise sensor = {});

  const ArmModel& plant() const { return plant_; }
  const ComputedTorqueServo& servo() const { return servo_; }
  double sample_time() const { return sample_time_; }
  int substeps() const { return substeps_; }

  int axes() const override { return 2; }
  std::string axis_name(int axis) const override;
  // At rest at initial_q, time 0.
  std::unique_ptr<SubsystemState> make_state() const override;
  void output(const SubsystemState& state, double* outputs) const override;
  void measure(const SubsystemState& state, double* measured) const override;
  void step(SubsystemState& state, const double* references) const override;
  // With the servo's model taken as the plant, each joint gets q̈ = v(k) = Kp (r(k) − q(k)) − Kd q̇(k), the
  // acceleration held over each sample of T; exactly, q(k+1) = q(k) + T q̇(k) + T²/2 v(k), q̇(k+1) = q̇(k) + T v(k):
  //   q(k) = (2 − T Kd − T² Kp / 2) q(k−1) − (1 − T Kd + T² Kp / 2) q(k−2) + T² Kp / 2 (r(k−1) + r(k−2)),
  // the same for both joints.
  std::optional<NominalLoop> nominal_loop() const override;

 private:
  ArmModel plant_;
  ComputedTorqueServo servo_;
  double sample_time_;
  int substeps_;
  Eigen::Vector2d initial_q_;
  SensorNoise sensor_;
};

}  // namespace kbc
