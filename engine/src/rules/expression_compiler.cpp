// Recursive-descent compiler from expression text to a stack program (see expression.hpp).
// Precedence, lowest first: ?: , || or, && and, == !=, < <= > >=, + -, * / %, unary - ! not, ^.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>

#include "kbc/rules/expression.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc {

namespace {

struct BuiltinInfo { const char* name; Builtin id; int min_args; int max_args; };
constexpr BuiltinInfo builtins[] = {
    {"abs", Builtin::abs, 1, 1},   {"min", Builtin::min, 2, 8},     {"max", Builtin::max, 2, 8},
    {"sign", Builtin::sign, 1, 1}, {"sqrt", Builtin::sqrt, 1, 1},   {"exp", Builtin::exp, 1, 1},
    {"log", Builtin::log, 1, 1},   {"clamp", Builtin::clamp, 3, 3}, {"pow", Builtin::pow, 2, 2},
    {"floor", Builtin::floor, 1, 1}, {"ceil", Builtin::ceil, 1, 1},
};
constexpr int max_nesting = 48;

// Where the two operands of a binary operation begin in `code` (the right one ends just before it).
struct Operands { int left = -1; int right = -1; };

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
  if (op == OpCode::power) return leaf == OpCode::constant ? std::optional<FusedOp>(FusedOp::power_constant) : std::nullopt;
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
    case OpCode::add: case OpCode::multiply: case OpCode::equal: case OpCode::not_equal:
      return with_right_leaf(op, leaf);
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
    case Builtin::pow: return FusedOp::power;  // the same std::pow(a, b)
    case Builtin::min: return count == 2 ? FusedOp::min2 : FusedOp::builtin;
    case Builtin::max: return count == 2 ? FusedOp::max2 : FusedOp::builtin;
  }
  return FusedOp::builtin;
}

// The accumulator program for `code` (expression.hpp), or an empty one if it would need more stack
// than `max_stack` (it never should: fusing only removes pushes). A leaf on the left is fused only
// when no host call stands between it and its operation, so every slot and parameter is still read
// before or after the same host calls as in `code`.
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
        std::none_of(code.begin() + right, code.begin() + i, [](const Instruction& in) { return in.op == OpCode::host; })) {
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
    FusedInstruction f{FusedOp::end, in.count, in.index, in.value};
    switch (in.op) {
      case OpCode::constant: case OpCode::slot: case OpCode::parameter:
        f.op = leaf_form(depth == 0 ? FusedOp::load_slot : FusedOp::push_slot, in.op);
        ++depth;
        break;
      case OpCode::negate: f.op = FusedOp::negate; break;
      case OpCode::logical_not: f.op = FusedOp::logical_not; break;
      case OpCode::truth: f.op = FusedOp::truth; break;
      case OpCode::jump: f.op = FusedOp::jump; --depth; break;
      case OpCode::jump_if_false: f.op = depth == 1 ? FusedOp::jump_if_false : FusedOp::jump_if_false_pop; --depth; break;
      case OpCode::and_jump: f.op = depth == 1 ? FusedOp::and_jump : FusedOp::and_jump_pop; --depth; break;
      case OpCode::or_jump: f.op = depth == 1 ? FusedOp::or_jump : FusedOp::or_jump_pop; --depth; break;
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
          f = {*form[i], leaf.count, leaf.index, leaf.value};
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
      case FusedOp::jump: case FusedOp::jump_if_false: case FusedOp::jump_if_false_pop: case FusedOp::and_jump:
      case FusedOp::and_jump_pop: case FusedOp::or_jump: case FusedOp::or_jump_pop:
        f.index = at[f.index];
        break;
      default: break;
    }
  }
  if (max_depth > max_stack) return {};
  return out;
}

enum class Token { end, number, name, dotted, lparen, rparen, comma, op, question, colon, bad };

class Compiler {
 public:
  Compiler(std::string_view text, const NameResolver& names, CompileError& error)
      : text_(text), names_(names), error_(error) {}

  std::optional<Expression> run() {
    next();
    if (token_ == Token::end) return fail(0, "empty expression");
    if (!ternary()) return std::nullopt;
    if (token_ != Token::end) {
      unexpected("unexpected '" + token_text() + "' after the expression");
      return std::nullopt;
    }
    if (max_depth_ > max_expression_stack) return fail(0, "expression is too deeply nested");
    out_.max_stack = max_depth_;
    out_.fused = fuse(out_.code, operands_, max_depth_);
    out_.source = std::string(text_);
    std::sort(out_.parameters_used.begin(), out_.parameters_used.end());
    out_.parameters_used.erase(std::unique(out_.parameters_used.begin(), out_.parameters_used.end()),
                               out_.parameters_used.end());
    return std::move(out_);
  }

 private:
  // ---- lexer
  void next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    token_start_ = static_cast<int>(pos_);
    if (pos_ >= text_.size()) { token_ = Token::end; return; }
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && pos_ + 1 < text_.size() &&
                                                         std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])))) {
      std::size_t end = pos_;
      while (end < text_.size() && (std::isdigit(static_cast<unsigned char>(text_[end])) || text_[end] == '.')) ++end;
      if (end < text_.size() && (text_[end] == 'e' || text_[end] == 'E')) {
        std::size_t e = end + 1;
        if (e < text_.size() && (text_[e] == '+' || text_[e] == '-')) ++e;
        if (e < text_.size() && std::isdigit(static_cast<unsigned char>(text_[e]))) {
          end = e;
          while (end < text_.size() && std::isdigit(static_cast<unsigned char>(text_[end]))) ++end;
        }
      }
      token_value_ = std::string(text_.substr(pos_, end - pos_));
      pos_ = end;
      token_ = Token::number;
      return;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t end = pos_;
      auto ident = [&] { while (end < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) ++end; };
      ident();
      token_ = Token::name;
      if (end + 1 < text_.size() && text_[end] == '.' &&
          (std::isalpha(static_cast<unsigned char>(text_[end + 1])) || text_[end + 1] == '_')) {
        ++end;
        ident();
        token_ = Token::dotted;
      }
      token_value_ = std::string(text_.substr(pos_, end - pos_));
      pos_ = end;
      if (token_ == Token::name && (token_value_ == "and" || token_value_ == "or" || token_value_ == "not")) {
        token_value_ = token_value_ == "and" ? "&&" : token_value_ == "or" ? "||" : "!";
        token_ = Token::op;
      }
      return;
    }
    ++pos_;
    switch (c) {
      case '(': token_ = Token::lparen; return;
      case ')': token_ = Token::rparen; return;
      case ',': token_ = Token::comma; return;
      case '?': token_ = Token::question; return;
      case ':': token_ = Token::colon; return;
      case '+': case '-': case '*': case '/': case '%': case '^':
        token_ = Token::op; token_value_ = std::string(1, c); return;
      case '<': case '>': case '=': case '!': case '&': case '|': {
        std::string op(1, c);
        const char n = pos_ < text_.size() ? text_[pos_] : '\0';
        if ((c == '&' && n == '&') || (c == '|' && n == '|') || (n == '=' && c != '&' && c != '|')) { op += n; ++pos_; }
        if (op == "=" ) { token_ = Token::bad; token_value_ = "="; return; }
        if (op == "&" || op == "|") { token_ = Token::bad; token_value_ = op; return; }
        token_ = Token::op; token_value_ = op; return;
      }
      default:
        token_ = Token::bad;
        token_value_ = std::string(1, c);
    }
  }
  std::string token_text() const {
    switch (token_) {
      case Token::end: return "end of expression";
      case Token::lparen: return "(";
      case Token::rparen: return ")";
      case Token::comma: return ",";
      case Token::question: return "?";
      case Token::colon: return ":";
      default: return token_value_;
    }
  }
  bool is_op(const char* op) const { return token_ == Token::op && token_value_ == op; }

  std::nullopt_t fail(int offset, std::string message) {
    if (!failed_) { error_.offset = offset; error_.message = std::move(message); failed_ = true; }
    return std::nullopt;
  }
  bool failb(int offset, std::string message) { fail(offset, std::move(message)); return false; }
  // A token the grammar cannot take here. One that is no token at all ('=', '&', '#') says what is
  // wrong with it wherever it stands, e.g. `a = 1`; any other gets `message`.
  bool unexpected(std::string message) {
    if (token_ != Token::bad) return failb(token_start_, std::move(message));
    if (token_value_ == "=") return failb(token_start_, "'=' is not an operator; use '==' to compare");
    if (token_value_ == "&" || token_value_ == "|")
      return failb(token_start_, "'" + token_value_ + "' is not an operator; use '" + token_value_ + token_value_ + "'");
    return failb(token_start_, "unexpected character '" + token_value_ + "'");
  }

  // ---- code emission with stack-depth tracking
  int emit(Instruction instruction, int stack_change) {
    out_.code.push_back(instruction);
    operands_.emplace_back();
    depth_ += stack_change;
    max_depth_ = std::max(max_depth_, depth_);
    return static_cast<int>(out_.code.size()) - 1;
  }
  void patch(int at) { out_.code[at].index = static_cast<int>(out_.code.size()); }

  // ---- grammar
  bool enter() {
    if (++nesting_ > max_nesting) return failb(token_start_, "expression is too deeply nested");
    return true;
  }
  bool ternary() {
    if (!enter()) return false;
    if (!logical_or()) return false;
    if (token_ == Token::question) {
      next();
      const int to_else = emit({OpCode::jump_if_false}, -1);
      if (!ternary()) return false;
      if (token_ != Token::colon) return unexpected("expected ':' in 'condition ? a : b', got '" + token_text() + "'");
      next();
      const int to_end = emit({OpCode::jump}, -1);
      patch(to_else);
      if (!ternary()) return false;
      patch(to_end);
    }
    --nesting_;
    return true;
  }
  bool logical_or() {
    if (!logical_and()) return false;
    while (is_op("||")) {
      next();
      const int jump = emit({OpCode::or_jump}, -1);
      if (!logical_and()) return false;
      emit({OpCode::truth}, 0);
      patch(jump);
    }
    return true;
  }
  bool logical_and() {
    if (!equality()) return false;
    while (is_op("&&")) {
      next();
      const int jump = emit({OpCode::and_jump}, -1);
      if (!equality()) return false;
      emit({OpCode::truth}, 0);
      patch(jump);
    }
    return true;
  }
  int here() const { return static_cast<int>(out_.code.size()); }
  bool binary_level(bool (Compiler::*operand)(), std::initializer_list<std::pair<const char*, OpCode>> ops) {
    const int left = here();
    if (!(this->*operand)()) return false;
    for (;;) {
      const std::pair<const char*, OpCode>* match = nullptr;
      for (const auto& o : ops) if (is_op(o.first)) match = &o;
      if (!match) return true;
      next();
      const int right = here();
      if (!(this->*operand)()) return false;
      operands_[emit({match->second}, -1)] = {left, right};
    }
  }
  bool equality() { return binary_level(&Compiler::comparison, {{"==", OpCode::equal}, {"!=", OpCode::not_equal}}); }
  bool comparison() {
    return binary_level(&Compiler::additive, {{"<", OpCode::less}, {"<=", OpCode::less_equal},
                                              {">", OpCode::greater}, {">=", OpCode::greater_equal}});
  }
  bool additive() { return binary_level(&Compiler::multiplicative, {{"+", OpCode::add}, {"-", OpCode::subtract}}); }
  bool multiplicative() {
    return binary_level(&Compiler::unary, {{"*", OpCode::multiply}, {"/", OpCode::divide}, {"%", OpCode::modulo}});
  }
  bool unary() {
    if (is_op("-") || is_op("!") || is_op("+")) {
      const std::string op = token_value_;
      next();
      if (!enter() || !unary()) return false;
      --nesting_;
      if (op == "-") emit({OpCode::negate}, 0);
      if (op == "!") emit({OpCode::logical_not}, 0);
      return true;
    }
    return power();
  }
  bool power() {
    const int left = here();
    if (!primary()) return false;
    if (is_op("^")) {
      next();
      const int right = here();
      if (!enter() || !unary()) return false;  // right-associative; -x^2 is -(x^2), 2^-1 allowed
      --nesting_;
      operands_[emit({OpCode::power}, -1)] = {left, right};
    }
    return true;
  }
  bool primary() {
    const int start = token_start_;
    switch (token_) {
      case Token::number: {
        char* end = nullptr;
        const double value = std::strtod(token_value_.c_str(), &end);
        if (end != token_value_.c_str() + token_value_.size() || !std::isfinite(value))
          return failb(start, "malformed number '" + token_value_ + "'");
        next();
        emit({OpCode::constant, 0, 0, value}, +1);
        return true;
      }
      case Token::lparen: {
        next();
        if (!ternary()) return false;
        if (token_ != Token::rparen) return unexpected("expected ')', got '" + token_text() + "'");
        next();
        return true;
      }
      case Token::dotted: {
        const std::string name = token_value_;
        const auto dot = name.find('.');
        std::string why;
        auto ref = names_.slot(std::string_view(name).substr(0, dot), std::string_view(name).substr(dot + 1), why);
        if (!ref) return failb(start, why);
        next();
        emit({OpCode::slot, static_cast<std::uint8_t>(ref->pattern), ref->slot}, +1);
        out_.patterns_used |= 1u << ref->pattern;
        return true;
      }
      case Token::name: {
        const std::string name = token_value_;
        next();
        if (token_ == Token::lparen) return call(name, start);
        if (name == "true" || name == "false") {
          emit({OpCode::constant, 0, 0, name == "true" ? 1.0 : 0.0}, +1);
          return true;
        }
        if (auto p = names_.parameter(name)) {
          emit({OpCode::parameter, 0, *p}, +1);
          out_.parameters_used.push_back(*p);
          return true;
        }
        return failb(start, "unknown name '" + name + "'" + yaml::did_you_mean(name, names_.names()));
      }
      case Token::end: return failb(start, "expression ends where a value was expected");
      case Token::bad: return unexpected("");
      default: return failb(start, "expected a value, got '" + token_text() + "'");
    }
  }
  bool call(const std::string& name, int start) {
    next();  // '('
    int args = 0;
    if (token_ != Token::rparen) {
      for (;;) {
        if (!ternary()) return false;
        ++args;
        if (token_ == Token::comma) { next(); continue; }
        if (token_ == Token::rparen) break;
        return unexpected("expected ',' or ')' in call of '" + name + "', got '" + token_text() + "'");
      }
    }
    next();  // ')'
    for (const auto& b : builtins) {
      if (name != b.name) continue;
      if (args < b.min_args || args > b.max_args) {
        const std::string expected = b.min_args == b.max_args ? std::to_string(b.min_args)
                                                              : std::to_string(b.min_args) + " or more";
        return failb(start, "'" + name + "' takes " + expected + " argument" + (b.max_args == 1 ? "" : "s") +
                                ", got " + std::to_string(args));
      }
      emit({OpCode::builtin, static_cast<std::uint8_t>(args), static_cast<int>(b.id)}, 1 - args);
      return true;
    }
    if (auto host = names_.host_function(name)) {
      if (!names_.host_calls_allowed())
        return failb(start, "host function '" + name + "' may be called only in actions, not in conditions");
      if (host->arity != args)
        return failb(start, "'" + name + "' takes " + std::to_string(host->arity) + " argument" +
                                (host->arity == 1 ? "" : "s") + ", got " + std::to_string(args));
      emit({OpCode::host, static_cast<std::uint8_t>(args), host->index}, 1 - args);
      out_.calls_host = true;
      return true;
    }
    std::vector<std::string> known;
    for (const auto& b : builtins) known.emplace_back(b.name);
    return failb(start, "unknown function '" + name + "'" + yaml::did_you_mean(name, known));
  }

  std::string_view text_;
  const NameResolver& names_;
  CompileError& error_;
  Expression out_;
  std::vector<Operands> operands_;  // parallel to out_.code; set for binary operations
  std::size_t pos_ = 0;
  Token token_ = Token::end;
  std::string token_value_;
  int token_start_ = 0;
  int depth_ = 0;
  int max_depth_ = 0;
  int nesting_ = 0;
  bool failed_ = false;
};

}  // namespace

int Expression::last_pattern() const {
  int last = -1;
  for (int i = 0; i < 32; ++i) if (patterns_used & (1u << i)) last = i;
  return last;
}

std::optional<Expression> compile_expression(std::string_view text, const NameResolver& names, CompileError& error) {
  if (text.size() > 4096) {
    error = {0, "expression is longer than 4096 characters"};
    return std::nullopt;
  }
  return Compiler(text, names, error).run();
}

}  // namespace kbc
