// Learned knowledge that survives a run (`kbc run --save-learned FILE`, `--load-learned FILE`): the
// per-axis facts of the rule base's `controller.learned` template, and the parameters the rules
// changed during the run (a modified K, widened bounds), as YAML.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kbc/control/controller.hpp"
#include "kbc/sim/atomic_write.hpp"

namespace kbc::sim {

struct LearnedKnowledge {
  std::vector<std::vector<double>> facts;          // per axis, the template's slots in order
  std::vector<std::pair<int, double>> parameters;  // parameter index, value
};

// Writes what the controller's rules learned (whole or not at all: write_file_atomically); `initial` are the
// parameter values the run started with. On failure the status holds 73 or 74 and the message.
WriteStatus save_learned(const std::string& path, const Controller& controller,
                         const std::vector<ParameterValue>& initial);
// Reads a learned file and checks that it fits this rule base and number of axes: its parameters against
// their ranges and the rule base's `require:` (on `starting`, the run's values, with the learned ones in
// their place), its facts against the template's slot ranges, at most one fact per axis. Any problem:
// nullopt, with every problem in `diagnostics` (FILE:LINE:COL), and nothing to apply.
std::optional<LearnedKnowledge> load_learned(const std::string& path, const RuleBase& rules,
                                             const std::vector<ParameterValue>& starting, int axes,
                                             Diagnostics& diagnostics);
void apply_learned(const LearnedKnowledge& knowledge, Controller& controller);

}  // namespace kbc::sim
