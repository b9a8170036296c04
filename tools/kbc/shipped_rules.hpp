// The rule files under rules/, compiled into kbc at build time (tools/CMakeLists.txt, kbc/rules/compiled.hpp).
// The kbc program registers them with kbc::sim (use_shipped.hpp), which offers them all to a scenario's engine;
// the engine runs the one whose fingerprint matches its rule base.
#pragma once

#include <vector>

#include "kbc/rules/compiled.hpp"

namespace kbc {

std::vector<const CompiledRuleBase*> shipped_compiled_rules();

}  // namespace kbc
