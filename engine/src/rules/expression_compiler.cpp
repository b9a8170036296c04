// Recursive-descent compiler from expression text to a stack program (see expression.hpp).
// Precedence, lowest first: ?: , || or, && and, == !=, < <= > >=, + -, * / %, unary - ! not, ^.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "kbc/rules/expression.hpp"
#include "rules/expression_fuse.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc {

using detail::fuse;
using detail::Operands;

namespace {

struct BuiltinInfo {
  const char* name;
  Builtin id;
  int min_args;
  int max_args;
};
constexpr BuiltinInfo builtins[] = {
    {"abs", Builtin::abs, 1, 1},     {"min", Builtin::min, 2, 8},     {"max", Builtin::max, 2, 8},
    {"sign", Builtin::sign, 1, 1},   {"sqrt", Builtin::sqrt, 1, 1},   {"exp", Builtin::exp, 1, 1},
    {"log", Builtin::log, 1, 1},     {"clamp", Builtin::clamp, 3, 3}, {"pow", Builtin::pow, 2, 2},
    {"floor", Builtin::floor, 1, 1}, {"ceil", Builtin::ceil, 1, 1},
};
constexpr int max_nesting = 48;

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
    if (pos_ >= text_.size()) {
      token_ = Token::end;
      return;
    }
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '.' && pos_ + 1 < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])))) {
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
      auto ident = [&] {
        while (end < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '_')) ++end;
      };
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
      case '+':
      case '-':
      case '*':
      case '/':
      case '%':
      case '^':
        token_ = Token::op;
        token_value_ = std::string(1, c);
        return;
      case '<':
      case '>':
      case '=':
      case '!':
      case '&':
      case '|': {
        std::string op(1, c);
        const char n = pos_ < text_.size() ? text_[pos_] : '\0';
        if ((c == '&' && n == '&') || (c == '|' && n == '|') || (n == '=' && c != '&' && c != '|')) {
          op += n;
          ++pos_;
        }
        if (op == "=") {
          token_ = Token::bad;
          token_value_ = "=";
          return;
        }
        if (op == "&" || op == "|") {
          token_ = Token::bad;
          token_value_ = op;
          return;
        }
        token_ = Token::op;
        token_value_ = op;
        return;
      }
      default: token_ = Token::bad; token_value_ = std::string(1, c);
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
    if (!failed_) {
      error_.offset = offset;
      error_.message = std::move(message);
      failed_ = true;
    }
    return std::nullopt;
  }
  bool failb(int offset, std::string message) {
    fail(offset, std::move(message));
    return false;
  }
  // A token the grammar cannot take here. One that is no token at all ('=', '&', '#') says what is
  // wrong with it wherever it stands, e.g. `a = 1`; any other gets `message`.
  bool unexpected(std::string message) {
    if (token_ != Token::bad) return failb(token_start_, std::move(message));
    if (token_value_ == "=") return failb(token_start_, "'=' is not an operator; use '==' to compare");
    if (token_value_ == "&" || token_value_ == "|")
      return failb(token_start_,
                   "'" + token_value_ + "' is not an operator; use '" + token_value_ + token_value_ + "'");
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
      for (const auto& o : ops)
        if (is_op(o.first)) match = &o;
      if (!match) return true;
      next();
      const int right = here();
      if (!(this->*operand)()) return false;
      operands_[emit({match->second}, -1)] = {left, right};
    }
  }
  bool equality() { return binary_level(&Compiler::comparison, {{"==", OpCode::equal}, {"!=", OpCode::not_equal}}); }
  bool comparison() {
    return binary_level(
        &Compiler::additive,
        {{"<", OpCode::less}, {"<=", OpCode::less_equal}, {">", OpCode::greater}, {">=", OpCode::greater_equal}});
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
        double value = 0;
        const NumberText read = read_number(token_value_, value);  // as the file's numbers are read
        if (read == NumberText::too_small)
          return failb(start, "number '" + token_value_ + "' is too small to represent (write 0, or a magnitude of" +
                                  " at least " + number_text(std::numeric_limits<double>::min()) + ")");
        if (read == NumberText::too_large)
          return failb(start, "number '" + token_value_ + "' is too large to represent");
        if (read != NumberText::number) return failb(start, "malformed number '" + token_value_ + "'");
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
        if (token_ == Token::comma) {
          next();
          continue;
        }
        if (token_ == Token::rparen) break;
        return unexpected("expected ',' or ')' in call of '" + name + "', got '" + token_text() + "'");
      }
    }
    next();  // ')'
    for (const auto& b : builtins) {
      if (name != b.name) continue;
      if (args < b.min_args || args > b.max_args) {
        const std::string expected =
            b.min_args == b.max_args ? std::to_string(b.min_args) : std::to_string(b.min_args) + " or more";
        return failb(start, "'" + name + "' takes " + expected + " argument" + (b.max_args == 1 ? "" : "s") + ", got " +
                                std::to_string(args));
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

int Expression::sole_pattern() const {
  const bool one = patterns_used != 0 && (patterns_used & (patterns_used - 1)) == 0;
  return one ? last_pattern() : -1;
}

int Expression::last_pattern() const {
  int last = -1;
  for (int i = 0; i < 32; ++i)
    if (patterns_used & (1u << i)) last = i;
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
