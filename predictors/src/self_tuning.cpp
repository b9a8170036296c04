// Self-tuning d-step predictor (see self_tuning.hpp).
#include "kbc/predictors/self_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "kbc/rules/state_io.hpp"

namespace kbc {

namespace {
// A regressor term from a newest-first series: x[i], or with the incremental model its increment
// x[i] - x[i + 1].
template <class Series>
double term(const Series& x, int i, bool incremental) {
  return incremental ? x[i] - x[i + 1] : x[i];
}
}  // namespace

template <class Archive>
static void visit_state(Archive& a, SelfTuningState& s) {
  std::uint64_t axes = s.axes.size();
  a.field(axes);
  if constexpr (Archive::reading) {
    a.expect(axes, s.axes.size(), "the self-tuning predictor's axes");
    if (!a.ok()) return;
  }
  for (SelfTuningState::Axis& x : s.axes) {
    x.rls.visit_state(a);
    a.field(x.outputs);
    a.field(x.references);
    a.field(x.observed);
    a.field(x.history);
    a.field(x.model_error_ms);
    a.field(x.naive_error_ms);
    a.field(x.nominal);
    a.field(x.first_prediction);
    a.field(x.gain);
    a.field(x.last_innovation);
    a.field(x.outliers_in_a_row);
    a.field(x.outliers);
    a.field(x.augment_response);
    a.field(x.augments);
    a.field(x.last_reading);  // the stale gate's
    a.field(x.stale);
    a.field(x.stale_windows);
    a.field(x.on_probation);
    a.field(x.proving);
    a.field(x.recent_innovations);  // the window trust rule's
    a.field(x.variance);
    a.field(x.recent_motion);
    a.field(x.recent_desired);
    a.field(x.recent_next);
    a.field(x.recent_count);
    a.field(x.recent_open);
    a.field(x.motion_ms);
    a.field(x.trusted);
    a.field(x.last_outlier);
    a.field(x.bias);  // the bias gate's
    a.field(x.bias_trial);
    a.field(x.bias_candidate);
    a.field(x.bias_scale);
    a.field(x.bias_errors);
    a.field(x.bias_outputs);
    a.field(x.bias_windows);
    a.field(x.lost_trust);
  }
  a.field(s.expected);
  if constexpr (Archive::reading) a.expect(s.expected.size(), s.axes.size(), "the self-tuning predictor's axes");
  if (!s.output_coupling) return;  // without it the state is as before the option
  for (SelfTuningState::Axis& x : s.axes) {
    a.field(x.readings);
    a.field(x.targets);
    a.field(x.targets_known);
  }
}

bool SelfTuningState::save(StateWriter& out) const {
  visit_state(out, const_cast<SelfTuningState&>(*this));
  return true;
}

bool SelfTuningState::load(StateReader& in) {
  visit_state(in, *this);
  return in.ok();
}

namespace {
// Outliers within this many samples of the last ones: the model failed again (see observe).
constexpr long outliers_again = 100;
// After a loss of trust, the window rule trusts again where the gain's standard error is at most this share of
// the gain (judged flat over 0.03 .. 1 on the held-out suite; see begin_sample).
constexpr double determined_gain = 0.1;
// The outlier gate judges an error only where φᵀPφ ≤ this share of p0 |φ|²: where the data have
// already taken at least half of the initial uncertainty along φ (see observe).
constexpr double determined_share = 0.5;
// A reading that repeats the last one exactly while the model expected it to move by this many RMS errors
// is a stuck sensor; the first reading after an outlier that errs by as much is a lasting change (observe).
constexpr double stale_gate_sigmas = 5;
// Before a prior has a record of its errors, the outlier gate's scale is this share of (1 + |prediction|).
constexpr double prior_gate_share = 0.05;
const SelfTuningOptions& checked(int axes, const SelfTuningOptions& options) {
  const auto found = SelfTuningPredictor::problems(axes, options);
  if (!found.empty()) throw std::invalid_argument(describe_problems("invalid self-tuning predictor options", found));
  return options;
}
}  // namespace

std::vector<OptionProblem> SelfTuningPredictor::problems(int axes, const SelfTuningOptions& o) {
  std::vector<OptionProblem> out;
  auto range = [&](const char* key, int value, int low, int high) {
    if (value < low || value > high)
      out.push_back({key, "must be between " + std::to_string(low) + " and " + std::to_string(high)});
  };
  if (axes < 1) out.push_back({"axes", "the subsystem must have at least one axis"});
  range("horizon", o.horizon, 1, 8);
  range("output_order", o.output_order, 1, 6);
  range("input_order", o.input_order, 1, 6);
  range("delay", o.delay, 1, 4);
  if (o.delay >= 1 && o.horizon >= 1 && o.delay > o.horizon)
    out.push_back({"delay", std::to_string(o.delay) + " exceeds horizon " + std::to_string(o.horizon)});
  if (o.warmup < 0) out.push_back({"warmup", "must be 0 (the default) or more"});
  if (!(o.trust_ratio > 0) || !std::isfinite(o.trust_ratio))
    out.push_back({"trust_ratio", "must be greater than 0 and finite"});
  if (!(o.trust_window > 0 && o.trust_window < 1)) out.push_back({"trust_window", "must be in (0, 1)"});
  if (!(o.outlier_gate >= 0) || !std::isfinite(o.outlier_gate))
    out.push_back({"outlier_gate", "must be 0 (off) or greater, and finite"});
  if (o.outlier_limit < 0) out.push_back({"outlier_limit", "must be 0 or more"});
  if (o.trust_samples < 0 || o.trust_samples > max_trust_samples)
    out.push_back({"trust_samples", "must be between 0 (the default) and " + std::to_string(max_trust_samples)});
  if (!(o.trust_variance > 0) || !std::isfinite(o.trust_variance))
    out.push_back({"trust_variance", "must be greater than 0 and finite"});
  if (o.trust != TrustRule::window && o.trust != TrustRule::naive) out.push_back({"trust", "must be window or naive"});
  if (o.estimator != Estimator::least_squares && o.estimator != Estimator::instrumental)
    out.push_back({"estimator", "must be least_squares or instrumental"});
  if (!out.empty()) return out;  // the size below assumes the ranges above
  const int n = self_tuning_parameters(std::max(axes, 1), o);
  if (n > max_rls_parameters)
    out.push_back({"output_order",
                   "output_order + input_order (x axes with coupling, + x other axes with "
                   "output_coupling) + offset must be at most " +
                       std::to_string(max_rls_parameters) + " parameters; these options need " + std::to_string(n)});
  for (const auto& p : Rls::problems(std::min(n, max_rls_parameters), o.rls)) out.push_back(p);
  if (!(o.prior_covariance > 0 && o.prior_covariance <= max_initial_covariance))
    out.push_back({"prior_covariance", "must be greater than 0 and at most 1e12"});
  if (o.prior.size() > 1 && o.prior.size() != static_cast<std::size_t>(axes))
    out.push_back({"prior", "gives " + std::to_string(o.prior.size()) + " models for " + std::to_string(axes) +
                                " axes: give one for every axis, or one per axis"});
  for (std::size_t a = 0; a < o.prior.size(); ++a) {
    const auto& theta = o.prior[a];
    const std::string which = o.prior.size() > 1 ? " (axis " + std::to_string(a) + ")" : "";
    if (!theta.empty() && theta.size() != static_cast<std::size_t>(n))
      out.push_back({"prior", "has " + std::to_string(theta.size()) + " parameters" + which + "; these options need " +
                                  std::to_string(n)});
    if (!std::all_of(theta.begin(), theta.end(), [](double x) { return std::isfinite(x); }))
      out.push_back({"prior", "must be finite numbers" + which});
  }
  return out;
}

std::string SelfTuningPredictor::configuration() const {
  const SelfTuningOptions& o = options_;
  std::string text = name() + " axes " + std::to_string(axes_);
  auto add = [&text](const char* key, double value) {
    char number[64];
    std::snprintf(number, sizeof number, " %s %a", key, value);  // exact: the bits of the double
    text += number;
  };
  add("output_order", o.output_order);
  add("input_order", o.input_order);
  add("delay", o.delay);
  add("horizon", o.horizon);
  add("forgetting", o.rls.forgetting);
  add("initial_covariance", o.rls.initial_covariance);
  add("covariance_limit", o.rls.covariance_limit);
  add("iteration", static_cast<double>(o.iteration));
  add("model", static_cast<double>(o.model));
  add("warmup", o.warmup);
  add("trust", static_cast<double>(o.trust));
  add("trust_ratio", o.trust_ratio);
  add("trust_window", o.trust_window);
  add("trust_samples", o.trust_samples);
  add("trust_variance", o.trust_variance);
  add("coupling", o.coupling);
  add("offset", o.offset);
  if (o.output_coupling) add("output_coupling", 1);  // only when on: without it, the text is as before
  add("outlier_gate", o.outlier_gate);
  add("outlier_limit", o.outlier_limit);
  add("stale_gate", o.stale_gate);
  if (o.estimator != Estimator::least_squares) add("estimator", static_cast<double>(o.estimator));  // else as before
  add("bias_gate", o.bias_gate);
  if (std::any_of(o.prior.begin(), o.prior.end(), [](const auto& theta) { return !theta.empty(); })) {
    add("prior_covariance", o.prior_covariance);  // a prior's only: without one, the text is as before
    for (std::size_t a = 0; a < o.prior.size(); ++a) {
      text += " prior " + std::to_string(a);
      for (double x : o.prior[a]) add("", x);
    }
  }
  return text;
}

SelfTuningPredictor::SelfTuningPredictor(int axes, SelfTuningOptions options)
    : axes_(axes), options_(checked(axes, options)) {
  // Default: the first sample at which the RLS has had as many updates as it has parameters.
  if (options_.warmup <= 0) options_.warmup = options_.output_order + options_.input_order + history_needed();
}

int SelfTuningPredictor::history_needed() const {
  const int extra = incremental() ? 1 : 0;  // an increment reads one more sample
  return std::max(options_.output_order, options_.delay + options_.input_order) + extra;
}

bool SelfTuningPredictor::has_prior(int axis) const {
  if (options_.prior.empty()) return false;
  return !options_.prior[options_.prior.size() == 1 ? 0 : static_cast<std::size_t>(axis)].empty();
}

int SelfTuningPredictor::trust_samples() const {
  return options_.trust_samples > 0 ? options_.trust_samples : std::min(2 * parameters(), max_trust_samples);
}

int SelfTuningPredictor::parameters() const { return self_tuning_parameters(axes_, options_); }

std::unique_ptr<PredictorState> SelfTuningPredictor::make_state() const {
  auto state = std::make_unique<SelfTuningState>();
  for (int i = 0; i < axes_; ++i) {
    state->axes.push_back({Rls(parameters(), options_.rls)});
    if (!has_prior(i)) continue;
    const auto& theta = options_.prior[options_.prior.size() == 1 ? 0 : static_cast<std::size_t>(i)];
    state->axes.back().rls.start_from(
        Eigen::Map<const RlsVector>(theta.data(), static_cast<Eigen::Index>(theta.size())), options_.prior_covariance);
    state->axes.back().trusted = true;
  }
  state->expected.assign(static_cast<std::size_t>(axes_), 0.0);
  state->output_coupling = options_.output_coupling;
  if (options_.bias_gate) state->before_jump = state->axes;  // room for the bias trials' copies
  return state;
}

void SelfTuningPredictor::expect(PredictorState& state, const double* references) const {
  auto& s = static_cast<SelfTuningState&>(state);
  std::copy(references, references + axes_, s.expected.begin());
}

void SelfTuningPredictor::expect_outputs(PredictorState& state, const double* targets) const {
  if (!options_.output_coupling) return;
  for (auto& axis : static_cast<SelfTuningState&>(state).axes) {
    std::copy_backward(axis.targets.begin(), axis.targets.end() - 1, axis.targets.end());
    axis.targets[0] = *targets++;
    axis.targets_known = std::min(axis.targets_known + 1, max_history);
  }
}

// X(k + t) of another axis for output_coupling: read for t ≤ 0 (X(k) is readings[0]); for t > 0 the target
// given t samples before the horizon, Xd(k + t) = targets[d − t], or where none is known the output before.
double SelfTuningPredictor::coupled_output(const SelfTuningState::Axis& other, int t) const {
  for (; t > 0; --t) {
    const int at = options_.horizon - t;
    if (at < other.targets_known && std::isfinite(other.targets[at])) return other.targets[at];
  }
  return -t < max_history ? other.readings[-t] : std::nan("");
}

// φ(k) = [X(k−1) .. X(k−na), Xr(k−delay) .. Xr(k−delay−nb+1), (with coupling) the same for the other
// axes' references, (with output_coupling) the other axes' ΔX(k) .. ΔX(k−nb+1)], read after the
// reference and reading histories shifted and before the output history does; with the incremental
// model, the increments of the same terms (ΔX(k−1) = X(k−1) − X(k−2), ...).
RlsVector SelfTuningPredictor::regressor(const SelfTuningState& state, int axis_index) const {
  const auto& axis = state.axes[axis_index];
  const bool inc = incremental();
  RlsVector phi(parameters());
  for (int i = 0; i < options_.output_order; ++i) phi[i] = term(axis.outputs, i, inc);
  int at = options_.output_order;
  for (int j = 0; j < options_.input_order; ++j) phi[at++] = term(axis.references, options_.delay - 1 + j, inc);
  if (options_.coupling)
    for (int other = 0; other < axes_; ++other)
      if (other != axis_index)
        for (int j = 0; j < options_.input_order; ++j)
          phi[at++] = term(state.axes[other].references, options_.delay - 1 + j, inc);
  if (options_.output_coupling)
    for (int other = 0; other < axes_; ++other)
      if (other != axis_index) {
        const auto& x = state.axes[other].readings;
        for (int j = 0; j < options_.input_order; ++j) {
          const double step = x[j] - x[j + 1];
          phi[at++] = inc ? step - (x[j + 1] - x[j + 2]) : step;
        }
      }
  if (options_.offset) phi[at] = 1.0;
  return phi;
}

// The instrumental estimator's z(k) (see SelfTuningOptions::estimator): φ's layout, from the applied
// references alone.
RlsVector SelfTuningPredictor::instrument(const SelfTuningState& state, int axis_index) const {
  const bool inc = incremental();
  auto reference = [&](int of, int back) {  // Xr(k − 1 − back), or its increment
    return term(state.axes[of].references, back, inc);
  };
  RlsVector z(parameters());
  const int first = options_.delay - 1;
  for (int i = 0; i < options_.output_order; ++i) z[i] = reference(axis_index, first + options_.input_order + i);
  int at = options_.output_order;
  for (int j = 0; j < options_.input_order; ++j) z[at++] = reference(axis_index, first + j);
  if (options_.coupling)
    for (int other = 0; other < axes_; ++other)
      if (other != axis_index)
        for (int j = 0; j < options_.input_order; ++j) z[at++] = reference(other, first + j);
  if (options_.output_coupling)  // another axis's ΔX(k − j): its reference's increment `delay` before
    for (int other = 0; other < axes_; ++other)
      if (other != axis_index) {
        const auto& r = state.axes[other].references;
        for (int j = 0; j < options_.input_order; ++j) {
          const int back = first + j;
          const double step = r[back] - r[back + 1];
          z[at++] = inc ? step - (r[back + 1] - r[back + 2]) : step;
        }
      }
  if (options_.offset) z[at] = 1.0;
  return z;
}

void SelfTuningPredictor::observe(PredictorState& state, const double* outputs, const double* applied) const {
  auto& s = static_cast<SelfTuningState&>(state);
  for (int a = 0; a < axes_; ++a) {  // the references applied at k−1 join the histories first
    auto& axis = s.axes[a];
    if (axis.observed == 0 && axis.history == 0 && has_prior(a) && std::isfinite(outputs[a])) {
      axis.outputs.fill(outputs[a]);  // a prior's history: at rest at the first reading
      axis.references.fill(outputs[a]);
      axis.history = history_needed();
    }
    std::copy_backward(axis.references.begin(), axis.references.end() - 1, axis.references.end());
    axis.references[0] = applied[a];
    track_augment_response(axis, applied[a]);
    if (!options_.output_coupling) continue;
    if (axis.observed == 0 && std::isfinite(outputs[a]))
      axis.readings.fill(outputs[a]);  // the others' models see this axis at rest before its first reading
    std::copy_backward(axis.readings.begin(), axis.readings.end() - 1, axis.readings.end());
    axis.readings[0] = outputs[a];
  }
  for (int a = 0; a < axes_; ++a) {
    auto& axis = s.axes[a];
    double y = options_.bias_gate ? take_bias(s, a, outputs[a]) : outputs[a];  // less a confirmed offset
    const long needed = history_needed();
    // What the model predicts from φ: X(k), or ΔX(k) = X(k) − X(k−1) with the incremental model.
    const double base = incremental() ? axis.outputs[0] : 0.0;
    // A reading that repeats the last one exactly stays stale while the run lasts: a stuck sensor.
    const bool repeated = std::isfinite(y) && y == axis.last_reading;
    if (std::isfinite(y)) axis.last_reading = y;
    if (repeated && axis.stale > 0) {
      ++axis.stale;
      y = std::nan("");
    } else if (std::isfinite(y) && options_.outlier_gate > 0 && axis.history >= needed &&
               (has_prior(a) || axis.observed >= options_.warmup)) {
      const RlsVector phi = regressor(s, a);  // finite unless another axis's reading was bad (output_coupling)
      const double predicted = base + phi.dot(axis.rls.theta());
      const double error = y - predicted;
      // A prior's first samples have no record of its errors to judge by (against the 1e-6 floor the noise
      // was an outlier at once): until they do, the gate's scale is a share of the predicted output's size,
      // so that a spike of a reading is refused (it wrecked the prior: x0.12 the servo alone) and the
      // noise is learned from.
      const bool unrecorded = has_prior(a) && axis.proving < parameters();
      const double floor = unrecorded ? prior_gate_share * (1 + std::fabs(predicted)) : 1e-6 * (1 + std::fabs(y));
      const double scale = std::max(std::sqrt(axis.model_error_ms), floor);
      // Only a model the data determine along φ can be refuted by one error: where P is still near p0 I
      // along φ (the first motion after a rest, a direction never excited), the error is what the model
      // learns from, and its RMS error so far (0 at rest) is no scale for it.
      const bool determined = phi.dot(axis.rls.covariance() * phi) <=
                              determined_share * options_.rls.initial_covariance * phi.squaredNorm();
      if (std::fabs(error) > stale_gate_sigmas * scale && repeated && options_.stale_gate) {
        // The output the model expects to move did not move at all: the sensor is stuck, not the loop
        // changed. Nothing is learned until the reading moves again, and then the model must prove
        // itself anew (the trust statistics restart).
        ++axis.outliers;
        axis.stale = 1;
        ++axis.stale_windows;
        y = std::nan("");
      } else if (std::fabs(error) > options_.outlier_gate * scale && determined) {
        if (options_.bias_gate && axis.bias_trial == 0 && ready(s, a)) begin_bias_trial(s, a, error, scale);
        ++axis.outliers;
        // Under the window rule, outliers that come back soon after the last ones are the model's
        // failure, not the data's: relearn at once (a plant change shows at every step after it).
        const bool again = options_.trust == TrustRule::window && axis.outliers_in_a_row == 0 &&
                           axis.last_outlier > 0 && axis.observed - axis.last_outlier <= outliers_again;
        axis.last_outlier = axis.observed;
        if (again) {
          axis.rls.reset_covariance();
        } else if (++axis.outliers_in_a_row <= (unrecorded ? 1 : options_.outlier_limit)) {
          y = std::nan("");  // learned from as little as a missing measurement
        } else {
          axis.rls.reset_covariance();  // a lasting change, not an outlier: relearn quickly
          axis.outliers_in_a_row = 0;
        }
      } else {
        // The first reading judged after an outlier still errs by several RMS errors: not a spike but the
        // loop changed (a plant change shows as an outlier at the step after it, then as a smaller error
        // that lasts): relearn quickly.
        if (axis.outliers_in_a_row > 0 && std::fabs(error) > stale_gate_sigmas * scale && determined)
          axis.rls.reset_covariance();
        axis.outliers_in_a_row = 0;
      }
    }
    if (std::isfinite(y) && axis.stale > 0) {  // the stuck reading moved again: start proving the model afresh
      axis.stale = 0;
      axis.model_error_ms = 0.0;
      axis.naive_error_ms = 0.0;
      axis.proving = 0;
      axis.on_probation = true;
      axis.trusted = false;  // and the window rule judges it on what comes after
      axis.recent_count = 0;
    }
    if (!std::isfinite(y)) {  // a bad measurement teaches nothing, and the history must refill after it
      std::copy_backward(axis.outputs.begin(), axis.outputs.end() - 1, axis.outputs.end());
      axis.outputs[0] = axis.first_prediction;  // a placeholder; not used until the history refilled
      axis.history = 0;
      continue;
    }
    // A prior's first sample has a history taken as rest, not measured: nothing to learn from it.
    const bool learn = axis.history >= needed && (axis.observed >= needed || (has_prior(a) && axis.observed > 0));
    const RlsVector phi = learn ? regressor(s, a) : RlsVector();
    // With output_coupling, another axis's bad reading in φ: nothing to learn from this sample.
    if (learn && (!options_.output_coupling || phi.allFinite())) {
      const double innovation = options_.estimator == Estimator::instrumental
                                    ? axis.rls.update(phi, instrument(s, a), y - base)
                                    : axis.rls.update(phi, y - base);
      const double naive = y - axis.outputs[0];
      const int slot = axis.recent_next;  // the window rule's record of this sample
      axis.recent_innovations[slot] = innovation;
      axis.variance = phi.dot(axis.rls.covariance() * phi);
      axis.recent_motion[slot] = naive * naive;
      axis.recent_next = (slot + 1) % max_trust_samples;
      axis.recent_count = std::min(axis.recent_count + 1, max_trust_samples);
      axis.recent_open = true;
      const double w = options_.trust_window;
      axis.model_error_ms = w * axis.model_error_ms + (1 - w) * innovation * innovation;
      axis.naive_error_ms = w * axis.naive_error_ms + (1 - w) * naive * naive;
      axis.last_innovation = innovation;
      ++axis.proving;
    }
    std::copy_backward(axis.outputs.begin(), axis.outputs.end() - 1, axis.outputs.end());
    axis.outputs[0] = y;
    ++axis.observed;
    ++axis.history;
  }
}

// s(k) = Σ α_i s(k−i) + Σ β_j c(k−delay−j) with the current estimates (in increments with the
// incremental model): the output the augments alone add, on the axis's own terms (no offset, no
// coupling). A model that makes it diverge is no estimate: it starts again from zero.
void SelfTuningPredictor::track_augment_response(SelfTuningState::Axis& axis, double applied) const {
  const bool inc = incremental();
  const auto& theta = axis.rls.theta();
  std::copy_backward(axis.augments.begin(), axis.augments.end() - 1, axis.augments.end());
  axis.augments[0] = axis.observed > 0 && std::isfinite(applied - axis.nominal) ? applied - axis.nominal : 0.0;
  double value = 0.0;
  for (int i = 0; i < options_.output_order; ++i) value += theta[i] * term(axis.augment_response, i, inc);
  for (int j = 0; j < options_.input_order; ++j)
    value += theta[options_.output_order + j] * term(axis.augments, options_.delay - 1 + j, inc);
  if (inc) value += axis.augment_response[0];
  std::copy_backward(axis.augment_response.begin(), axis.augment_response.end() - 1, axis.augment_response.end());
  axis.augment_response[0] = value;
  // An identified model that is unstable (as one may be for a while, in noise) makes s grow without
  // bound: beyond what any augment of the window could explain, the estimate is dropped.
  double scale = 1.0 + std::fabs(axis.outputs[0]);
  for (double c : axis.augments) scale += std::fabs(c);
  if (!std::isfinite(value) || std::fabs(value) > 100 * scale) axis.augment_response.fill(0.0);
}

double SelfTuningPredictor::servo_alone(const PredictorState& state, int axis_index) const noexcept {
  const auto& axis = static_cast<const SelfTuningState&>(state).axes[axis_index];
  if (axis.history == 0) return std::nan("");  // the last measurement was bad
  return axis.outputs[0] - axis.augment_response[0];
}

double SelfTuningPredictor::sensitivity(PredictorState& state, int axis_index) const noexcept {
  return static_cast<const SelfTuningState&>(state).axes[axis_index].gain;
}

// The identified model's response at k + d + 1 to a unit step of its own reference at k (X and the
// other inputs at rest; the incremental model's increments summed): dX̂(k+d+1)/dXr.
double SelfTuningPredictor::sensitivity_beyond(PredictorState& state, int axis_index) const noexcept {
  const auto& theta = static_cast<const SelfTuningState&>(state).axes[axis_index].rls.theta();
  const bool inc = incremental();
  const int steps = options_.horizon + 1;
  std::array<double, max_history + 8> y{};  // y[t]: the response (its increment, inc) t samples after the step
  double sum = 0.0;
  for (int t = 1; t <= steps; ++t) {
    double value = 0.0;
    for (int i = 0; i < options_.output_order; ++i) value += t - 1 - i >= 1 ? theta[i] * y[t - 1 - i] : 0.0;
    for (int j = 0; j < options_.input_order; ++j) {
      const int since = t - options_.delay - j;  // samples since the step at that input's time
      value += theta[options_.output_order + j] * (inc ? (since == 0 ? 1.0 : 0.0) : (since >= 0 ? 1.0 : 0.0));
    }
    y[t] = value;
    sum += value;
  }
  return inc ? sum : y[steps];
}

namespace {
// Whether every zero of a[0] z^n + a[1] z^(n−1) + ... + a[n] lies strictly inside the circle of radius r
// (the Schur–Cohn–Jury reduction of the polynomial scaled by r).
bool zeros_within(const double* coefficients, int n, double r) {
  std::array<double, max_history> a{};
  double scale = 1.0;
  for (int i = 0; i <= n; ++i, scale /= r) a[i] = coefficients[i] * scale;
  for (int m = n; m > 0; --m) {
    if (!(std::fabs(a[m]) < std::fabs(a[0]))) return false;
    std::array<double, max_history> reduced{};
    for (int i = 0; i < m; ++i) reduced[i] = a[0] * a[i] - a[m] * a[m - i];
    const double norm = std::fabs(reduced[0]);
    if (!(norm > 0) || !std::isfinite(norm)) return false;
    for (int i = 0; i < m; ++i) a[i] = reduced[i] / norm;
  }
  return true;
}
}  // namespace

double SelfTuningPredictor::zero_radius(PredictorState& state, int axis_index) const noexcept {
  if (options_.horizon != options_.delay) return std::nan("");
  const auto& theta = static_cast<const SelfTuningState&>(state).axes[axis_index].rls.theta();
  std::array<double, max_history> beta{};
  int n = options_.input_order - 1;
  for (int j = 0; j <= n; ++j) beta[j] = theta[options_.output_order + j];
  while (n > 0 && beta[n] == 0.0) --n;  // trailing zeros are zeros at 0
  if (n == 0) return 0.0;
  if (!(std::fabs(beta[0]) > 0) || !std::isfinite(beta[0])) return std::numeric_limits<double>::infinity();
  double high = 1.0;  // Cauchy's bound on the zeros' magnitudes
  for (int j = 1; j <= n; ++j) high = std::max(high, 1.0 + std::fabs(beta[j] / beta[0]));
  if (!std::isfinite(high)) return std::numeric_limits<double>::infinity();
  double low = 0.0;
  for (int i = 0; i < 48; ++i) {
    const double mid = 0.5 * (low + high);
    if (zeros_within(beta.data(), n, mid)) high = mid;
    else low = mid;
  }
  return high;
}

// X̂(k+d | k) by iterating the identified one-step model with Xr held at `reference` from k on (and,
// with coupling, the other axes' references held at what they are expected to take). The incremental
// model predicts ΔX̂(k+step) from the increments and adds it to X̂(k+step−1).
double SelfTuningPredictor::iterate_model(const SelfTuningState& state, int axis_index, double reference) const {
  const auto& axis = state.axes[axis_index];
  const auto& theta = axis.rls.theta();
  const bool inc = incremental();
  std::array<double, max_history + 8> y{};  // y[h + i] = X(k − i); predictions fill in front
  std::array<double, max_history + 8> r{};  // r[h + i] = Xr(k − i)
  const int h = options_.horizon;
  for (int i = 0; i < max_history && h + i < static_cast<int>(y.size()); ++i) y[h + i] = axis.outputs[i];
  for (int i = 1; i < max_history && h + i < static_cast<int>(r.size()); ++i) r[h + i] = axis.references[i - 1];
  for (int i = 0; i <= h; ++i) r[i] = reference;  // Xr(k), Xr(k+1), ... held
  for (int step = 1; step <= h; ++step) {
    const int now = h - step;  // index of X(k+step)
    double value = 0.0;
    for (int i = 0; i < options_.output_order; ++i) value += theta[i] * term(y, now + 1 + i, inc);
    for (int j = 0; j < options_.input_order; ++j)
      value += theta[options_.output_order + j] * term(r, now + options_.delay + j, inc);
    if (options_.coupling) {
      int at = options_.output_order + options_.input_order;
      for (int other = 0; other < axes_; ++other) {
        if (other == axis_index) continue;
        const auto& past = state.axes[other].references;
        auto at_time = [&](int back) { return back <= 0 ? state.expected[other] : past[back - 1]; };  // Xr(k − back)
        for (int j = 0; j < options_.input_order; ++j, ++at) {
          const int back = now + options_.delay + j - h;  // time k − back; ≤ 0 is the future
          value += theta[at] * (inc ? at_time(back) - at_time(back + 1) : at_time(back));
        }
      }
    }
    if (options_.output_coupling) {
      int at = options_.output_order + options_.input_order * (options_.coupling ? axes_ : 1);
      const int t = step;  // X(k + t) is predicted
      for (int other = 0; other < axes_; ++other) {
        if (other == axis_index) continue;
        const auto& o = state.axes[other];
        for (int j = 0; j < options_.input_order; ++j, ++at) {
          const double dx = coupled_output(o, t - j) - coupled_output(o, t - j - 1);  // ΔX(k + t − j)
          const double x = inc ? dx - (coupled_output(o, t - j - 1) - coupled_output(o, t - j - 2)) : dx;
          if (std::isfinite(x)) value += theta[at] * x;  // a bad reading of the other axis adds nothing
        }
      }
    }
    if (options_.offset) value += theta[parameters() - 1];
    y[now] = inc ? y[now + 1] + value : value;
  }
  return y[0];
}

void SelfTuningPredictor::begin_sample(PredictorState& state, const double* nominal) const {
  auto& s = static_cast<SelfTuningState&>(state);
  for (int a = 0; a < axes_; ++a) {
    auto& axis = s.axes[a];
    const double desired_step = nominal[a] - axis.nominal;  // Xd(k) − Xd(k−1)
    axis.nominal = nominal[a];
    axis.first_prediction = iterate_model(s, a, nominal[a]);                    // eq. (4): X̂¹ with Xr = Xd
    axis.gain = iterate_model(s, a, nominal[a] + 1.0) - axis.first_prediction;  // exact: the model is linear
    if (options_.trust == TrustRule::window && axis.recent_open) {
      const bool was_trusted = axis.trusted;
      judge(axis, desired_step);
      if (was_trusted && !axis.trusted) axis.lost_trust = true;
      // After a loss of trust, the window's errors beating the naive ones are enough where the data determine
      // the gain the search uses (φᵀPφ ≤ trust_variance is leverage, ~parameters/samples, and rarely passes).
      if (axis.lost_trust && !axis.trusted && !(axis.on_probation && axis.proving < parameters()) &&
          window_better(axis) && relative_gain_variance(s, a) <= determined_gain * determined_gain)
        axis.trusted = true;
      // A prior that loses trust before any reset was wrong: relearn as from a cold start.
      if (was_trusted && !axis.trusted && has_prior(a) && axis.rls.resets() == 0) axis.rls.reset_covariance();
    }
  }
}

double SelfTuningPredictor::predict(PredictorState& state, int axis_index, double reference) const noexcept {
  const auto& axis = static_cast<const SelfTuningState&>(state).axes[axis_index];
  if (options_.iteration == IterationRule::eq6 && std::fabs(axis.nominal) >= 1e-9)
    return axis.first_prediction * reference / axis.nominal;  // eq. (6), K_m = 1
  return axis.first_prediction + axis.gain * (reference - axis.nominal);
}

}  // namespace kbc
