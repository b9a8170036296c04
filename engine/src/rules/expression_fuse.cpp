// The fused accumulator program (expression_fuse.hpp): which leaves fold into the operation that uses
// them, and the load/push and plain/_pop forms chosen from the stack depth.
#include "rules/expression_fuse.hpp"

#include <algorithm>
#include <optional>

namespace kbc::detail {

namespace {

bool is_leaf(OpCode op) { return op == OpCode::constant || op == OpCode::slot || op == OpCode::parameter; }
bool is_binary(OpCode op) { return op >= OpCode::add && op <= OpCode::not_equal; }

// `first` names the first of three instructions that take a slot, a parameter and a constant, in
// that order (see KBC_FUSED_OPS); the one for `leaf`.
FusedOp leaf_form(FusedOp first, OpCode leaf) {
  const int offset = leaf == OpCode::slot ? 0 : leaf == OpCode::parameter ? 1 : 2;
  return static_cast<FusedOp>(static_cast<int>(first) + offset);
}
// The generic (popping) form of a binary operation; its slot, parameter and constant forms follow it.
FusedOp popping_form(OpCode op) {
  switch (op) {
    case OpCode::add: return FusedOp::add;
    case OpCode::subtract: return FusedOp::subtract;
    case OpCode::multiply: return FusedOp::multiply;
    case OpCode::divide: return FusedOp::divide;
    case OpCode::modulo: return FusedOp::modulo;
    case OpCode::power: return FusedOp::power;
    case OpCode::less: return FusedOp::less;
    case OpCode::less_equal: return FusedOp::less_equal;
    case OpCode::greater: return FusedOp::greater;
    case OpCode::greater_equal: return FusedOp::greater_equal;
    case OpCode::equal: return FusedOp::equal;
    default: return FusedOp::not_equal;
  }
}
// `op` with `leaf` as its right operand taken from the instruction; nullopt when there is none.
std::optional<FusedOp> with_right_leaf(OpCode op, OpCode leaf) {
  if (op == OpCode::modulo) return std::nullopt;
  if (op == OpCode::power)
    return leaf == OpCode::constant ? std::optional<FusedOp>(FusedOp::power_constant) : std::nullopt;
  return leaf_form(static_cast<FusedOp>(static_cast<int>(popping_form(op)) + 1), leaf);
}
// `op` with `leaf` as its left operand: a - b and a / b have reversed forms, a comparison mirrors
// (leaf < x is x > leaf), + * == != commute.
std::optional<FusedOp> with_left_leaf(OpCode op, OpCode leaf) {
  switch (op) {
    case OpCode::subtract: return leaf_form(FusedOp::rsubtract_slot, leaf);
    case OpCode::divide: return leaf_form(FusedOp::rdivide_slot, leaf);
    case OpCode::less: return with_right_leaf(OpCode::greater, leaf);
    case OpCode::less_equal: return with_right_leaf(OpCode::greater_equal, leaf);
    case OpCode::greater: return with_right_leaf(OpCode::less, leaf);
    case OpCode::greater_equal: return with_right_leaf(OpCode::less_equal, leaf);
    case OpCode::add:
    case OpCode::multiply:
    case OpCode::equal:
    case OpCode::not_equal: return with_right_leaf(op, leaf);
    default: return std::nullopt;
  }
}
FusedOp builtin_form(Builtin id, int count) {
  switch (id) {
    case Builtin::abs: return FusedOp::abs;
    case Builtin::sign: return FusedOp::sign;
    case Builtin::sqrt: return FusedOp::sqrt;
    case Builtin::exp: return FusedOp::exp;
    case Builtin::log: return FusedOp::log;
    case Builtin::floor: return FusedOp::floor;
    case Builtin::ceil: return FusedOp::ceil;
    case Builtin::clamp: return FusedOp::clamp;
    case Builtin::pow: return FusedOp::power;  // the same power(a, b)
    case Builtin::min: return count == 2 ? FusedOp::min2 : FusedOp::builtin;
    case Builtin::max: return count == 2 ? FusedOp::max2 : FusedOp::builtin;
  }
  return FusedOp::builtin;
}

}  // namespace

std::vector<FusedInstruction> fuse(const std::vector<Instruction>& code, const std::vector<Operands>& operands,
                                   int max_stack) {
  const int size = static_cast<int>(code.size());
  std::vector<int> leaf_of(code.size(), -1);  // binary operation -> the leaf it takes in
  std::vector<std::optional<FusedOp>> form(code.size());
  std::vector<bool> absorbed(code.size(), false);
  for (int i = 0; i < size; ++i) {
    if (!is_binary(code[i].op) || operands[i].left < 0) continue;
    const int left = operands[i].left, right = operands[i].right;
    if (right == i - 1 && is_leaf(code[right].op) && !absorbed[right]) {
      form[i] = with_right_leaf(code[i].op, code[right].op);
      if (form[i]) leaf_of[i] = right;
    }
    if (!form[i] && right == left + 1 && is_leaf(code[left].op) && !absorbed[left] &&
        std::none_of(code.begin() + right, code.begin() + i,
                     [](const Instruction& in) { return in.op == OpCode::host; })) {
      form[i] = with_left_leaf(code[i].op, code[left].op);
      if (form[i]) leaf_of[i] = left;
    }
    if (leaf_of[i] >= 0) absorbed[leaf_of[i]] = true;
  }

  std::vector<FusedInstruction> out;
  std::vector<int> at(code.size() + 1);  // where each instruction of `code` begins in `out`
  int depth = 0, max_depth = 0;
  for (int i = 0; i < size; ++i) {
    at[i] = static_cast<int>(out.size());
    if (absorbed[i]) continue;
    const Instruction& in = code[i];
    FusedInstruction f{FusedOp::end, in.count, 0, 0, in.index, in.value};
    switch (in.op) {
      case OpCode::constant:
      case OpCode::slot:
      case OpCode::parameter:
        f.op = leaf_form(depth == 0 ? FusedOp::load_slot : FusedOp::push_slot, in.op);
        ++depth;
        break;
      case OpCode::negate: f.op = FusedOp::negate; break;
      case OpCode::logical_not: f.op = FusedOp::logical_not; break;
      case OpCode::truth: f.op = FusedOp::truth; break;
      case OpCode::jump:
        f.op = FusedOp::jump;
        --depth;
        break;
      case OpCode::jump_if_false:
        f.op = depth == 1 ? FusedOp::jump_if_false : FusedOp::jump_if_false_pop;
        --depth;
        break;
      case OpCode::and_jump:
        f.op = depth == 1 ? FusedOp::and_jump : FusedOp::and_jump_pop;
        --depth;
        break;
      case OpCode::or_jump:
        f.op = depth == 1 ? FusedOp::or_jump : FusedOp::or_jump_pop;
        --depth;
        break;
      case OpCode::builtin:
        f.op = builtin_form(static_cast<Builtin>(in.index), in.count);
        depth += 1 - in.count;
        break;
      case OpCode::host:
        f.op = in.count == 0 && depth == 0 ? FusedOp::host_empty_stack : FusedOp::host;
        depth += 1 - in.count;
        break;
      default:  // binary
        if (leaf_of[i] >= 0) {
          const Instruction& leaf = code[leaf_of[i]];
          f = {*form[i], leaf.count, 0, 0, leaf.index, leaf.value};
        } else {
          f.op = popping_form(in.op);
          --depth;
        }
    }
    max_depth = std::max(max_depth, depth);
    out.push_back(f);
  }
  at[code.size()] = static_cast<int>(out.size());
  out.push_back({FusedOp::end});
  for (FusedInstruction& f : out) {
    switch (f.op) {
      case FusedOp::jump:
      case FusedOp::jump_if_false:
      case FusedOp::jump_if_false_pop:
      case FusedOp::and_jump:
      case FusedOp::and_jump_pop:
      case FusedOp::or_jump:
      case FusedOp::or_jump_pop: f.index = at[f.index]; break;
      default: break;
    }
  }
  if (max_depth > max_stack) return {};
  return out;
}

std::vector<FusedInstruction> chain_stores(const std::vector<const Expression*>& values,
                                           const std::vector<std::pair<int, int>>& targets) {
  std::vector<FusedInstruction> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::vector<FusedInstruction>& code = values[i]->fused;
    if (code.empty()) return {};
    const auto to_pattern = static_cast<std::uint8_t>(targets[i].first);
    const auto to_slot = static_cast<std::uint8_t>(targets[i].second);
    if (code.size() == 2 && code[0].op >= FusedOp::load_slot && code[0].op <= FusedOp::load_constant) {  // a leaf
      FusedInstruction f = code[0];
      f.op = static_cast<FusedOp>(static_cast<int>(FusedOp::store_copy_slot) + static_cast<int>(f.op) -
                                  static_cast<int>(FusedOp::load_slot));
      f.to_pattern = to_pattern;
      f.to_slot = to_slot;
      out.push_back(f);
      continue;
    }
    const int offset = static_cast<int>(out.size());
    for (FusedInstruction f : code) {  // its `end` becomes the store, where its jumps to the end land
      if (f.op == FusedOp::end) f = {FusedOp::store_slot, 0, to_pattern, to_slot, 0, 0.0};
      else if (f.op >= FusedOp::jump && f.op <= FusedOp::or_jump_pop) f.index += offset;
      out.push_back(f);
    }
  }
  out.push_back({FusedOp::end});
  return out;
}

}  // namespace kbc::detail
