// Output predictors: X̂(k+d | k) of each axis for a candidate reference Xr(k). A Predictor is a
// description; its PredictorState holds what it learns. Per sample the controller calls observe()
// with the measured output, then begin_sample(), then predict() once per candidate the search tries.
// To write one for a host: derive from Predictor and PredictorState. make_state() is called once, by
// Controller::create; observe(), expect(), expect_outputs(), begin_sample(), ready() and predict() run inside
// Controller::step(), so they must not allocate, lock or throw (allocate everything in make_state). A Predictor is
// shared by const reference and may serve several controllers; everything it learns belongs in its state.
#pragma once

#include <limits>
#include <memory>
#include <string>

namespace kbc {

class SubsystemState;

// What a predictor may watch of the run besides the measurements it is given: the true subsystem's state,
// which whoever steps the subsystem hands over once (the oracle predicts from a copy of it). The state must
// outlive the controller's use of it.
class PlantObserver {
 public:
  virtual ~PlantObserver() = default;
  virtual void track(const SubsystemState* true_state) = 0;
};

class StateWriter;  // kbc/rules/state_io.hpp
class StateReader;

class PredictorState {
 public:
  virtual ~PredictorState() = default;
  // The observer this state offers, or nullptr: most predictors need only the measurements.
  virtual PlantObserver* plant_observer() noexcept { return nullptr; }
  // A copy of this state, to run on its own (Controller::clone()); null, the default, when the predictor
  // cannot copy what it learns.
  virtual std::unique_ptr<PredictorState> clone() const { return nullptr; }
  // What changes, as bytes, for a checkpoint; false, the default, when the predictor cannot. load() reads it
  // into a state the same predictor made (make_state()); false when it does not fit.
  virtual bool save(StateWriter& /*out*/) const { return false; }
  virtual bool load(StateReader& /*in*/) { return false; }
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual std::string name() const = 0;
  // Its name and every option that changes how it steps, as text: a saved state (Controller::save_state) loads
  // only into a controller whose predictor has the same configuration.
  virtual std::string configuration() const { return name() + " horizon " + std::to_string(horizon()); }
  virtual int horizon() const = 0;  // d
  virtual std::unique_ptr<PredictorState> make_state() const = 0;
  // X(k) just measured; `applied` is the reference applied at k-1 (at k = 0, X(0): at rest, u = 0).
  virtual void observe(PredictorState& state, const double* outputs, const double* applied) const = 0;
  // Prepares sample k: `nominal` is Xr = Xd(k) per axis, the reference the first prediction assumes.
  virtual void begin_sample(PredictorState& state, const double* nominal) const = 0;
  // The references the axes are expected to take this sample (Xd(k) plus each axis's last augment),
  // called before begin_sample(). A multi-axis predictor uses them for the axes not being searched.
  virtual void expect(PredictorState& /*state*/, const double* /*references*/) const {}
  // The outputs the controller drives the axes to d samples on (Xd(k+d) per axis), called before
  // begin_sample(). A predictor whose axes depend on the others' outputs takes them as their future.
  virtual void expect_outputs(PredictorState& /*state*/, const double* /*targets*/) const {}
  // Whether this axis's predictions can be trusted yet; untrusted axes are passed through.
  virtual bool ready(const PredictorState& state, int axis) const = 0;
  // X̂(k+d | k) with this axis's reference at `reference` and the other axes at their nominal values.
  virtual double predict(PredictorState& state, int axis, double reference) const noexcept = 0;

  // For the supervision level (the rule base's `controller.monitor`); both run inside step(), after
  // begin_sample(), so they must not allocate or throw. NaN where the predictor cannot tell.
  // The output X(k) the subsystem would have now had its reference been Xd throughout, without any
  // augment: what the servo alone would have done.
  virtual double servo_alone(const PredictorState& /*state*/, int /*axis*/) const noexcept { return nan_value(); }
  // dX̂(k+d | k) / dXr(k) at Xr = Xd(k): the sign says which way the search must move the reference.
  virtual double sensitivity(PredictorState& /*state*/, int /*axis*/) const noexcept { return nan_value(); }
  // dX̂(k+d+1 | k) / dXr(k), the reference held one sample beyond the horizon: beside sensitivity(), it
  // tells how much of what a reference does comes after the horizon the search sees.
  virtual double sensitivity_beyond(PredictorState& /*state*/, int /*axis*/) const noexcept { return nan_value(); }
  // The largest magnitude of the identified model's zeros where they are the poles of the inverse the
  // search computes (a one-step inverse: the horizon equals the model's delay). Above 1 that inverse is
  // unstable: a search that meets its target every sample drives the reference off without bound.
  virtual double zero_radius(PredictorState& /*state*/, int /*axis*/) const noexcept { return nan_value(); }

 protected:
  static double nan_value() noexcept { return std::numeric_limits<double>::quiet_NaN(); }
};

}  // namespace kbc
