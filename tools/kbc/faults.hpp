// Faults injected into a scenario run (scenario key `faults:`), to show that the controller detects
// them, falls back to the servo as it was, and recovers: bad measurements, a predictor that returns
// NaN, and a host callback that throws.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kbc/control/predictor.hpp"

namespace kbc {

struct FaultSpec {
  std::string kind;  // measurement_nan | measurement_spike | predictor_nan | host_throw
  long from = 0, to = 0;  // samples k with from <= k < to
  int axis = -1;          // -1: every axis
  double value = 1e6;     // measurement_spike: the value the controller reads
  bool active(long k, int a) const { return k >= from && k < to && (axis < 0 || axis == a); }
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
  void begin_sample(PredictorState& s, const double* nominal) const override { inner_->begin_sample(s, nominal); }
  bool ready(const PredictorState& s, int axis) const override { return inner_->ready(s, axis); }
  double predict(PredictorState& s, int axis, double reference) const noexcept override;
  double servo_alone(const PredictorState& s, int axis) const noexcept override { return inner_->servo_alone(s, axis); }
  double sensitivity(PredictorState& s, int axis) const noexcept override { return inner_->sensitivity(s, axis); }
  double sensitivity_beyond(PredictorState& s, int axis) const noexcept override { return inner_->sensitivity_beyond(s, axis); }

 private:
  std::shared_ptr<const Predictor> inner_;
  std::vector<FaultSpec> faults_;
  const long* sample_;
};

}  // namespace kbc
