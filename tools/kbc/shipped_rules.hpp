// The rule files under rules/, compiled into kbc at build time (tools/CMakeLists.txt, kbc/rules/compiled.hpp).
// A scenario offers them all to its engine, which runs the one whose fingerprint matches its rule base.
#pragma once

#include <vector>

#include "kbc/rules/compiled.hpp"

namespace kbc {

std::vector<const CompiledRuleBase*> shipped_compiled_rules();

}  // namespace kbc
