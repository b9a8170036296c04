// The paper's search written by hand in C++: the yardstick `kbc bench` measures the rule engine
// against. It is the paper's search, exactly, with the decisions of the rules of
// rules/paper.yaml that fire when learn_start = 0 and bound_action is 0 (off) or 3 (stop with the
// best c): start at the root, remember_best, converged, stop_at_bound, timeout (with its change of
// K), increase, decrease; and the learn group's experience statistics, so both do the same work.
// Around the search it does what Controller::step does outside the engine (measurement check,
// observe, expect, begin_sample, readiness, fall-back to Xd, the reported predicted output), calling
// the same Predictor through the same interface in the same order, so that its references agree with
// the engine's to the last bit and the ratio of the two times is the cost of the engine.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kbc/control/controller.hpp"
#include "kbc/control/predictor.hpp"
#include "kbc/rules/rule_base.hpp"

namespace kbc::bench {

// The parameters of rules/paper.yaml that the search reads.
struct HandParameters {
  double K = 0.6, eps = 0.01, a0 = -30, b0 = 30, N = 60;
  double delta = 0.05, bound_action = 3, K_low = 0.1, K_high = 0.9;
  double learn_start = 0, learn_rate = 0.2;
  // Which of the paper's monitors the rule base has (the copy in the allocation test has fewer).
  bool stop_at_bound = true, modify_K = true, learn = true;
};

// The values `parameters` gives the rule base's parameters, by name; nullopt (with the reason)
// when the rule base is not the paper's search or a setting the hand-written loop does not
// implement is on (learn_start = 1, bound_action 1 or 2).
std::optional<HandParameters> hand_parameters(const RuleBase& rules, const std::vector<ParameterValue>& parameters,
                                              std::string& why_not);

// Decisions made, by the rule of rules/paper.yaml that makes the same decision.
struct HandCounts {
  long new_sample = 0, remember_best = 0, converged = 0, stop_at_bound = 0, timeout = 0, increase = 0, decrease = 0,
       learn = 0;
  // As Engine::run counts them: forward firings; start_at_root is a proof step inside new_sample's.
  long firings() const {
    return new_sample + remember_best + converged + stop_at_bound + timeout + increase + decrease + learn;
  }
};

class HandWrittenController {
 public:
  HandWrittenController(std::shared_ptr<const Predictor> predictor, int axes, const HandParameters& parameters,
                        double output_low = -1e300, double output_high = 1e300);

  // One sampling interval, as Controller::step: observe, begin the sample, search every ready axis.
  void step(const SampleInput& input, double* references) noexcept;

  PredictorState& predictor_state() { return *state_; }
  int iterations(int axis) const { return axes_[axis].iterations; }
  int last_predictions() const { return last_predictions_; }
  long last_firings() const { return last_firings_; }
  double augment(int axis) const { return axes_[axis].augment; }
  double K() const { return p_.K; }
  const HandCounts& counts() const { return counts_; }
  // The learn group's statistics of an axis (slots of the `experience` template).
  struct Experience {
    double count = 0, last_c = 0, last_dc = 0, err_hold = 0, err_trend = 0;
  };
  const Experience& experience(int axis) const { return axes_[axis].experience; }

 private:
  struct Axis {
    double augment = 0, reported = 0, predicted_output = 0;
    int iterations = 0;
    bool ready = false, searched = false, fault = false;
    Experience experience;
  };
  double predict(int axis, double augment) noexcept;
  void search(int axis, double target) noexcept;
  void learn(int axis) noexcept;

  std::shared_ptr<const Predictor> predictor_;
  std::unique_ptr<PredictorState> state_;
  HandParameters p_;
  std::vector<Axis> axes_;
  std::vector<double> desired_, observed_, applied_, expected_;
  double output_low_, output_high_;
  HandCounts counts_;
  int predictions_ = 0, last_predictions_ = 0;
  long last_firings_ = 0;
  bool first_sample_ = true;
};

}  // namespace kbc::bench
