// kbc bench --axes (bench_replicated.hpp): replicated subsystems and their oracle.
#include "bench_replicated.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kbc/predictors/oracle.hpp"
#include "kbc/predictors/self_tuning.hpp"

namespace kbc::bench {

namespace {

// `copies` independent copies of a subsystem, side by side: the axes of copy i follow its axes.
class ReplicatedState final : public SubsystemState {
 public:
  std::unique_ptr<SubsystemState> clone() const override {
    auto out = std::make_unique<ReplicatedState>();
    for (const auto& c : copies) out->copies.push_back(c->clone());
    return out;
  }
  void assign(const SubsystemState& other) override {
    const auto& o = static_cast<const ReplicatedState&>(other);
    for (std::size_t i = 0; i < copies.size(); ++i) copies[i]->assign(*o.copies[i]);
  }
  std::vector<std::unique_ptr<SubsystemState>> copies;
};

class Replicated final : public Subsystem {
 public:
  Replicated(std::shared_ptr<const Subsystem> base, int copies) : base_(std::move(base)), copies_(copies) {}
  int axes() const override { return base_->axes() * copies_; }
  std::string axis_name(int axis) const override {
    return base_->axis_name(axis % base_->axes()) + std::to_string(axis / base_->axes());
  }
  std::unique_ptr<SubsystemState> make_state() const override {
    auto s = std::make_unique<ReplicatedState>();
    for (int i = 0; i < copies_; ++i) s->copies.push_back(base_->make_state());
    return s;
  }
  void output(const SubsystemState& state, double* outputs) const override {
    const auto& s = static_cast<const ReplicatedState&>(state);
    for (int i = 0; i < copies_; ++i) base_->output(*s.copies[i], outputs + i * base_->axes());
  }
  void step(SubsystemState& state, const double* references) const override {
    auto& s = static_cast<ReplicatedState&>(state);
    for (int i = 0; i < copies_; ++i) base_->step(*s.copies[i], references + i * base_->axes());
  }
  const Subsystem& base() const { return *base_; }
  int copies() const { return copies_; }

 private:
  std::shared_ptr<const Subsystem> base_;
  int copies_;
};

// The oracle on replicated axes: a prediction for an axis steps only the copy that axis belongs to,
// so that its cost does not grow with the number of axes (the copies are independent).
class ReplicatedOracleState final : public PredictorState, public PlantObserver {
 public:
  const ReplicatedState* truth = nullptr;
  void track(const SubsystemState* state) override { truth = static_cast<const ReplicatedState*>(state); }
  PlantObserver* plant_observer() noexcept override { return this; }
  std::vector<std::unique_ptr<SubsystemState>> scratch;
  std::vector<double> nominal, references, outputs;
};

class ReplicatedOracle final : public Predictor {
 public:
  ReplicatedOracle(std::shared_ptr<const Replicated> subsystem, int horizon)
      : subsystem_(std::move(subsystem)), horizon_(horizon) {}
  std::string name() const override { return "oracle"; }
  int horizon() const override { return horizon_; }
  std::unique_ptr<PredictorState> make_state() const override {
    auto s = std::make_unique<ReplicatedOracleState>();
    for (int i = 0; i < subsystem_->copies(); ++i) s->scratch.push_back(subsystem_->base().make_state());
    const std::size_t n = static_cast<std::size_t>(subsystem_->axes());
    s->nominal.assign(n, 0.0);
    s->references.assign(n, 0.0);
    s->outputs.assign(n, 0.0);
    return s;
  }
  void observe(PredictorState&, const double*, const double*) const override {}
  void begin_sample(PredictorState& state, const double* nominal) const override {
    auto& s = static_cast<ReplicatedOracleState&>(state);
    std::copy(nominal, nominal + s.nominal.size(), s.nominal.begin());
  }
  bool ready(const PredictorState& state, int) const override {
    return static_cast<const ReplicatedOracleState&>(state).truth != nullptr;
  }
  double predict(PredictorState& state, int axis, double reference) const noexcept override {
    auto& s = static_cast<ReplicatedOracleState&>(state);
    if (!s.truth) return std::nan("");
    const int m = subsystem_->base().axes();
    const int copy = axis / m;
    s.scratch[copy]->assign(*s.truth->copies[copy]);
    double* refs = s.references.data() + copy * m;
    std::copy(s.nominal.begin() + copy * m, s.nominal.begin() + (copy + 1) * m, refs);
    refs[axis % m] = reference;
    for (int i = 0; i < horizon_; ++i) subsystem_->base().step(*s.scratch[copy], refs);
    subsystem_->base().output(*s.scratch[copy], s.outputs.data() + copy * m);
    return s.outputs[axis];
  }

 private:
  std::shared_ptr<const Replicated> subsystem_;
  int horizon_;
};

}  // namespace

ReplicatedLoop replicate(const Scenario& scenario, int axes) {
  auto replicated = std::make_shared<Replicated>(scenario.subsystem, axes / scenario.subsystem->axes());
  ReplicatedLoop out;
  out.subsystem = replicated;
  if (scenario.predictor.type == "oracle")
    out.predictor = std::make_shared<ReplicatedOracle>(replicated, scenario.predictor.horizon);
  else out.predictor = std::make_shared<SelfTuningPredictor>(axes, scenario.predictor.self_tuning);
  return out;
}

void track(PredictorState& state, const SubsystemState* truth) {
  if (PlantObserver* observer = state.plant_observer()) observer->track(truth);
}

}  // namespace kbc::bench
