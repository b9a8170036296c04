// The self-tuning predictor's bias gate (SelfTuningOptions::bias_gate, self_tuning.hpp): is an outlier an
// offset on the reading alone?
#include <algorithm>
#include <cmath>
#include <limits>

#include "kbc/predictors/self_tuning.hpp"

namespace kbc {

namespace {
// A trial confirms an offset when the model from before the jump predicts the readings less it within this
// many of its RMS errors then, or within this share of the jump (in the trial's root mean square): after a
// long rest the RMS errors are those of the rest alone, below what the model errs by in the motion after.
constexpr double bias_gate_sigmas = 5;
constexpr double bias_gate_share = 0.01;
}  // namespace

// At an outlier of a ready axis (observe): the axis as it was before this reading is kept, and the readings
// from this one on are judged less the jump, as if an offset had begun here.
void SelfTuningPredictor::begin_bias_trial(SelfTuningState& s, int a, double jump, double scale) const {
  auto& axis = s.axes[a];
  s.before_jump[a] = axis;  // fixed-size: no allocation
  axis.bias_trial = 1;
  axis.bias_candidate = axis.bias + jump;
  axis.bias_scale = scale;
  axis.bias_errors = 0.0;
  axis.bias_outputs = axis.outputs;
  std::copy_backward(axis.bias_outputs.begin(), axis.bias_outputs.end() - 1, axis.bias_outputs.end());
  axis.bias_outputs[0] = axis.last_reading - jump;  // this reading (less the offset before), less the jump
}

// Each reading, before the outlier gate sees it: judged in an open trial, and returned less the offset. A
// trial's last reading decides: an offset confirmed is taken out from then on, the axis put back as it was
// before the jump with what it read since, less the offset, as its history; the model's estimate and its
// trust are the ones from before the jump (the biased readings taught it nothing).
double SelfTuningPredictor::take_bias(SelfTuningState& s, int a, double reading) const {
  auto& axis = s.axes[a];
  if (axis.bias_trial == 0) return reading - axis.bias;
  if (!std::isfinite(reading)) {  // a trial judges consecutive readings: a bad one ends it, nothing confirmed
    axis.bias_trial = 0;
    return reading;
  }
  const auto& before = s.before_jump[a];
  const bool inc = incremental();
  RlsVector phi = regressor(s, a);  // the references as they are; the outputs as the trial has them
  for (int i = 0; i < options_.output_order; ++i)
    phi[i] = inc ? axis.bias_outputs[i] - axis.bias_outputs[i + 1] : axis.bias_outputs[i];
  const double corrected = reading - axis.bias_candidate;
  const double error = corrected - (inc ? axis.bias_outputs[0] : 0.0) - phi.dot(before.rls.theta());
  axis.bias_errors += error * error;
  if (axis.bias_trial++ < bias_trial_samples) {
    std::copy_backward(axis.bias_outputs.begin(), axis.bias_outputs.end() - 1, axis.bias_outputs.end());
    axis.bias_outputs[0] = corrected;
    return reading - axis.bias;
  }
  axis.bias_trial = 0;
  const double limit =
      std::max(bias_gate_sigmas * axis.bias_scale, bias_gate_share * std::fabs(axis.bias_candidate - axis.bias));
  if (!(axis.bias_errors <= bias_trial_samples * limit * limit)) return reading - axis.bias;
  SelfTuningState::Axis restored = before;  // what the axis learned before the jump
  restored.outputs = axis.bias_outputs;
  restored.history = before.history + bias_trial_samples;
  restored.references = axis.references;  // what the references and augments did meanwhile stands
  restored.augments = axis.augments;
  restored.augment_response = axis.augment_response;
  restored.observed = axis.observed;
  restored.nominal = axis.nominal;
  restored.first_prediction = axis.first_prediction;
  restored.gain = axis.gain;
  restored.outliers = axis.outliers;
  restored.stale_windows = axis.stale_windows;
  restored.last_reading = std::numeric_limits<double>::quiet_NaN();  // another offset: no repeat to compare
  restored.outliers_in_a_row = 0;
  restored.bias = axis.bias_candidate;
  restored.bias_trial = 0;
  restored.bias_windows = axis.bias_windows + 1;
  axis = restored;
  return reading - axis.bias;
}

double SelfTuningPredictor::reading_offset(const PredictorState& state, int a) const noexcept {
  return static_cast<const SelfTuningState&>(state).axes[a].bias;
}

}  // namespace kbc
