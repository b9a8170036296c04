// kbc bench --axes N: N / m independent copies of a subsystem of m axes, side by side, and the
// predictor on them (the oracle predicts an axis from its own copy, so that a prediction's cost does
// not grow with the number of axes).
#pragma once

#include <memory>

#include "kbc/control/predictor.hpp"
#include "kbc/sim/scenario.hpp"

namespace kbc::bench {

using namespace kbc::sim;  // what the benchmarks measure

struct ReplicatedLoop {
  std::shared_ptr<const Subsystem> subsystem;
  std::shared_ptr<const Predictor> predictor;
};

// `axes` must be a multiple of the scenario's subsystem's axes.
ReplicatedLoop replicate(const Scenario& scenario, int axes);

// Points an oracle's state (the scenario's or the replicated one) at the subsystem state it predicts
// from; any other predictor's state is left alone.
void track(PredictorState& state, const SubsystemState* truth);

}  // namespace kbc::bench
