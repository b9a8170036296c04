// For the tests that check what the self-tuning predictor computes from a known model: sets axis 0's
// second-order model θ = [α1 α2 β1 β2] by hand and returns that axis, to set its histories.
#pragma once

#include "kbc/predictors/self_tuning.hpp"

inline kbc::SelfTuningState::Axis& hand_set_model(kbc::PredictorState& state, double a1, double a2, double b1, double b2) {
  auto& axis = static_cast<kbc::SelfTuningState&>(state).axes[0];
  kbc::RlsVector theta(4);
  theta << a1, a2, b1, b2;
  axis.rls.set_theta(theta);
  return axis;
}
