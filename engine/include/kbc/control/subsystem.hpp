// The lower-level subsystem seen from above: a servo and its plant, untouched, mapping the reference
// input Xr to the output X (Section II.B). A Subsystem is an immutable description; everything that
// changes lives in its SubsystemState, so a run can be cloned and replayed.
// A host that runs its own plant needs no Subsystem: the controller only sees X, Xd and a predictor.
// Subsystems serve the scenario runner (the CLI), tests, and the oracle predictor.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kbc {

class StateWriter;
class StateReader;

class SubsystemState {
 public:
  virtual ~SubsystemState() = default;
  virtual std::unique_ptr<SubsystemState> clone() const = 0;
  // Copies `other` (a state of the same subsystem) into this one without allocating.
  virtual void assign(const SubsystemState& other) = 0;
  // What changes, as bytes (kbc/rules/state_io.hpp), for a checkpoint; false, the default, when the subsystem
  // cannot. load() reads it into a state the same subsystem made; false when it does not fit.
  virtual bool save(StateWriter& /*out*/) const { return false; }
  virtual bool load(StateReader& /*in*/) { return false; }
};

// A closed loop from reference to output, the same for every axis and without coupling between them:
// X(k) = Σ alpha[i] X(k−1−i) + Σ beta[j] Xr(k−1−j).
struct NominalLoop {
  std::vector<double> alpha;
  std::vector<double> beta;
};

class Subsystem {
 public:
  virtual ~Subsystem() = default;
  virtual int axes() const = 0;
  virtual std::string axis_name(int axis) const = 0;
  // At rest, X(0) as the scenario sets it.
  virtual std::unique_ptr<SubsystemState> make_state() const = 0;
  // X(k) for every axis.
  virtual void output(const SubsystemState& state, double* outputs) const = 0;
  // X(k) as the servo's own sensor reads it, and so as a controller above it reads it: the true output
  // plus the measurement noise of a subsystem that models some. Never allocates.
  virtual void measure(const SubsystemState& state, double* measured) const { output(state, measured); }
  // Advances one sampling interval with the references held: X(k) -> X(k+1). Never allocates.
  virtual void step(SubsystemState& state, const double* references) const = 0;
  // The closed loop the servo was designed to give, its model taken as the plant (what `predictor.prior:
  // nominal` starts the self-tuning predictor from); nullopt, the default, when the subsystem does not know it.
  virtual std::optional<NominalLoop> nominal_loop() const { return std::nullopt; }
};

}  // namespace kbc
