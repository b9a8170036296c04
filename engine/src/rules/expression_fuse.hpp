// Compiling a stack program into the fused accumulator program evaluate() runs (expression.hpp);
// internal to the expression compiler.
#pragma once

#include <utility>
#include <vector>

#include "kbc/rules/expression.hpp"

namespace kbc::detail {

// Where the two operands of a binary operation begin in `code` (the right one ends just before it).
struct Operands {
  int left = -1;
  int right = -1;
};

// The accumulator program for `code` (expression.hpp), or an empty one if it would need more stack
// than `max_stack` (it never should: fusing only removes pushes). A leaf on the left is fused only
// when no host call stands between it and its operation, so every slot and parameter is still read
// before or after the same host calls as in `code`.
std::vector<FusedInstruction> fuse(const std::vector<Instruction>& code, const std::vector<Operands>& operands,
                                   int max_stack);

// One program for a run of `set` actions: each value's fused program in turn, its result stored by store_slot into
// slot targets[i].second of pattern targets[i].first (each store seen by the values after it, as the actions run
// one by one). Empty when a value has no fused program.
std::vector<FusedInstruction> chain_stores(const std::vector<const Expression*>& values,
                                           const std::vector<std::pair<int, int>>& targets);

}  // namespace kbc::detail
