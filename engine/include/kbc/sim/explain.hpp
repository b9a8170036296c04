// `kbc explain`: for one sample, the rule firings in order with the values each saw, the goal proofs,
// and the reference chosen; with a rule name, why that rule did not fire (which condition failed,
// with which values, at each point of the sample).
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "kbc/control/controller.hpp"

namespace kbc::sim {

struct ExplainRequest {
  long step = 0;
  int axis = 0;
  std::optional<std::string> why_not;  // a rule name
};

// Writes the explanation of the sample just stepped (tracing was on for it).
void explain_sample(std::ostream& out, const Controller& controller, const ExplainRequest& request,
                    const std::string& axis_name, double desired, double target, double output);

}  // namespace kbc::sim
