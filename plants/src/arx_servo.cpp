// ARX plant + proportional servo (see arx_servo.hpp).
#include "kbc/plants/arx_servo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kbc/rules/state_io.hpp"

namespace kbc {

void ArxServoState::assign(const SubsystemState& other) {
  const auto& o = static_cast<const ArxServoState&>(other);
  std::copy(o.y.begin(), o.y.end(), y.begin());  // same subsystem: same sizes, no allocation
  std::copy(o.u.begin(), o.u.end(), u.begin());
  sample = o.sample;
  // The generator's 2.5 KB only where step() draws from it: the oracle predictor assigns a state
  // before each prediction, and copying an unused generator was most of its cost.
  if (o.noisy) noise = o.noise;
  noisy = o.noisy;
}

template <class Archive>
static void visit_state(Archive& a, ArxServoState& s) {
  static_assert(std::is_trivially_copyable_v<std::mt19937_64>, "the generator is saved as its bytes");
  std::uint64_t sizes[2] = {s.y.size(), s.u.size()};
  a.field(sizes);
  if constexpr (Archive::reading) {
    a.expect(sizes[0], s.y.size(), "the ARX plant's output history");
    a.expect(sizes[1], s.u.size(), "the ARX plant's input history");
    if (!a.ok()) return;
  }
  a.bytes(s.y.data(), s.y.size() * sizeof(double));
  a.bytes(s.u.data(), s.u.size() * sizeof(double));
  a.field(s.sample);
  a.field(s.noise);
  a.field(s.noisy);
}

bool ArxServoState::save(StateWriter& out) const {
  visit_state(out, const_cast<ArxServoState&>(*this));
  return true;
}

bool ArxServoState::load(StateReader& in) {
  visit_state(in, *this);
  return in.ok();
}

namespace {
// history[0] is the newest value: every value moves one older, the oldest drops out. A plain loop: the
// histories hold a few values, and this runs once per sample and d times per oracle prediction.
void shift_in(std::vector<double>& history, double newest) {
  for (std::size_t i = history.size() - 1; i > 0; --i) history[i] = history[i - 1];
  history[0] = newest;
}
}  // namespace

ArxServo::ArxServo(ArxServoModel model) : model_(std::move(model)) {
  long previous = -1;
  for (const auto& c : model_.changes) {
    if (c.a.size() != model_.a.size() || c.b.size() != model_.b.size())
      throw std::invalid_argument("ARX plant: a change must keep the plant's orders");
    if (c.at <= previous) throw std::invalid_argument("ARX plant: changes must be at increasing samples from 0");
    previous = c.at;
  }
}

std::unique_ptr<SubsystemState> ArxServo::make_state() const {
  auto state = std::make_unique<ArxServoState>();
  state->y.assign(std::max<std::size_t>(model_.a.size(), 1), model_.initial_output);
  state->u.assign(std::max<std::size_t>(model_.b.size(), 1), 0.0);
  state->noise.seed(model_.noise_seed);
  state->noisy = model_.noise_std > 0.0;
  return state;
}

void ArxServo::output(const SubsystemState& state, double* outputs) const {
  outputs[0] = static_cast<const ArxServoState&>(state).y[0];
}

void ArxServo::measure(const SubsystemState& state, double* measured) const {
  const auto& s = static_cast<const ArxServoState&>(state);
  measured[0] = s.y[0] + model_.sensor.at(s.sample, 0);
}

void ArxServo::step(SubsystemState& state, const double* references) const {
  auto& s = static_cast<ArxServoState&>(state);
  const double fed_back = model_.sensor.active() ? s.y[0] + model_.sensor.at(s.sample, 0) : s.y[0];
  const double u_now = model_.kp * (references[0] - fed_back);  // u(k)
  shift_in(s.u, u_now);                                         // u(k) becomes the newest
  const ArxCoefficientChange* change = nullptr;
  for (const auto& c : model_.changes)  // a few at most: the last one reached applies
    if (s.sample >= c.at) change = &c;
  const std::vector<double>& a = change ? change->a : model_.a;
  const std::vector<double>& b = change ? change->b : model_.b;
  double next = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) next += a[i] * s.y[i];
  for (std::size_t j = 0; j < b.size(); ++j) next += b[j] * s.u[j];
  if (model_.noise_std > 0.0) {
    // Box-Muller on the state's own generator: std::normal_distribution caches a value outside it.
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const double u1 = 1.0 - uniform(s.noise), u2 = uniform(s.noise);
    next += model_.noise_std * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  shift_in(s.y, next);
  ++s.sample;
}

std::optional<NominalLoop> ArxServo::nominal_loop() const {
  NominalLoop loop;
  loop.alpha.assign(std::max(model_.a.size(), model_.b.size()), 0.0);
  loop.beta.assign(model_.b.size(), 0.0);
  for (std::size_t i = 0; i < model_.a.size(); ++i) loop.alpha[i] += model_.a[i];
  for (std::size_t j = 0; j < model_.b.size(); ++j) {
    loop.alpha[j] -= model_.kp * model_.b[j];
    loop.beta[j] = model_.kp * model_.b[j];
  }
  return loop;
}

}  // namespace kbc
