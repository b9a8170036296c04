// The self-tuning d-step-ahead predictor of Section V. The closed loop from reference to output is
// identified online as an ARX model (the ARMAX of eq. (1) with C = 1), one per axis,
//   X(k) = Σ_{i=1..na} α_i X(k−i) + Σ_{j=0..nb−1} β_j Xr(k−delay−j) + ξ(k),
// by RLS with forgetting. This is the explicit form (Åström & Wittenmark): the one-step model is
// iterated d times with the candidate reference held over the horizon; for d = 1, the paper's
// eq. (4) with C = 1, Wittenmark's implicit predictor and this one coincide.
// Later iterations of the search (i > 1) use either the exact affine increment of the identified
// model, X̂(c) = X̂¹ + g·c (default), or the paper's eq. (6) with K_m = 1, X̂ⁱ = X̂¹·Xrⁱ/Xd, which
// is undefined where Xd = 0: there (|Xd| < 1e-9) the affine increment is used instead.
// An axis is passed through (Xr = Xd) until its model is trusted (`warmup` samples observed, and the
// regressor's history full). How trust is decided (`trust`):
//   window (the default): the naive rule below, and beside it a window over the last `trust_samples`
//     model updates: the sum of squares of the model's a-priori one-step errors (each predicted before
//     the model learned from it) against that of the naive errors X(k) − X(k−1). An untrusted axis
//     becomes trusted when the window's model sum is at most `trust_ratio` times the naive sum, the
//     output moved (the naive sum above the floor of precision, (1e-9 (1 + |X|))² a sample), and the
//     data determine the model where it is used: φᵀPφ ≤ `trust_variance` for the newest regressor (the
//     variance the parameters' uncertainty adds to a prediction, in units of the noise's). So the errors
//     of the identification's first samples, which the naive rule's window remembers long after, stop
//     counting once they leave the window. A trusted axis stays trusted while the window's model sum is
//     at most trust_ratio times the naive sum plus that floor, or, while the loop rests (Xd still over
//     the window, its newest step aside), times a tenth of the motion the output showed before (over
//     `trust_window`): at rest, where both errors vanish, nothing is shown against the model, and the
//     first samples after a dwell use it. Under this rule an outlier within 100 samples of the last one
//     shows the model failing again (a plant change shows at every step after it), not the data: it is
//     learned from at once, P reset to relearn.
//   naive: the model's a-priori one-step error over an exponential window (`trust_window`) no larger
//     than `trust_ratio` times that of the naive prediction X̂(k+1) = X(k) (which is exact at rest, so
//     an axis stands aside on dwells; the rule before issue 23).
// The constructor checks its options and throws std::invalid_argument naming each one out of range
// (problems() lists them without throwing): 1 ≤ horizon ≤ 8, 1 ≤ output_order, input_order ≤ 6,
// 1 ≤ delay ≤ min(4, horizon), at most max_rls_parameters model parameters (na + nb, plus nb per other
// axis with `coupling` and nb per other axis with `output_coupling`, plus 1 with `offset`), the RLS options
// (Rls::problems), warmup ≥ 0, trust_ratio > 0, trust_window in (0, 1), 0 ≤ trust_samples ≤ max_trust_samples,
// trust_variance > 0, outlier_gate ≥ 0, outlier_limit ≥ 0, a prior of one or `axes` entries of finite parameters, as
// many as the model has, and 0 < prior_covariance ≤ 1e12 (as initial_covariance). One predictor may serve several
// controllers: what it learns lives in each SelfTuningState.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "kbc/control/predictor.hpp"
#include "kbc/predictors/rls.hpp"

namespace kbc {

enum class IterationRule { affine, eq6 };

// How an axis's model is judged trustworthy (see above).
enum class TrustRule { window, naive };

inline constexpr int max_trust_samples = 16;

// The form of each axis's one-step model. positional: the ARX above, in X and Xr. incremental: the
// same ARX in the increments ΔX(k) = X(k) − X(k−1) and ΔXr (the CARIMA model of GPC, Clarke et al.
// 1987, with C = 1), identified from ΔX and predicted by summing the predicted increments onto X(k):
//   ΔX(k) = Σ α_i ΔX(k−i) + Σ β_j ΔXr(k−delay−j) + ξ(k)/Δ.
// A constant disturbance (a wrong gravity torque in the servo) cancels in the increments, and a slowly
// varying one leaves only its own small increments, so it needs no parameter and no relearning.
enum class ModelForm { positional, incremental };

struct SelfTuningOptions {
  int output_order = 2;  // na
  int input_order = 2;   // nb
  int delay = 1;         // d0 ≥ 1
  int horizon = 1;       // d ≥ delay
  RlsOptions rls;
  IterationRule iteration = IterationRule::affine;
  ModelForm model = ModelForm::positional;
  // 0: (na + nb) + max(na, delay + nb) (+ 1 with the incremental model): the first sample with na + nb updates
  int warmup = 0;
  TrustRule trust = TrustRule::window;
  double trust_ratio = 1.0;
  double trust_window = 0.95;    // exponential forgetting of the trust statistics
  int trust_samples = 0;         // the window rule's samples; 0: 2 x the model's parameters (at most max_trust_samples)
  double trust_variance = 0.01;  // the window rule's bound on φᵀPφ for trust to begin
  // Multi-axis: each axis's model also takes the other axes' references (input_order terms each), so
  // a coupled subsystem (an arm under an inaccurate computed torque) is predicted better.
  bool coupling = false;
  // Multi-axis: each axis's model also takes the other axes' measured output increments ΔX(k), ΔX(k−1), ...
  // (input_order terms each; their increments with the incremental model): under an inaccurate computed
  // torque one joint is pushed by the others' accelerations. Over the horizon the other axes' outputs are
  // taken as the targets kbc drives them to (expect_outputs: Xd(k+1) .. Xd(k+d)), their readings before.
  bool output_coupling = false;
  // A constant term in each axis's model: it absorbs a slowly varying disturbance (a wrong gravity
  // or friction model in the servo), which a forgetting factor below 1 lets it follow.
  bool offset = false;
  // Outlier gate: once trusted, a measurement whose one-step error exceeds `outlier_gate` times the
  // model's RMS error (floor 1e-6 (1 + |X|)) is not learned from and is treated as missing, at most
  // `outlier_limit` samples in a row; then it is accepted as a change and P is reset to relearn. 0: off.
  // Only where the data determine the model along the regressor φ (φᵀPφ at most half of p0 |φ|²): the
  // first motion after a rest, learned from nothing at rest, is what the model learns from, not an outlier.
  double outlier_gate = 50;
  int outlier_limit = 3;
  // Stale gate (with the outlier gate on): a reading that repeats the last one exactly while the model
  // expected the output to move by more than the outlier gate is a stuck sensor, not a change of the
  // loop. It and every exact repeat after it are treated as missing (nothing learned, the axis passed
  // through); once the reading moves, the axis is trusted again only after `parameters` updates whose
  // errors beat the naive prediction again.
  bool stale_gate = true;
  // A prior model θ(0) (`prior`): empty, none; one entry, every axis's; or one entry per axis, an empty one
  // leaving that axis without. Each in the order of the regressor φ (regressor(): α, β, with coupling the
  // other axes' β, with output_coupling the other axes' output increments' weights, with offset the constant). An axis
  // with a prior starts its RLS at θ(0) with P(0) = prior_covariance I, its history taken as rest at its first reading,
  // and is trusted from that sample (no warm-up). The trust rules and the outlier gate judge it as any model; until it
  // has a record of the model's errors (as many updates as the model has parameters) the gate's scale is 5 % of the
  // predicted output's size and two outliers in a row reset P. Under the window rule, the first time such a model loses
  // trust P is reset to initial_covariance I: the prior was wrong, and θ is relearned from there.
  std::vector<std::vector<double>> prior;
  double prior_covariance = 1.0;
};

// The number of model parameters per axis: na + nb (x axes with coupling) + nb x (axes − 1) with
// output_coupling + 1 with offset.
inline int self_tuning_parameters(int axes, const SelfTuningOptions& o) {
  return o.output_order + o.input_order * (o.coupling ? axes : 1) +
         (o.output_coupling ? o.input_order * (axes - 1) : 0) + (o.offset ? 1 : 0);
}

inline constexpr int max_history = 16;

class SelfTuningState final : public PredictorState {
 public:
  struct Axis {
    Rls rls;
    std::array<double, max_history> outputs{};     // X(k), X(k−1), ...
    std::array<double, max_history> references{};  // Xr(k−1), Xr(k−2), ...
    long observed = 0;
    long history = 0;  // consecutive good measurements: a bad one breaks the regressor's history
    double model_error_ms = 0.0, naive_error_ms = 0.0;
    double nominal = 0.0, first_prediction = 0.0, gain = 0.0;
    double last_innovation = 0.0;
    int outliers_in_a_row = 0;
    long outliers = 0;
    double last_reading = std::numeric_limits<double>::quiet_NaN();  // the last finite measurement
    long stale = 0;                                                  // samples in a row of a stuck reading (0: none)
    long stale_windows = 0;                                          // how many stuck-reading windows were found
    bool on_probation = false;  // after a stuck window: trusted again once `proving` reaches the parameters
    long proving = 0;           // model updates since the probation began
    // The identified model's response to the augments alone, s(k), s(k−1), ... (newest first), and the
    // augments c(k−1), c(k−2), ... = Xr − Xd: X(k) − s(k) estimates what the servo alone would give.
    std::array<double, max_history> augment_response{};
    std::array<double, max_history> augments{};
    // The window trust rule's record of the last max_trust_samples model updates (a ring, newest at
    // recent_next − 1): each regressor φ (max_rls_parameters a row), what the model predicts from it,
    // and the output's squared motion X(k) − X(k−1) then; that motion before, over trust_window.
    std::array<double, max_trust_samples> recent_innovations{};
    std::array<double, max_trust_samples> recent_motion{};
    std::array<double, max_trust_samples> recent_desired{};  // (Xd(k) − Xd(k−1))² at the same samples
    int recent_next = 0, recent_count = 0;
    bool recent_open = false;  // the newest record awaits its judgement (begin_sample knows Xd(k))
    double motion_ms = 0.0;
    bool trusted = false;
    double variance = 0.0;  // φᵀPφ of the newest regressor, after its update
    long last_outlier = 0;  // `observed` at the last outlier (0: none)
    // With output_coupling: the readings X(k), X(k−1), ... as measured (NaN where bad), and the targets
    // the controller drives the axis to, Xd(k+d), Xd(k+d−1), ... (`targets_known` of them so far).
    std::array<double, max_history> readings{};
    std::array<double, max_history> targets{};
    int targets_known = 0;
  };
  std::vector<Axis> axes;
  std::vector<double> expected;  // the references the axes are expected to take this sample
  bool output_coupling = false;  // the readings and targets above are used (and saved)
  std::unique_ptr<PredictorState> clone() const override { return std::make_unique<SelfTuningState>(*this); }
  bool save(StateWriter& out) const override;
  bool load(StateReader& in) override;
};

class SelfTuningPredictor final : public Predictor {
 public:
  SelfTuningPredictor(int axes, SelfTuningOptions options);
  static std::vector<OptionProblem> problems(int axes, const SelfTuningOptions& options);
  std::string name() const override { return "self_tuning"; }
  std::string configuration() const override;  // every option (self_tuning.cpp)
  int horizon() const override { return options_.horizon; }
  const SelfTuningOptions& options() const { return options_; }
  std::unique_ptr<PredictorState> make_state() const override;
  void observe(PredictorState& state, const double* outputs, const double* applied) const override;
  void expect(PredictorState& state, const double* references) const override;
  void expect_outputs(PredictorState& state, const double* targets) const override;
  void begin_sample(PredictorState& state, const double* nominal) const override;
  bool ready(const PredictorState& state, int axis) const override;
  double predict(PredictorState& state, int axis, double reference) const noexcept override;
  double servo_alone(const PredictorState& state, int axis) const noexcept override;
  double sensitivity(PredictorState& state, int axis) const noexcept override;
  double sensitivity_beyond(PredictorState& state, int axis) const noexcept override;
  // With horizon = delay: the largest |zero| of β0 z^(nb−1) + β1 z^(nb−2) + ... (the identified input
  // polynomial, whose zeros are the poles of the d-step inverse); NaN for a longer horizon.
  double zero_radius(PredictorState& state, int axis) const noexcept override;

 private:
  void track_augment_response(SelfTuningState::Axis& axis, double applied) const;
  int parameters() const;
  int trust_samples() const;
  void judge(SelfTuningState::Axis& axis, double desired_step) const;  // the window rule's decision, in begin_sample
  int history_needed() const;                                          // samples of history a regressor reads
  bool incremental() const { return options_.model == ModelForm::incremental; }  // predicts increments
  bool has_prior(int axis) const;                                                // the axis starts from a prior
  RlsVector regressor(const SelfTuningState& state, int axis) const;
  double iterate_model(const SelfTuningState& state, int axis, double reference) const;
  // With output_coupling: the other axis's output at k + t (t ≤ 0 read, t > 0 its target).
  double coupled_output(const SelfTuningState::Axis& other, int t) const;

  int axes_;
  SelfTuningOptions options_;
};

}  // namespace kbc
