// Compiling a stack program into the fused accumulator program evaluate() runs (expression.hpp);
// internal to the expression compiler.
#pragma once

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

}  // namespace kbc::detail
