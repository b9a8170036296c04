// The self-tuning predictor's trust decision (SelfTuningOptions::trust, self_tuning.hpp): the window rule's
// verdict after each update, the gain's determination after a loss of trust, and whether an axis is ready.
#include <algorithm>
#include <cmath>
#include <limits>

#include "kbc/predictors/self_tuning.hpp"

namespace kbc {

namespace {
// A trusted model is kept at rest while its errors over the window stay below this share of the motion
// the output showed before (over trust_window).
constexpr double keep_share = 0.1;

// The precision of an axis's newest reading, 1e-9 (1 + |X|): errors and motion below it are none.
double precision_of(const SelfTuningState::Axis& axis) { return 1e-9 * (1 + std::fabs(axis.outputs[0])); }

// Over the newest n updates: the squared a-priori errors, the output's motion (squared naive errors) and the
// desired trajectory's motion, the newest sample's aside (Xd may have just left the rest: the output follows next).
struct WindowSums {
  double model = 0.0, motion = 0.0, desired = 0.0;
};
WindowSums window_sums(const SelfTuningState::Axis& axis, int n) {
  const int newest = (axis.recent_next + max_trust_samples - 1) % max_trust_samples;
  WindowSums sums;
  for (int back = 0; back < n; ++back) {
    const int at = (newest + max_trust_samples - back) % max_trust_samples;
    sums.model += axis.recent_innovations[at] * axis.recent_innovations[at];
    sums.motion += axis.recent_motion[at];
    if (back > 0) sums.desired += axis.recent_desired[at];
  }
  return sums;
}
}  // namespace

// Whether the last trust_samples() a-priori errors sum to at most trust_ratio times the output's motion over
// them, the output having moved (the window rule's test, as judge() makes it).
bool SelfTuningPredictor::window_better(const SelfTuningState::Axis& axis) const {
  const int n = trust_samples();
  if (axis.recent_count < n) return false;
  const WindowSums w = window_sums(axis, n);
  const double precision = precision_of(axis);
  return std::isfinite(w.model) && w.motion > n * precision * precision && w.model <= options_.trust_ratio * w.motion;
}

// var(g)/g² of the gain g = dX̂(k+d)/dXr the search uses: σ² hᵀPh / g², h = ∂g/∂θ (central differences of
// the iterated model), σ² the mean squared a-priori error over the window (floor: the precision, 1e-9 (1 + |X|)).
// θ is perturbed in place and restored bit for bit. Infinite where g is 0 or not finite.
double SelfTuningPredictor::relative_gain_variance(SelfTuningState& s, int a) const {
  auto& axis = s.axes[a];
  const RlsVector theta = axis.rls.theta();
  const int p = parameters();
  if (!(std::fabs(axis.gain) > 0) || !std::isfinite(axis.gain)) return std::numeric_limits<double>::infinity();
  RlsVector h(p);
  auto gain = [&] { return iterate_model(s, a, axis.nominal + 1.0) - iterate_model(s, a, axis.nominal); };
  for (int i = 0; i < p; ++i) {
    const double step = 1e-6 * (1 + std::fabs(theta[i]));
    RlsVector t = theta;
    t[i] = theta[i] + step;
    axis.rls.set_theta(t);
    const double up = gain();
    t[i] = theta[i] - step;
    axis.rls.set_theta(t);
    const double down = gain();
    h[i] = (up - down) / (2 * step);
  }
  axis.rls.set_theta(theta);
  const int n = std::min(axis.recent_count, trust_samples());
  const double precision = precision_of(axis);
  const double sigma2 = std::max(n > 0 ? window_sums(axis, n).model / n : 0.0, precision * precision);
  return sigma2 * h.dot(axis.rls.covariance() * h) / (axis.gain * axis.gain);
}

// The window rule (see self_tuning.hpp): the model's a-priori errors against the naive prediction's
// over the last trust_samples() updates, with the naive rule's verdict kept as well; kept at rest.
void SelfTuningPredictor::judge(SelfTuningState::Axis& axis, double desired_step) const {
  axis.recent_open = false;
  const int newest = (axis.recent_next + max_trust_samples - 1) % max_trust_samples;
  axis.recent_desired[newest] = std::isfinite(desired_step) ? desired_step * desired_step : 0.0;
  const int n = trust_samples();
  const double w = options_.trust_window;
  const double earlier = axis.motion_ms * n;  // the output's motion before this sample, as a window's sum
  axis.motion_ms = w * axis.motion_ms + (1 - w) * axis.recent_motion[newest];
  const double ratio = options_.trust_ratio;
  const bool naive_rule = axis.model_error_ms <= ratio * axis.naive_error_ms + 1e-12;
  if (axis.recent_count < n) {
    axis.trusted = naive_rule;
    return;
  }
  const auto [model, motion, desired] = window_sums(axis, n);
  const double precision = precision_of(axis);
  const double floor = n * precision * precision;
  const bool better = motion > floor && model <= ratio * motion;
  if (!std::isfinite(model) || !std::isfinite(motion)) axis.trusted = false;
  else if (naive_rule) axis.trusted = true;
  else if (!axis.trusted) axis.trusted = better && axis.variance <= options_.trust_variance;
  else {  // at rest (Xd and X still), errors small beside the motion before do not count
    const bool resting = desired <= keep_share * earlier;
    axis.trusted = model <= ratio * (resting ? std::max(motion, keep_share * earlier) : motion) + floor;
  }
}

bool SelfTuningPredictor::ready(const PredictorState& state, int axis_index) const {
  const auto& axis = static_cast<const SelfTuningState&>(state).axes[axis_index];
  if (axis.observed < options_.warmup && !has_prior(axis_index)) return false;
  if (axis.history < history_needed()) return false;
  if (axis.on_probation && axis.proving < parameters()) return false;
  if (!std::isfinite(axis.first_prediction) || !std::isfinite(axis.gain) || std::fabs(axis.gain) < 1e-9) return false;
  if (options_.trust == TrustRule::window) return axis.trusted;
  return axis.model_error_ms <= options_.trust_ratio * axis.naive_error_ms + 1e-12;
}

}  // namespace kbc
