// For the tests that check what the self-tuning predictor computes from a known model: sets axis 0's
// second-order model θ = [α1 α2 β1 β2] by hand and returns that axis, to set its histories.
#pragma once

#include <memory>

#include "kbc/predictors/self_tuning.hpp"

inline kbc::SelfTuningState::Axis& hand_set_model(kbc::PredictorState& state, double a1, double a2, double b1,
                                                  double b2) {
  auto& axis = static_cast<kbc::SelfTuningState&>(state).axes[0];
  kbc::RlsVector theta(4);
  theta << a1, a2, b1, b2;
  axis.rls.set_theta(theta);
  return axis;
}

// A one-axis predictor with `options` and its state, axis 0's model set by hand:
//   auto& [predictor, state, axis] = hand_set;
struct HandSetPredictor {
  HandSetPredictor(const kbc::SelfTuningOptions& options, double a1, double a2, double b1, double b2)
      : predictor(1, options), state(predictor.make_state()), axis(hand_set_model(*state, a1, a2, b1, b2)) {}
  kbc::SelfTuningPredictor predictor;
  std::unique_ptr<kbc::PredictorState> state;
  kbc::SelfTuningState::Axis& axis;
};
