// Two-link arm dynamics, computed-torque servo and the Subsystem that joins them (see two_link_arm.hpp).
#include "kbc/plants/two_link_arm.hpp"

#include "kbc/rules/state_io.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

namespace kbc {

template <class Archive>
static void visit_state(Archive& a, TwoLinkArmState& s) {
  a.bytes(s.q.data(), 2 * sizeof(double));
  a.bytes(s.qd.data(), 2 * sizeof(double));
  a.field(s.time);
  a.field(s.sample);
}

bool TwoLinkArmState::save(StateWriter& out) const {
  visit_state(out, const_cast<TwoLinkArmState&>(*this));
  return true;
}

bool TwoLinkArmState::load(StateReader& in) {
  visit_state(in, *this);
  return in.ok();
}

ArmModel ArmModel::paper() {
  ArmModel model;
  model.links[0] = ArmLink{1.0, 0.5, 20.0, 0.8};
  model.links[1] = ArmLink{1.0, 0.5, 10.0, 0.2};
  model.gravity = 9.81;
  return model;
}

void validate(const ArmModel& model) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("two-link arm: " + what);
  };
  for (int i = 0; i < 2; ++i) {
    const ArmLink& link = model.links[static_cast<std::size_t>(i)];
    const std::string name = "link " + std::to_string(i + 1) + " ";
    require(std::isfinite(link.length) && link.length > 0.0, name + "length must be > 0");
    require(std::isfinite(link.com) && link.com >= 0.0, name + "com must be >= 0");
    require(std::isfinite(link.mass) && link.mass > 0.0, name + "mass must be > 0");
    require(std::isfinite(link.inertia) && link.inertia > 0.0, name + "inertia must be > 0");
  }
  require(std::isfinite(model.gravity), "gravity must be finite");
}

Eigen::Matrix2d inertia(const ArmModel& model, const Eigen::Vector2d& q) {
  const ArmLink& a = model.links[0];
  const ArmLink& b = model.links[1];
  const double c2 = std::cos(q[1]);
  Eigen::Matrix2d h;
  h(0, 0) = a.mass * a.com * a.com + b.mass * (a.length * a.length + b.com * b.com + 2.0 * a.length * b.com * c2) +
            a.inertia + b.inertia;
  h(0, 1) = b.mass * (b.com * b.com + a.length * b.com * c2) + b.inertia;
  h(1, 0) = h(0, 1);
  h(1, 1) = b.mass * b.com * b.com + b.inertia;
  return h;
}

Eigen::Vector2d coriolis(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const double h = -model.links[1].mass * model.links[0].length * model.links[1].com * std::sin(q[1]);
  return {h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), -h * qd[0] * qd[0]};
}

Eigen::Vector2d gravity_torque(const ArmModel& model, const Eigen::Vector2d& q) {
  const ArmLink& a = model.links[0];
  const ArmLink& b = model.links[1];
  const double g = model.gravity;
  const double outer = b.mass * b.com * g * std::cos(q[0] + q[1]);
  return {(a.mass * a.com + b.mass * a.length) * g * std::cos(q[0]) + outer, outer};
}

Eigen::Vector2d bias(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  return coriolis(model, q, qd) + gravity_torque(model, q);
}

Eigen::Vector2d forward_dynamics(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                 const Eigen::Vector2d& torque) {
  // 2x2 closed-form inverse: exact enough for an SPD H whose condition number stays small.
  return inertia(model, q).inverse() * (torque - bias(model, q, qd));
}

double mechanical_energy(const ArmModel& model, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const ArmLink& a = model.links[0];
  const ArmLink& b = model.links[1];
  const double kinetic = 0.5 * qd.dot(inertia(model, q) * qd);
  const double potential = model.gravity * (a.mass * a.com * std::sin(q[0]) +
                                            b.mass * (a.length * std::sin(q[0]) + b.com * std::sin(q[0] + q[1])));
  return kinetic + potential;
}

void integrate_held_torque(const ArmModel& model, const Eigen::Vector2d& torque, double duration, int substeps,
                           Eigen::Vector2d& q, Eigen::Vector2d& qd) {
  // std::array keeps odeint's state and its stepper's temporaries on the stack: its resize is a no-op.
  using State = std::array<double, 4>;  // q1, q2, q̇1, q̇2
  auto dynamics = [&model, &torque](const State& x, State& dxdt, double /*t*/) {
    const Eigen::Vector2d qdd =
        forward_dynamics(model, Eigen::Vector2d(x[0], x[1]), Eigen::Vector2d(x[2], x[3]), torque);
    dxdt = {x[2], x[3], qdd[0], qdd[1]};
  };
  State x{q[0], q[1], qd[0], qd[1]};
  boost::numeric::odeint::runge_kutta4<State> stepper;
  const double h = duration / substeps;
  for (int i = 0; i < substeps; ++i) stepper.do_step(dynamics, x, h * i, h);  // autonomous: t is unused
  q = Eigen::Vector2d(x[0], x[1]);
  qd = Eigen::Vector2d(x[2], x[3]);
}

Eigen::Vector2d computed_torque(const ComputedTorqueServo& servo, const Eigen::Vector2d& reference,
                                const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const Eigen::Vector2d commanded_acceleration = servo.kp * (reference - q) - servo.kd * qd;
  return inertia(servo.model, q) * commanded_acceleration + bias(servo.model, q, qd);
}

TwoLinkArmServo::TwoLinkArmServo(ArmModel plant, ComputedTorqueServo servo, double sample_time, int substeps,
                                 const Eigen::Vector2d& initial_q, SensorNoise sensor)
    : plant_(plant),
      servo_(servo),
      sample_time_(sample_time),
      substeps_(substeps),
      initial_q_(initial_q),
      sensor_(sensor) {
  validate(plant_);
  validate(servo_.model);
  if (!(std::isfinite(sample_time_) && sample_time_ > 0.0))
    throw std::invalid_argument("two-link arm: sample time must be > 0");
  if (substeps_ < 1) throw std::invalid_argument("two-link arm: substeps must be >= 1");
  if (!std::isfinite(servo_.kp) || !std::isfinite(servo_.kd))
    throw std::invalid_argument("two-link arm: servo gains must be finite");
  if (!initial_q_.allFinite()) throw std::invalid_argument("two-link arm: initial q must be finite");
  if (!(std::isfinite(sensor_.std) && sensor_.std >= 0.0))
    throw std::invalid_argument("two-link arm: sensor noise std must be finite and >= 0");
}

std::string TwoLinkArmServo::axis_name(int axis) const { return axis == 0 ? "q1" : "q2"; }

std::unique_ptr<SubsystemState> TwoLinkArmServo::make_state() const {
  auto state = std::make_unique<TwoLinkArmState>();
  state->q = initial_q_;
  return state;
}

void TwoLinkArmServo::output(const SubsystemState& state, double* outputs) const {
  const auto& s = static_cast<const TwoLinkArmState&>(state);
  outputs[0] = s.q[0];
  outputs[1] = s.q[1];
}

void TwoLinkArmServo::measure(const SubsystemState& state, double* measured) const {
  const auto& s = static_cast<const TwoLinkArmState&>(state);
  measured[0] = s.q[0] + sensor_.at(s.sample, 0);
  measured[1] = s.q[1] + sensor_.at(s.sample, 1);
}

void TwoLinkArmServo::step(SubsystemState& state, const double* references) const {
  auto& s = static_cast<TwoLinkArmState&>(state);
  const Eigen::Vector2d q_measured(s.q[0] + sensor_.at(s.sample, 0), s.q[1] + sensor_.at(s.sample, 1));
  const Eigen::Vector2d torque =
      computed_torque(servo_, Eigen::Vector2d(references[0], references[1]), q_measured, s.qd);
  integrate_held_torque(plant_, torque, sample_time_, substeps_, s.q, s.qd);
  s.time += sample_time_;
  ++s.sample;
}

std::optional<NominalLoop> TwoLinkArmServo::nominal_loop() const {
  const double t = sample_time_, half = t * t * servo_.kp / 2;
  return NominalLoop{{2 - t * servo_.kd - half, -(1 - t * servo_.kd + half)}, {half, half}};
}

}  // namespace kbc
