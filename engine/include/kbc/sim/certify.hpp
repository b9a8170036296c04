// What `kbc validate` certifies about a rule base beyond loading it: the premises of the paper's
// Section IV that the file decides (K in (0, 1), eps > 0, a0 < 0 < b0, as ranges and requirements
// declare them), that the search rules move the augment toward the side the error's sign demands
// (checked by firing them on many random search nodes), and rules that may re-trigger themselves.
#pragma once

#include <ostream>

#include "kbc/rules/rule_base.hpp"

namespace kbc::sim {

struct Certificate {
  int certified = 0;  // premises and properties that hold
  int warnings = 0;
  int failures = 0;  // properties that do not hold
};

Certificate certify(const RuleBase& rules, std::ostream& out);

}  // namespace kbc::sim
