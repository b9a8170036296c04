// The oracle predictor: predicts by stepping a copy of the true subsystem state d samples with the
// candidate reference held (the other axes at the references they are expected to take). It is the one part of kbc
// allowed inside the subsystem, and it exists to measure the limit of the search under the same bounds. With output
// noise it also knows the future disturbance (the copy includes the noise generator). Use: after Controller::create,
// the code that steps the true subsystem state calls
//   controller.predictor_state().plant_observer()->track(&true_state);
// (the scenario runner does, for any predictor that offers an observer); the state must outlive the
// controller's use of it.
#pragma once

#include <vector>

#include "kbc/control/predictor.hpp"
#include "kbc/control/subsystem.hpp"

namespace kbc {

class OracleState final : public PredictorState, public PlantObserver {
 public:
  const SubsystemState* truth = nullptr;  // set by whoever runs the subsystem: track()
  std::unique_ptr<SubsystemState> scratch;
  std::vector<double> nominal, expected, references, outputs;
  // The servo alone (Xr = Xd throughout), stepped beside the truth from the first sample on.
  std::unique_ptr<SubsystemState> servo;
  bool servo_started = false;
  std::vector<double> servo_outputs;
  void track(const SubsystemState* true_state) override { truth = true_state; }
  PlantObserver* plant_observer() noexcept override { return this; }
  // A copy tracks the same truth until its host calls track() with its own.
  std::unique_ptr<PredictorState> clone() const override;
  // The truth is not saved: the host tracks its own again after load().
  bool save(StateWriter& out) const override;
  bool load(StateReader& in) override;
};

class OraclePredictor final : public Predictor {
 public:
  // Throws std::invalid_argument without a subsystem or with a horizon outside 1..8.
  OraclePredictor(std::shared_ptr<const Subsystem> subsystem, int horizon);
  std::string name() const override { return "oracle"; }
  int horizon() const override { return horizon_; }
  std::unique_ptr<PredictorState> make_state() const override;
  void observe(PredictorState& state, const double* outputs, const double* applied) const override;
  void expect(PredictorState& state, const double* references) const override;
  void begin_sample(PredictorState& state, const double* nominal) const override;
  bool ready(const PredictorState& state, int axis) const override;
  double predict(PredictorState& state, int axis, double reference) const noexcept override;
  double servo_alone(const PredictorState& state, int axis) const noexcept override;
  double sensitivity(PredictorState& state, int axis) const noexcept override;

 private:
  std::shared_ptr<const Subsystem> subsystem_;
  int horizon_;
};

}  // namespace kbc
