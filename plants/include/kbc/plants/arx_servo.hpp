// Section VI's linear example: an ARX plant of any order under a proportional servo,
//   y(k) = Σ_i a_i y(k-i) + Σ_j b_j u(k-j) + ξ(k),   u(k) = kp (r(k) - y(k)),
// with ξ optional seeded Gaussian noise (the ARMAX disturbance with C = 1). Note the sign: the
// paper's plant has a negative input gain, so its "Kp = 20.9" is kp = -20.9 here.
// With a sensor, the servo's feedback is the measurement y(k) + n(k) (u = kp (r − y − n)), and measure()
// returns the same value; output() stays the true y(k). A change at sample K replaces a and b from the
// step at k = K on: y(K+1) is the first output of the new plant.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "kbc/control/subsystem.hpp"
#include "kbc/plants/sensor_noise.hpp"

namespace kbc {

struct ArxCoefficientChange {
  long at = 0;            // the first sample k whose step uses these
  std::vector<double> a;  // the same orders as the model's
  std::vector<double> b;
};

struct ArxServoModel {
  std::vector<double> a;  // a_1 .. a_na
  std::vector<double> b;  // b_1 .. b_nb (input delay of one sample at least)
  double kp = 1.0;
  double noise_std = 0.0;
  std::uint64_t noise_seed = 1;
  double initial_output = 0.0;
  SensorNoise sensor;                         // measurement noise in the servo's feedback
  std::vector<ArxCoefficientChange> changes;  // abrupt plant changes, in increasing `at`
};

class ArxServoState final : public SubsystemState {
 public:
  std::unique_ptr<SubsystemState> clone() const override { return std::make_unique<ArxServoState>(*this); }
  void assign(const SubsystemState& other) override;
  bool save(StateWriter& out) const override;
  bool load(StateReader& in) override;

  std::vector<double> y;  // y(k), y(k-1), ... (newest first)
  std::vector<double> u;  // u(k-1), u(k-2), ... (newest first)
  long sample = 0;        // k
  std::mt19937_64 noise;  // drawn from only when the model adds noise (noisy)
  bool noisy = false;
};

class ArxServo final : public Subsystem {
 public:
  // Throws std::invalid_argument when a change's orders differ from the model's or its `at` is negative
  // or not above the previous change's.
  explicit ArxServo(ArxServoModel model);
  const ArxServoModel& model() const { return model_; }
  int axes() const override { return 1; }
  std::string axis_name(int) const override { return "y"; }
  std::unique_ptr<SubsystemState> make_state() const override;
  void output(const SubsystemState& state, double* outputs) const override;
  void measure(const SubsystemState& state, double* measured) const override;
  void step(SubsystemState& state, const double* references) const override;
  // y(k) = Σ a_i y(k−i) + Σ b_j u(k−j) and u(k) = kp (r(k) − y(k)) give y(k) = Σ (a_i − kp b_i) y(k−i) +
  // Σ kp b_j r(k−j): the coefficients at k = 0 (its noise, sensor noise and later `changes` are not in it).
  std::optional<NominalLoop> nominal_loop() const override;

 private:
  ArxServoModel model_;
};

}  // namespace kbc
