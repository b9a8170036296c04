// A scenario: subsystem + trajectory + predictor + rule base + parameters, loaded from YAML with
// every problem reported as FILE:LINE:COL (see README.md, "Scenario files").
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kbc/control/controller.hpp"
#include "kbc/control/subsystem.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "kbc/sim/faults.hpp"
#include "kbc/sim/trajectory.hpp"

namespace kbc::sim {

struct PredictorSpec {
  std::string type = "self_tuning";  // self_tuning | oracle | a host's (registry.hpp)
  int horizon = 1;
  SelfTuningOptions self_tuning;
  std::shared_ptr<const Predictor> registered;  // a host's type: the predictor its factory made
};

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  long steps = 0;
  double sample_time = 1.0;
  std::shared_ptr<const Subsystem> subsystem;
  SourceLocation plant_where;  // the scenario's `plant:`, where a plant that overflows is reported
  std::shared_ptr<const Trajectory> trajectory;
  PredictorSpec predictor;
  std::shared_ptr<const RuleBase> rules;
  std::vector<ParameterValue> parameters;
  ControllerOptions controller;
  // The answer the stand-in operator gives when the rules ask for a new bound: the bound times this.
  double operator_factor = 2.0;
  std::vector<FaultSpec> faults;  // injected into the controlled run (scenario key `faults:`)
};

// Samples of the servo alone (Xr = Xd) that loading simulates; a run checks all of them before it starts.
inline constexpr long baseline_check_samples = 10000;

// The first output X(k) of the servo alone that is not finite or beyond max_signal_magnitude (trajectory.hpp).
struct BaselineOverflow {
  long sample = 0;
  int axis = 0;
  double value = 0;
  std::string message(const Subsystem& plant) const;
};
// Simulates the servo alone, Xr(k) = Xd(k), and checks X(0) .. X(samples).
std::optional<BaselineOverflow> baseline_overflow(const Subsystem& plant, const Trajectory& xd, long samples);

// KEY.PATH=VALUE assignments applied to the scenario's YAML before it is read. Problems with the value
// are reported at `option`, the option as given ("--grid K=2", "--steps 5"); when empty, "--set PATH=VALUE".
struct Override {
  std::string path;
  std::string value;
  std::string option = {};
};

// Whether a problem is located on the command line (at an option such as --set) rather than in a file.
bool on_command_line(const SourceLocation& where);

std::optional<Scenario> load_scenario(const std::string& path, const std::vector<Override>& overrides,
                                      Diagnostics& diagnostics);
// Steps a scenario may run (its `steps:`, or --steps).
inline constexpr long max_scenario_steps = 100000000;

// Parses "KEY.PATH=VALUE"; nullopt when malformed.
std::optional<Override> parse_override(const std::string& text);

// Builds the predictor the scenario names (the oracle needs the subsystem).
std::shared_ptr<const Predictor> make_predictor(const Scenario& scenario);

}  // namespace kbc::sim
