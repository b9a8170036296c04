// Faults injected into a scenario run (scenario key `faults:`), to show that the controller detects
// them, falls back to the servo as it was, and recovers: bad measurements, a predictor that returns
// NaN, and a host callback that throws; and to show that a faulty sensor reading (stuck, biased,
// saturated) never makes the loop worse than the servo alone. Measurement and sensor faults change only
// what the controller reads: the servo's own sensor is fine.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kbc/control/predictor.hpp"

namespace kbc::sim {

enum class FaultKind {
  measurement_nan,    // the controller reads NaN
  measurement_spike,  // reads `value`
  predictor_nan,      // predict() returns NaN
  host_throw,         // the operator callback throws
  sensor_stuck,       // reads the value it read just before `from` (or `value`, when given)
  sensor_bias,        // reads the measurement + `value`
  sensor_saturate,    // reads the measurement clamped to [low, high]
};
const char* to_string(FaultKind kind);
std::optional<FaultKind> parse_fault_kind(const std::string& name);
const std::vector<std::string>& fault_kind_names();
std::ostream& operator<<(std::ostream& out, FaultKind kind);

struct FaultSpec {
  FaultKind kind = FaultKind::measurement_nan;  // parsed when the scenario is read: compared every sample
  long from = 0, to = 0;                        // samples k with from <= k < to
  int axis = -1;                                // -1: every axis
  double value = 1e6;                 // measurement_spike: the value the controller reads; sensor_bias: the offset
  bool has_value = false;             // `value` was given (sensor_stuck: hold it instead of the last reading)
  double low = -1e300, high = 1e300;  // sensor_saturate
  bool active(long k, int a) const { return k >= from && k < to && (axis < 0 || axis == a); }
  // What the controller reads on axis `a` at sample k, given the reading before this fault and, for
  // sensor_stuck, the reading it holds.
  double apply(double reading, double held) const;
};

// The predictor as it is, except that predict() returns NaN in the windows of predictor_nan faults.
class FaultyPredictor final : public Predictor {
 public:
  FaultyPredictor(std::shared_ptr<const Predictor> inner, std::vector<FaultSpec> faults, const long* sample)
      : inner_(std::move(inner)), faults_(std::move(faults)), sample_(sample) {}
  std::string name() const override { return inner_->name(); }
  int horizon() const override { return inner_->horizon(); }
  std::unique_ptr<PredictorState> make_state() const override { return inner_->make_state(); }
  void observe(PredictorState& s, const double* y, const double* r) const override { inner_->observe(s, y, r); }
  void expect(PredictorState& s, const double* r) const override { inner_->expect(s, r); }
  void expect_outputs(PredictorState& s, const double* t) const override { inner_->expect_outputs(s, t); }
  void begin_sample(PredictorState& s, const double* nominal) const override { inner_->begin_sample(s, nominal); }
  bool ready(const PredictorState& s, int axis) const override { return inner_->ready(s, axis); }
  double predict(PredictorState& s, int axis, double reference) const noexcept override;
  double servo_alone(const PredictorState& s, int axis) const noexcept override { return inner_->servo_alone(s, axis); }
  double sensitivity(PredictorState& s, int axis) const noexcept override { return inner_->sensitivity(s, axis); }
  double sensitivity_beyond(PredictorState& s, int axis) const noexcept override {
    return inner_->sensitivity_beyond(s, axis);
  }

 private:
  std::shared_ptr<const Predictor> inner_;
  std::vector<FaultSpec> faults_;
  const long* sample_;
};

}  // namespace kbc::sim
