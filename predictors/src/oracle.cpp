// Oracle predictor (see oracle.hpp).
#include "kbc/predictors/oracle.hpp"

#include <algorithm>
#include <cmath>

namespace kbc {

OraclePredictor::OraclePredictor(std::shared_ptr<const Subsystem> subsystem, int horizon)
    : subsystem_(std::move(subsystem)), horizon_(horizon) {}

std::unique_ptr<PredictorState> OraclePredictor::make_state() const {
  auto state = std::make_unique<OracleState>();
  state->scratch = subsystem_->make_state();
  const std::size_t n = static_cast<std::size_t>(subsystem_->axes());
  state->nominal.assign(n, 0.0);
  state->expected.assign(n, NAN);
  state->references.assign(n, 0.0);
  state->outputs.assign(n, 0.0);
  return state;
}

void OraclePredictor::expect(PredictorState& state, const double* references) const {
  auto& s = static_cast<OracleState&>(state);
  std::copy(references, references + s.expected.size(), s.expected.begin());
}

void OraclePredictor::begin_sample(PredictorState& state, const double* nominal) const {
  auto& s = static_cast<OracleState&>(state);
  std::copy(nominal, nominal + s.nominal.size(), s.nominal.begin());
}

bool OraclePredictor::ready(const PredictorState& state, int) const {
  return static_cast<const OracleState&>(state).truth != nullptr;
}

double OraclePredictor::predict(PredictorState& state, int axis, double reference) const noexcept {
  auto& s = static_cast<OracleState&>(state);
  if (!s.truth) return std::nan("");
  s.scratch->assign(*s.truth);
  for (std::size_t a = 0; a < s.references.size(); ++a)  // the others as expected, else at Xd
    s.references[a] = std::isnan(s.expected[a]) ? s.nominal[a] : s.expected[a];
  s.references[axis] = reference;
  for (int i = 0; i < horizon_; ++i) subsystem_->step(*s.scratch, s.references.data());
  subsystem_->output(*s.scratch, s.outputs.data());
  return s.outputs[axis];
}

}  // namespace kbc
