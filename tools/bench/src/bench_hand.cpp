// The hand-written search (see bench_hand.hpp). Every expression is written in the order the rules
// of rules/paper.yaml write it, so that the floating-point results are the same.
#include "bench_hand.hpp"

#include <algorithm>
#include <cmath>

namespace kbc::bench {

std::optional<HandParameters> hand_parameters(const RuleBase& rules, const std::vector<ParameterValue>& parameters,
                                              std::string& why_not) {
  HandParameters p;
  auto value = [&](const char* name, double& out, bool required) {
    const auto index = rules.find_parameter(name);
    if (!index) {
      if (required) why_not = std::string("the rule base has no parameter '") + name + "'";
      return !required;
    }
    out = static_cast<std::size_t>(*index) < parameters.size() ? parameters[*index].value
                                                               : rules.parameters[*index].value;
    return true;
  };
  for (const char* rule : {"start_at_root", "remember_best", "converged", "timeout", "increase", "decrease"})
    if (!rules.find_rule(rule)) {
      why_not = std::string("the rule base has no rule '") + rule + "' of the paper's search";
      return std::nullopt;
    }
  if (!value("K", p.K, true) || !value("eps", p.eps, true) || !value("a0", p.a0, true) || !value("b0", p.b0, true) ||
      !value("N", p.N, true))
    return std::nullopt;
  p.stop_at_bound = rules.find_rule("stop_at_bound").has_value();
  p.learn = rules.find_rule("learn_from_sample").has_value();
  p.modify_K = rules.find_parameter("K_low") && rules.find_parameter("K_high");
  if (!p.stop_at_bound) p.bound_action = 0;
  value("delta", p.delta, false);
  value("bound_action", p.bound_action, false);
  value("K_low", p.K_low, false);
  value("K_high", p.K_high, false);
  value("learn_start", p.learn_start, false);
  value("learn_rate", p.learn_rate, false);
  if (p.learn_start != 0) {
    why_not = "the hand-written search starts at the root only (learn_start = 0)";
    return std::nullopt;
  }
  double max_dc = 0;
  value("max_dc", max_dc, false);
  if (max_dc != 0) {
    why_not = "the hand-written search does not confine c to the last augment +- max_dc (max_dc = 0)";
    return std::nullopt;
  }
  if (p.bound_action != 0 && p.bound_action != 3) {
    why_not = "the hand-written search implements bound_action 0 and 3 only";
    return std::nullopt;
  }
  return p;
}

HandWrittenController::HandWrittenController(std::shared_ptr<const Predictor> predictor, int axes,
                                             const HandParameters& parameters, double output_low, double output_high)
    : predictor_(std::move(predictor)),
      state_(predictor_->make_state()),
      p_(parameters),
      axes_(axes),
      desired_(axes, 0.0),
      observed_(axes, 0.0),
      applied_(axes, 0.0),
      expected_(axes, 0.0),
      output_low_(output_low),
      output_high_(output_high) {}

double HandWrittenController::predict(int axis, double augment) noexcept {
  ++predictions_;
  const double predicted = predictor_->predict(*state_, axis, desired_[axis] + augment);
  if (!std::isfinite(predicted)) axes_[axis].fault = true;
  return predicted;
}

// One axis's search: the root node, then the first rule that holds, by salience, until none does.
void HandWrittenController::search(int axis, double target) noexcept {
  Axis& x = axes_[axis];
  ++counts_.new_sample;
  double a = p_.a0, b = p_.b0, c = 0;
  double e = predict(axis, 0) - target;
  double best_c = 0, best_e = e;
  int iter = 0, dir = 0, turns = 0;
  bool done = false;
  for (;;) {
    if (std::fabs(e) < std::fabs(best_e)) {  // remember_best (salience 40)
      best_c = c;
      best_e = e;
      ++counts_.remember_best;
    }
    if (std::fabs(e) <= p_.eps) {  // converged (30)
      done = true;
      ++counts_.converged;
      break;
    }
    const bool outside = std::fabs(e) > p_.eps;  // false for NaN: then no rule holds
    if (outside && p_.bound_action == 3 &&
        ((p_.b0 - c < p_.delta && e < 0) || (c - p_.a0 < p_.delta && e > 0))) {  // stop_at_bound (24)
      c = best_c;
      e = best_e;
      done = true;
      ++counts_.stop_at_bound;
      break;
    }
    if (outside && iter >= p_.N) {  // timeout (20)
      c = best_c;
      e = best_e;
      done = true;
      if (p_.modify_K) p_.K = 2 * turns >= iter ? (p_.K + p_.K_high) / 2 : (p_.K + p_.K_low) / 2;
      ++counts_.timeout;
      break;
    }
    if (e < 0 && outside && iter < p_.N) {  // increase (10): [c, b]
      a = c;
      c = b - (b - c) * p_.K;
      ++iter;
      turns = turns + (dir == -1 ? 1 : 0);
      dir = 1;
      e = predict(axis, c) - target;
      ++counts_.increase;
    } else if (e > 0 && outside && iter < p_.N) {  // decrease (10): [a, c]
      b = c;
      c = a + (b - a) * p_.K;
      ++iter;
      turns = turns + (dir == 1 ? 1 : 0);
      dir = -1;
      e = predict(axis, c) - target;
      ++counts_.decrease;
    } else {
      break;  // e is NaN: no rule holds, the node stays as it is
    }
  }
  x.augment = c;
  x.iterations = iter;
  x.searched = done;
}

// learn_from_sample: the final augment and how the two guesses of it did.
void HandWrittenController::learn(int axis) noexcept {
  Experience& x = axes_[axis].experience;
  const double c = axes_[axis].augment;
  ++counts_.learn;
  x.err_hold = x.count >= 2
                   ? x.err_hold + (std::pow(c - x.last_c, 2) - x.err_hold) * std::max(p_.learn_rate, 1 / (x.count - 1))
                   : 0;
  x.err_trend = x.count >= 2 ? x.err_trend + (std::pow(c - x.last_c - x.last_dc, 2) - x.err_trend) *
                                                 std::max(p_.learn_rate, 1 / (x.count - 1))
                             : 0;
  x.last_dc = x.count >= 1 ? c - x.last_c : 0;
  x.last_c = c;
  x.count = x.count + 1;
}

void HandWrittenController::step(const SampleInput& input, double* references) noexcept {
  const int n = static_cast<int>(axes_.size());
  const long firings_before = counts_.firings();
  for (int axis = 0; axis < n; ++axis) {
    desired_[axis] = input.desired[axis];
    const double y = input.outputs[axis];
    observed_[axis] = std::isfinite(y) && y >= output_low_ && y <= output_high_ ? y : std::nan("");
    axes_[axis].fault = false;
  }
  predictor_->observe(*state_, observed_.data(), first_sample_ ? observed_.data() : applied_.data());
  first_sample_ = false;
  for (int axis = 0; axis < n; ++axis) expected_[axis] = input.desired[axis] + axes_[axis].reported;
  predictor_->expect(*state_, expected_.data());
  predictor_->expect_outputs(*state_, input.target);
  predictor_->begin_sample(*state_, input.desired);
  predictions_ = 0;
  for (int axis = 0; axis < n; ++axis) {
    Axis& x = axes_[axis];
    x.ready = predictor_->ready(*state_, axis) && std::isfinite(input.desired[axis]) &&
              std::isfinite(input.target[axis]) && !std::isnan(observed_[axis]);
    x.iterations = 0;
    if (x.ready) search(axis, input.target[axis]);
  }
  if (p_.learn)
    for (int axis = 0; axis < n; ++axis)
      if (axes_[axis].ready && axes_[axis].searched) learn(axis);
  last_predictions_ = predictions_;
  last_firings_ = counts_.firings() - firings_before;
  for (int axis = 0; axis < n; ++axis) {
    Axis& x = axes_[axis];
    const bool passed = !x.ready || x.fault || !std::isfinite(x.augment);
    x.reported = passed ? 0.0 : x.augment;
    references[axis] = input.desired[axis] + x.reported;
    x.predicted_output = passed ? std::nan("") : predictor_->predict(*state_, axis, references[axis]);
    applied_[axis] = references[axis];
  }
}

}  // namespace kbc::bench
