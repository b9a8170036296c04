// generate_compiled_rules(): a rule base as C++ (kbc/codegen/codegen.hpp, kbc/rules/compiled.hpp).
//
// Each expression becomes a function that runs its stack program (Expression::code) with the stack
// as local variables: the depth at every instruction is known, so stack entry i is the local s<i> and a
// jump is a goto. The operations are evaluate_reference()'s, written out, so the results are the same
// bit for bit (the generated file must be built without -ffast-math, as the engine is); the compiler
// then keeps the locals in registers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <locale>
#include <map>
#include <numeric>
#include <sstream>
#include <vector>

#include "compiled_decision.hpp"
#include "kbc/codegen/codegen.hpp"
#include "kbc/rules/compiled.hpp"
#include "kbc/rules/engine.hpp"
#include "kbc/rules/rule_base.hpp"

namespace kbc {

namespace {

// Exact, in any locale: a hexadecimal floating literal, or for inf and NaN their bits (a NaN's payload kept).
std::string literal(double v) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  if (std::isfinite(v)) {
    out << std::hexfloat << v;
  } else {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    out << "from_bits(0x" << std::hex << std::setw(16) << std::setfill('0') << bits << "ull)";
  }
  return out.str();
}

const char* builtin_name(int id) {
  switch (static_cast<Builtin>(id)) {
    case Builtin::abs: return "abs";
    case Builtin::min: return "min";
    case Builtin::max: return "max";
    case Builtin::sign: return "sign";
    case Builtin::sqrt: return "sqrt";
    case Builtin::exp: return "exp";
    case Builtin::log: return "log";
    case Builtin::clamp: return "clamp";
    case Builtin::pow: return "pow";
    case Builtin::floor: return "floor";
    case Builtin::ceil: return "ceil";
  }
  return "?";
}

// A comment-safe copy of a name or source text.
std::string comment(const std::string& text) {
  std::string out;
  for (char c : text) out += (c == '\n' || c == '\r' || c == '\\') ? ' ' : c;
  return out;
}

// The function `name` computing `e`: double name(S, P, H), S[pattern][slot], P[parameter], H[function].
void emit_expression(std::ostringstream& out, const Expression& e, const std::string& name) {
  const std::vector<Instruction>& code = e.code;
  const int size = static_cast<int>(code.size());
  // Depth before each instruction (and at the end), and the jump targets.
  std::vector<int> depth(static_cast<std::size_t>(size) + 1, -1);
  std::vector<char> target(static_cast<std::size_t>(size) + 1, 0);
  int d = 0, deepest = 0;
  for (int pc = 0; pc < size; ++pc) {
    if (depth[pc] >= 0) d = depth[pc];
    depth[pc] = d;
    const Instruction& in = code[pc];
    switch (in.op) {
      case OpCode::constant:
      case OpCode::slot:
      case OpCode::parameter: ++d; break;
      case OpCode::negate:
      case OpCode::logical_not:
      case OpCode::truth: break;
      case OpCode::builtin:
      case OpCode::host: d -= in.count - 1; break;
      case OpCode::jump:
        target[in.index] = 1;
        depth[in.index] = d;
        d = -1;
        break;
      case OpCode::jump_if_false:
        --d;
        target[in.index] = 1;
        depth[in.index] = d;
        break;
      case OpCode::and_jump:
      case OpCode::or_jump:
        target[in.index] = 1;
        depth[in.index] = d;
        --d;
        break;
      default: --d; break;  // the binary operations
    }
    deepest = std::max(deepest, d);
  }
  if (depth[size] < 0) depth[size] = d;
  out << "// " << comment(e.source) << "\n";
  out << "inline double " << name << "(const double* const* S, const double* P, const kbc::HostCall* H) noexcept {\n";
  out << "  (void)S; (void)P; (void)H;\n";
  if (deepest > 0) {
    out << "  double";
    for (int i = 0; i < deepest; ++i) out << (i ? ", " : " ") << "s" << i << " = 0.0";
    out << ";\n";
  }
  auto s = [](int i) { return "s" + std::to_string(i); };
  for (int pc = 0; pc < size; ++pc) {
    if (target[pc]) out << "L" << pc << ":;\n";
    const Instruction& in = code[pc];
    const int t = depth[pc];  // values on the stack before it; the top is s<t - 1>
    const std::string top = t > 0 ? s(t - 1) : "", below = t > 1 ? s(t - 2) : "";
    out << "  ";
    auto binary = [&](const char* expression_of_A_B) {  // A: the value below the top, B: the top
      std::string text = expression_of_A_B;
      std::string result;
      for (char c : text) result += c == 'A' ? below : c == 'B' ? top : std::string(1, c);
      out << below << " = " << result << ";";
    };
    switch (in.op) {
      case OpCode::constant: out << s(t) << " = " << literal(in.value) << ";"; break;
      case OpCode::slot: out << s(t) << " = S[" << int(in.count) << "][" << in.index << "];"; break;
      case OpCode::parameter: out << s(t) << " = P[" << in.index << "];"; break;
      case OpCode::negate: out << top << " = -" << top << ";"; break;
      case OpCode::logical_not: out << top << " = " << top << " == 0.0 ? 1.0 : 0.0;"; break;
      case OpCode::truth: out << top << " = truthy(" << top << ") ? 1.0 : 0.0;"; break;
      case OpCode::add: binary("A + B"); break;
      case OpCode::subtract: binary("A - B"); break;
      case OpCode::multiply: binary("A * B"); break;
      case OpCode::divide: binary("A / B"); break;
      case OpCode::modulo: binary("std::fmod(A, B)"); break;
      case OpCode::power: binary("kbc::power(A, B)"); break;
      case OpCode::less: binary("A < B ? 1.0 : 0.0"); break;
      case OpCode::less_equal: binary("A <= B ? 1.0 : 0.0"); break;
      case OpCode::greater: binary("A > B ? 1.0 : 0.0"); break;
      case OpCode::greater_equal: binary("A >= B ? 1.0 : 0.0"); break;
      case OpCode::equal: binary("A == B ? 1.0 : 0.0"); break;
      case OpCode::not_equal: binary("A != B && !std::isnan(A) && !std::isnan(B) ? 1.0 : 0.0"); break;
      case OpCode::jump: out << "goto L" << in.index << ";"; break;
      case OpCode::jump_if_false: out << "if (!truthy(" << top << ")) goto L" << in.index << ";"; break;
      case OpCode::and_jump:
        out << "if (!truthy(" << top << ")) { " << top << " = 0.0; goto L" << in.index << "; }";
        break;
      case OpCode::or_jump:
        out << "if (truthy(" << top << ")) { " << top << " = 1.0; goto L" << in.index << "; }";
        break;
      case OpCode::builtin:
      case OpCode::host: {
        const int n = in.count, first = t - n;
        out << "{ const double a[] = {";
        for (int i = 0; i < n; ++i) out << (i ? ", " : "") << s(first + i);
        if (n == 0) out << "0.0";
        out << "}; " << s(first) << " = ";
        if (in.op == OpCode::builtin)
          out << "kbc::call_builtin(kbc::Builtin::" << builtin_name(in.index) << ", a, " << n << "); }";
        else out << "H[" << in.index << "](a, " << n << "); }";
        break;
      }
    }
    out << "\n";
  }
  if (target[size]) out << "L" << size << ":;\n";
  out << "  return " << (depth[size] > 0 ? s(depth[size] - 1) : std::string("0.0")) << ";\n}\n";
}

// The includes and helpers, and the namespace the code goes in: anonymous, and inside it one of the
// symbol's, so that several generated units can be concatenated into one file.
void preamble(std::ostringstream& out, std::string_view symbol) {
  out << "#include <cmath>\n#include <cstdint>\n#include <cstring>\n\n"
      << "#include \"kbc/rules/builtins.hpp\"\n#include \"kbc/rules/compiled_firing.hpp\"\n\n"
      << "// The interpreter's arithmetic, operation by operation: no fast math, no fused multiply-add.\n"
      << "#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)\n"
      << "#error \"compiled kbc rules must be built without -ffast-math (their results would differ from the "
         "interpreter's)\"\n"
      << "#endif\n"
      << "#if defined(__clang__)\n#pragma STDC FP_CONTRACT OFF\n"
      << "#elif defined(__GNUC__)\n#pragma GCC optimize(\"fp-contract=off\")\n#endif\n\n"
      << "namespace {\nnamespace " << symbol << "_code {\n\n"
      << "inline double from_bits(std::uint64_t bits) { double v; std::memcpy(&v, &bits, sizeof v); return v; }\n"
      << "inline bool truthy(double v) { return v != 0.0 && !std::isnan(v); }\n\n";
}

// The own conditions of pattern `p` of a forward rule (Expression::sole_pattern(), as the plan sorts
// them), in file order.
std::vector<std::size_t> own_conditions(const Rule& r, std::size_t p) {
  std::vector<std::size_t> own;
  for (std::size_t c = 0; c < r.conditions.size(); ++c)
    if (r.conditions[c].test.sole_pattern() == static_cast<int>(p)) own.push_back(c);
  return own;
}

// A decision tree (compiled_decision.hpp) is given up for the plain tests past this many nodes.
constexpr int max_decision_nodes = 1024;

// The conditions of a group's rules or a template's patterns, each distinct one once: two are the same
// when their code is (whatever their source text says), and the first rule's function tests both.
struct SharedConditions {
  detail::DecisionList list;
  std::map<std::string, int> ids;  // per distinct condition's code: its index in list.tests

  void add_entry(const Rule& r, std::size_t rule, const std::vector<std::size_t>& conditions) {
    std::vector<int> entry;
    for (std::size_t c : conditions) {
      std::ostringstream code;
      code.imbue(std::locale::classic());
      emit_expression(code, r.conditions[c].test, "f");
      std::string key = code.str();
      key.erase(0, key.find('\n') + 1);  // the comment: its source text
      const auto [at, added] = ids.emplace(std::move(key), static_cast<int>(list.tests.size()));
      if (added)
        list.tests.push_back("truthy(r" + std::to_string(rule) + "_if" + std::to_string(c) + "(S, P, nullptr))");
      entry.push_back(at->second);
    }
    list.entries.push_back(std::move(entry));
  }
};

// Per template the function computing its patterns' own conditions (CompiledAlpha), with the table
// entry `{patterns, function}`; `{count, nullptr}` when there are more than 64.
std::string emit_template_alpha(std::ostringstream& out, const RuleBase& base, std::size_t t) {
  struct Own {
    std::size_t rule, pattern;
    std::vector<std::size_t> conditions;
  };
  std::vector<Own> patterns;
  for (std::size_t r = 0; r < base.rules.size(); ++r) {
    const Rule& rule = base.rules[r];
    if (rule.is_goal_rule()) continue;
    for (std::size_t p = 0; p < rule.patterns.size(); ++p) {
      if (rule.patterns[p].template_index != static_cast<int>(t)) continue;
      std::vector<std::size_t> own = own_conditions(rule, p);
      if (own.empty()) continue;
      patterns.push_back({r, p, std::move(own)});
    }
  }
  const std::string count = std::to_string(patterns.size());
  if (patterns.empty() || patterns.size() > 64) return "{" + count + ", nullptr}";
  const std::string id = "t" + std::to_string(t) + "_alpha";
  out << "// ---- template " << comment(base.templates[t].name) << ": which of its patterns a fact passes\n\n";
  out << "std::uint64_t " << id << "(const double* const* S, const double* P, std::uint64_t candidates) noexcept {\n"
      << "  (void)S; (void)P;\n  std::uint64_t passes = 0;\n";
  SharedConditions shared;
  for (std::size_t i = 0; i < patterns.size(); ++i) {
    out << "  // pattern " << i << ": " << comment(base.rules[patterns[i].rule].name) << ", pattern "
        << patterns[i].pattern << "\n";
    shared.add_entry(base.rules[patterns[i].rule], patterns[i].rule, patterns[i].conditions);
  }
  // The candidates first: they are the patterns whose bands the fact is in (and not a gated-off rule's).
  out << detail::emit_decision_tests(shared.list, detail::DecisionResult::every, detail::CandidateTest::before,
                                     max_decision_nodes)
      << "}\n\n";
  return "{" + count + ", " + id + "}";
}

bool compiles_actions(const Rule& r) {
  for (const Action& a : r.actions)
    if (a.kind != ActionKind::set_slot && a.kind != ActionKind::set_parameter && a.kind != ActionKind::call &&
        a.kind != ActionKind::halt && a.kind != ActionKind::prove)
      return false;
  return true;
}

}  // namespace

std::string generate_compiled_expressions(const std::vector<const Expression*>& expressions, std::string_view symbol) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "// Generated by kbc::generate_compiled_expressions. Do not edit.\n";
  preamble(out, symbol);
  for (std::size_t i = 0; i < expressions.size(); ++i) emit_expression(out, *expressions[i], "e" + std::to_string(i));
  out << "}  // namespace " << symbol << "_code\n}  // namespace\n\n"
      << "extern const kbc::CompiledExpression " << symbol << "[];\n"
      << "const kbc::CompiledExpression " << symbol << "[] = {\n";
  for (std::size_t i = 0; i < expressions.size(); ++i) out << "    " << symbol << "_code::e" << i << ",\n";
  if (expressions.empty()) out << "    nullptr,\n";
  out << "};\n";
  return out.str();
}

std::string generate_compiled_rules(const RuleBase& base, std::string_view symbol) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  char fingerprint[32];
  std::snprintf(fingerprint, sizeof fingerprint, "0x%016llxull",
                static_cast<unsigned long long>(rule_base_fingerprint(base)));
  out << "// Generated by `kbc compile` from the rule base '" << comment(base.name) << "' ("
      << comment(std::filesystem::path(base.source_file).filename().string()) << "). Do not edit: regenerate it.\n"
      << "// Fingerprint " << fingerprint << "; the engine uses this code only for a rule base with the same one.\n";
  preamble(out, symbol);
  std::vector<std::string> table;
  for (std::size_t i = 0; i < base.rules.size(); ++i) {
    const Rule& r = base.rules[i];
    const std::string id = "r" + std::to_string(i);
    out << "// ---- rule " << comment(r.name) << "\n\n";
    std::string fire = "nullptr";
    if (!r.is_goal_rule())  // its own conditions, for its templates' passes
      for (std::size_t p = 0; p < r.patterns.size(); ++p)
        for (std::size_t c : own_conditions(r, p))
          emit_expression(out, r.conditions[c].test, id + "_if" + std::to_string(c));
    if (compiles_actions(r)) {
      for (std::size_t a = 0; a < r.actions.size(); ++a)  // halt and prove have no value
        if (r.actions[a].kind != ActionKind::halt && r.actions[a].kind != ActionKind::prove)
          emit_expression(out, r.actions[a].value, id + "_do" + std::to_string(a));
      out << "void " << id << "_fire(kbc::CompiledFiring& f) noexcept {\n"
          << "  const double* const* S = f.slots;\n  const double* P = f.parameters;\n  const kbc::HostCall* H = "
             "f.host;\n"
          << "  (void)S; (void)P; (void)H;\n";
      // Per pattern the slots its fact's run of writes changed (W[p]), dated when the run ends.
      std::vector<bool> writes(r.patterns.size(), false), pending(r.patterns.size(), false);
      for (const Action& action : r.actions)
        if (action.kind == ActionKind::set_slot) writes[action.pattern] = true;
      for (std::size_t p = 0; p < writes.size(); ++p)
        if (writes[p]) out << "  std::uint32_t W" << p << " = 0;\n";
      auto date = [&]() {
        for (std::size_t p = 0; p < pending.size(); ++p)
          if (pending[p]) out << "  f.date(" << p << ", W" << p << ");\n";
        std::fill(pending.begin(), pending.end(), false);
      };
      for (std::size_t a = 0; a < r.actions.size(); ++a) {
        const Action& action = r.actions[a];
        const std::string value = id + "_do" + std::to_string(a) + "(S, P, H)";
        if (action.kind != ActionKind::set_slot) date();
        switch (action.kind) {
          case ActionKind::set_slot:
            out << "  f.set_slot(" << action.pattern << ", " << action.slot << ", " << value << ", W" << action.pattern
                << ");\n";
            pending[action.pattern] = true;
            break;
          case ActionKind::set_parameter:
            out << "  f.set_parameter(" << action.parameter << ", " << value << ");\n";
            break;
          case ActionKind::call: out << "  (void)" << value << ";\n"; break;
          case ActionKind::halt: out << "  f.halt();\n"; break;
          case ActionKind::prove: {  // the goal's arguments, as the rule's pattern numbers
            const auto& patterns = action.goal.argument_patterns;
            out << "  { const int arguments[] = {";
            for (std::size_t k = 0; k < patterns.size(); ++k) out << (k ? ", " : "") << patterns[k];
            if (patterns.empty()) out << "0";
            out << "}; f.prove(" << action.goal.goal << ", arguments, " << patterns.size() << "); }\n";
            break;
          }
          default: break;
        }
      }
      date();
      out << "}\n\n";
      fire = id + "_fire";
    }
    table.push_back(fire);
  }
  std::vector<std::string> templates;
  for (std::size_t t = 0; t < base.templates.size(); ++t) templates.push_back(emit_template_alpha(out, base, t));
  out << "const kbc::CompiledTemplate templates[] = {\n";
  for (const auto& t : templates) out << "    " << t << ",\n";
  if (templates.empty()) out << "    {0, nullptr},\n";
  out << "};\n\n";
  out << "const kbc::CompiledRule rules[] = {\n";
  for (const auto& fire : table) out << "    {" << fire << "},\n";
  if (table.empty()) out << "    {nullptr},\n";
  out << "};\n\n}  // namespace " << symbol << "_code\n}  // namespace\n\n";
  std::string name;  // a plain string literal: printable characters other than " and \\ only
  for (char c : base.name) name += (c < 0x20 || c == 0x7f || c == '"' || c == '\\') ? '_' : c;
  out << "extern const kbc::CompiledRuleBase " << symbol << ";\n"
      << "const kbc::CompiledRuleBase " << symbol << "{\"" << name << "\", " << fingerprint << ", " << base.rules.size()
      << ", " << symbol << "_code::rules, " << base.templates.size() << ", " << symbol << "_code::templates};\n";
  return out.str();
}

}  // namespace kbc
