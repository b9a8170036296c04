// Self-tuning d-step predictor (see self_tuning.hpp).
#include "kbc/predictors/self_tuning.hpp"

#include <algorithm>
#include <cmath>

namespace kbc {

SelfTuningPredictor::SelfTuningPredictor(int axes, SelfTuningOptions options) : axes_(axes), options_(options) {
  // Default: the first sample at which the RLS has had as many updates as it has parameters.
  if (options_.warmup <= 0)
    options_.warmup = options_.output_order + options_.input_order +
                      std::max(options_.output_order, options_.delay + options_.input_order);
}

std::unique_ptr<PredictorState> SelfTuningPredictor::make_state() const {
  auto state = std::make_unique<SelfTuningState>();
  for (int i = 0; i < axes_; ++i)
    state->axes.push_back({Rls(options_.output_order + options_.input_order, options_.rls)});
  return state;
}

// φ(k) = [X(k−1) .. X(k−na), Xr(k−delay) .. Xr(k−delay−nb+1)], read before the histories shift.
RlsVector SelfTuningPredictor::regressor(const SelfTuningState::Axis& axis) const {
  RlsVector phi(options_.output_order + options_.input_order);
  for (int i = 0; i < options_.output_order; ++i) phi[i] = axis.outputs[i];
  for (int j = 0; j < options_.input_order; ++j) phi[options_.output_order + j] = axis.references[options_.delay - 1 + j];
  return phi;
}

void SelfTuningPredictor::observe(PredictorState& state, const double* outputs, const double* applied) const {
  auto& s = static_cast<SelfTuningState&>(state);
  for (int a = 0; a < axes_; ++a) {
    auto& axis = s.axes[a];
    // The reference applied at k−1 joins the history; the histories then describe time k−1.
    std::copy_backward(axis.references.begin(), axis.references.end() - 1, axis.references.end());
    axis.references[0] = applied[a];
    const double y = outputs[a];
    if (!std::isfinite(y)) continue;  // a bad measurement teaches nothing; the model stays as it was
    const long needed = std::max(options_.output_order, options_.delay + options_.input_order);
    if (axis.observed >= needed) {
      const double innovation = axis.rls.update(regressor(axis), y);
      const double naive = y - axis.outputs[0];
      const double w = options_.trust_window;
      axis.model_error_ms = w * axis.model_error_ms + (1 - w) * innovation * innovation;
      axis.naive_error_ms = w * axis.naive_error_ms + (1 - w) * naive * naive;
      axis.last_innovation = innovation;
    }
    std::copy_backward(axis.outputs.begin(), axis.outputs.end() - 1, axis.outputs.end());
    axis.outputs[0] = y;
    ++axis.observed;
  }
}

// X̂(k+d | k) by iterating the identified one-step model with Xr held at `reference` from k on.
double SelfTuningPredictor::iterate_model(const SelfTuningState::Axis& axis, double reference) const {
  const auto& theta = axis.rls.theta();
  std::array<double, max_history + 8> y{};  // y[h + i] = X(k − i); predictions fill in front
  std::array<double, max_history + 8> r{};  // r[h + i] = Xr(k − i)
  const int h = options_.horizon;
  for (int i = 0; i < max_history && h + i < static_cast<int>(y.size()); ++i) y[h + i] = axis.outputs[i];
  for (int i = 1; i < max_history && h + i < static_cast<int>(r.size()); ++i) r[h + i] = axis.references[i - 1];
  for (int i = 0; i <= h; ++i) r[i] = reference;  // Xr(k), Xr(k+1), ... held
  for (int step = 1; step <= h; ++step) {
    const int now = h - step;  // index of X(k+step)
    double value = 0.0;
    for (int i = 0; i < options_.output_order; ++i) value += theta[i] * y[now + 1 + i];
    for (int j = 0; j < options_.input_order; ++j)
      value += theta[options_.output_order + j] * r[now + options_.delay + j];
    y[now] = value;
  }
  return y[0];
}

void SelfTuningPredictor::begin_sample(PredictorState& state, const double* nominal) const {
  auto& s = static_cast<SelfTuningState&>(state);
  for (int a = 0; a < axes_; ++a) {
    auto& axis = s.axes[a];
    axis.nominal = nominal[a];
    axis.first_prediction = iterate_model(axis, nominal[a]);            // eq. (4): X̂¹ with Xr = Xd
    axis.gain = iterate_model(axis, nominal[a] + 1.0) - axis.first_prediction;  // exact: the model is linear
  }
}

bool SelfTuningPredictor::ready(const PredictorState& state, int axis_index) const {
  const auto& axis = static_cast<const SelfTuningState&>(state).axes[axis_index];
  if (axis.observed < options_.warmup) return false;
  if (!std::isfinite(axis.first_prediction) || !std::isfinite(axis.gain) || std::fabs(axis.gain) < 1e-9) return false;
  return axis.model_error_ms <= options_.trust_ratio * axis.naive_error_ms + 1e-12;
}

double SelfTuningPredictor::predict(PredictorState& state, int axis_index, double reference) const noexcept {
  const auto& axis = static_cast<const SelfTuningState&>(state).axes[axis_index];
  if (options_.iteration == IterationRule::eq6 && std::fabs(axis.nominal) >= 1e-9)
    return axis.first_prediction * reference / axis.nominal;  // eq. (6), K_m = 1
  return axis.first_prediction + axis.gain * (reference - axis.nominal);
}

}  // namespace kbc
