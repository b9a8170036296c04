// Oracle predictor (see oracle.hpp).
#include "kbc/predictors/oracle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kbc/rules/state_io.hpp"

namespace kbc {

std::unique_ptr<PredictorState> OracleState::clone() const {
  auto copy = std::make_unique<OracleState>();
  copy->truth = truth;
  copy->scratch = scratch->clone();
  copy->nominal = nominal;
  copy->expected = expected;
  copy->references = references;
  copy->outputs = outputs;
  copy->servo = servo->clone();
  copy->servo_started = servo_started;
  copy->servo_outputs = servo_outputs;
  return copy;
}

template <class Archive>
static bool visit_state(Archive& a, OracleState& s) {
  const std::size_t n = s.nominal.size();
  for (auto* v : {&s.nominal, &s.expected, &s.references, &s.outputs, &s.servo_outputs}) {
    a.field(*v);
    if constexpr (Archive::reading) a.expect(v->size(), n, "the oracle's axes");
  }
  a.field(s.servo_started);
  if (!a.ok()) return false;
  if constexpr (Archive::reading) return s.scratch->load(a) && s.servo->load(a);
  else return s.scratch->save(a) && s.servo->save(a);
}

bool OracleState::save(StateWriter& out) const { return visit_state(out, const_cast<OracleState&>(*this)); }

bool OracleState::load(StateReader& in) { return visit_state(in, *this) && in.ok(); }

OraclePredictor::OraclePredictor(std::shared_ptr<const Subsystem> subsystem, int horizon)
    : subsystem_(std::move(subsystem)), horizon_(horizon) {
  if (!subsystem_) throw std::invalid_argument("invalid oracle predictor: it needs the subsystem it predicts");
  if (horizon_ < 1 || horizon_ > 8)
    throw std::invalid_argument("invalid oracle predictor: horizon must be between 1 and 8");
}

std::unique_ptr<PredictorState> OraclePredictor::make_state() const {
  auto state = std::make_unique<OracleState>();
  state->scratch = subsystem_->make_state();
  const std::size_t n = static_cast<std::size_t>(subsystem_->axes());
  state->nominal.assign(n, 0.0);
  state->expected.assign(n, NAN);
  state->references.assign(n, 0.0);
  state->outputs.assign(n, 0.0);
  state->servo = subsystem_->make_state();
  state->servo_outputs.assign(n, NAN);
  return state;
}

void OraclePredictor::expect(PredictorState& state, const double* references) const {
  auto& s = static_cast<OracleState&>(state);
  std::copy(references, references + s.expected.size(), s.expected.begin());
}

// The servo alone starts as the truth at the first sample and is stepped with the last sample's Xd,
// so it sees the same noise as the baseline run (the copy includes the noise generator).
void OraclePredictor::observe(PredictorState& state, const double*, const double*) const {
  auto& s = static_cast<OracleState&>(state);
  if (!s.truth) return;
  if (!s.servo_started) {
    s.servo->assign(*s.truth);
    s.servo_started = true;
  } else {
    subsystem_->step(*s.servo, s.nominal.data());
  }
  subsystem_->output(*s.servo, s.servo_outputs.data());
}

double OraclePredictor::servo_alone(const PredictorState& state, int axis) const noexcept {
  return static_cast<const OracleState&>(state).servo_outputs[static_cast<std::size_t>(axis)];
}

double OraclePredictor::sensitivity(PredictorState& state, int axis) const noexcept {
  auto& s = static_cast<OracleState&>(state);
  const double at = s.nominal[static_cast<std::size_t>(axis)];
  return predict(state, axis, at + 1.0) - predict(state, axis, at);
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
