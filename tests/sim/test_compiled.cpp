// Compiled rule bases (kbc/rules/compiled.hpp) must compute what the interpreter computes. The code they
// run was generated at build time by tests/compiled/make_compiled_tests.cpp from the same seeds this file
// draws from: 4000 random expressions held to evaluate_reference() bit for bit, and 60 random rule bases
// run side by side with the interpreter. Then the seam itself: a rule base is run compiled only when its
// fingerprint matches, as rules/paper.yaml compiled by the CMake function kbc_compile_rules() does; and the
// CLI's scenarios compile nothing.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "engine_fixtures.hpp"
#include "kbc/codegen/codegen.hpp"
#include "kbc/sim/scenario.hpp"
#include "random_expressions.hpp"
#include "random_rule_base.hpp"
#include "test_compiled_seeds.hpp"

extern const kbc::CompiledExpression kbc_test_expressions[];
extern const kbc::CompiledRuleBase
    test_paper_rules;  // tests/CMakeLists.txt: kbc_compile_rules(... rules/paper.yaml ...)
extern const char* const kbc_test_expression_texts[];
extern const int kbc_test_expression_compiled;
extern const kbc::CompiledRuleBase* const kbc_test_random_rules[];
extern const kbc::CompiledRuleBase* const kbc_test_fixed_rules[];

namespace {

using engine_test::agenda_of;
using engine_test::firings;
using kbc_test::pick;
using kbc_test::Rng;

// Host functions that record every call; the value depends on the arguments, so a wrong one shows.
struct Recorder {
  std::vector<double> calls;
  kbc::HostFunction function(int index) {
    return [this, index](const double* args, int count) {
      calls.push_back(index);
      double sum = 0.5 * index;
      for (int i = 0; i < count; ++i) {
        calls.push_back(args[i]);
        sum = sum * 1.5 - args[i];
      }
      return sum;
    };
  }
};

// `text` with its first `from` replaced by `to` (unchanged when there is none).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The decision trees in generated code (engine/src/rules/compiled_decision.cpp heads each with
// "// C conditions, D distinct: ...") that test fewer distinct conditions than their entries have.
int trees_with_shared_conditions(const std::string& code) {
  static const std::regex head(R"(// (\d+) conditions, (\d+) distinct: a decision tree)");
  int count = 0;
  for (auto it = std::sregex_iterator(code.begin(), code.end(), head); it != std::sregex_iterator(); ++it)
    count += std::stoi((*it)[2]) < std::stoi((*it)[1]);
  return count;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

kbc::EngineOptions options(bool direct, bool compiled, int cap, const kbc::CompiledRuleBase* code) {
  kbc::EngineOptions o;
  o.direct_groups = direct;
  o.max_firings_per_run = cap;
  if (compiled) o.compiled = {code};
  return o;
}

// `b` in the state `a` is in: firings and their order, host calls, slots, stamps, parameters, agenda.
// (Without a trace in `b`, the firings are compared as counts per rule.)
void require_same(const engine_test::Bench& a, const kbc::RunResult& ra, const engine_test::Bench& b,
                  const kbc::RunResult& rb) {
  if (b.engine.trace().enabled()) REQUIRE(firings(b.engine) == firings(a.engine));
  for (std::size_t r = 0; r < a.rules->rules.size(); ++r)
    REQUIRE(b.engine.firing_count(static_cast<int>(r)) == a.engine.firing_count(static_cast<int>(r)));
  REQUIRE(b.notes == a.notes);
  REQUIRE(rb.status == ra.status);
  REQUIRE(rb.firings == ra.firings);
  for (kbc::FactId f = 0; f < a.engine.memory().capacity(); ++f) {
    REQUIRE(b.engine.memory().alive(f) == a.engine.memory().alive(f));
    if (!a.engine.memory().alive(f)) continue;
    for (int s = 0; s < a.engine.memory().slot_count(f); ++s) REQUIRE(b.engine.slot(f, s) == a.engine.slot(f, s));
    REQUIRE(b.engine.memory().stamp(f) == a.engine.memory().stamp(f));
  }
  REQUIRE(b.engine.parameters() == a.engine.parameters());
  REQUIRE(b.engine.rejected_parameter_writes() == a.engine.rejected_parameter_writes());
  REQUIRE(agenda_of(b.engine) == agenda_of(a.engine));
}

// A fixed rule base (kbc_test::fixed_rule_bases()[index], compiled at build time) on three engines:
// interpreted, compiled, and compiled with every group through the agenda.
struct ThreeWays {
  std::string text;
  const kbc::CompiledRuleBase* code;
  engine_test::Bench interpreted, compiled, compiled_agenda;
  engine_test::Bench* all[3];
  explicit ThreeWays(int index)
      : text(kbc_test::fixed_rule_bases()[static_cast<std::size_t>(index)]),
        code(kbc_test_fixed_rules[index]),
        interpreted(text, options(true, false, 50, code)),
        compiled(text, options(true, true, 50, code)),
        compiled_agenda(text, options(false, true, 50, code)),
        all{&interpreted, &compiled, &compiled_agenda} {
    REQUIRE(compiled.engine.compiled() == code);
  }
};

}  // namespace

TEST_CASE("compiled expressions give the reference machine's result bit for bit, with the same host calls",
          "[compiled]") {
  kbc_test::Generator generator(kbc_test::expression_seed);
  kbc_test::Names names;
  std::vector<std::string> drawn;
  for (int i = 0; i < kbc_test::expression_count; ++i) drawn.push_back(generator.expression(1 + i % 7));
  for (const auto& text : kbc_test::fixed_expressions()) drawn.push_back(text);
  int index = 0, fixed = 0;
  for (const std::string& text : drawn) {
    kbc::CompileError error;
    auto expression = kbc::compile_expression(text, names, error);
    if (!expression) continue;
    fixed += &text >= &drawn[kbc_test::expression_count];
    INFO(text);
    REQUIRE(index < kbc_test_expression_compiled);
    REQUIRE(text == kbc_test_expression_texts[index]);  // the generator drew the same expressions
    for (const kbc_test::Inputs& inputs : kbc_test::input_sets()) {
      const double* facts[2] = {inputs.slots[0], inputs.slots[1]};
      Recorder reference_calls, compiled_calls;
      const kbc::HostFunction reference_host[4] = {reference_calls.function(0), reference_calls.function(1),
                                                   reference_calls.function(2), reference_calls.function(3)};
      const kbc::HostFunction compiled_host[4] = {compiled_calls.function(0), compiled_calls.function(1),
                                                  compiled_calls.function(2), compiled_calls.function(3)};
      const auto reference_calls_of = kbc::host_calls_of(reference_host, 4);
      const auto compiled_calls_of = kbc::host_calls_of(compiled_host, 4);
      kbc::EvalContext context;
      context.facts = facts;
      context.parameters = inputs.parameters;
      context.host = reference_calls_of.data();
      const double expected = kbc::evaluate_reference(*expression, context);
      const double got = kbc_test_expressions[index](facts, inputs.parameters, compiled_calls_of.data());
      INFO("reference " << expected << ", compiled " << got);
      REQUIRE(kbc_test::same_bits(got, expected));
      REQUIRE(compiled_calls.calls.size() == reference_calls.calls.size());
      for (std::size_t c = 0; c < compiled_calls.calls.size(); ++c)
        REQUIRE(kbc_test::same_bits(compiled_calls.calls[c], reference_calls.calls[c]));
    }
    ++index;
  }
  CHECK(index == kbc_test_expression_compiled);
  CHECK(index > 3900);
  CHECK(fixed == static_cast<int>(kbc_test::fixed_expressions().size()));
}

TEST_CASE("a compiled random rule base fires what the interpreter fires, with direct groups and through the agenda",
          "[compiled][engine]") {
  int multiword = 0, caps = 0, halts = 0, parameter_changes = 0, shared_outcomes = 0;
  for (int seed = 1; seed <= kbc_test::random_seeds + kbc_test::shared_seeds; ++seed) {
    Rng rng(static_cast<unsigned>(seed));
    const bool plain = seed <= kbc_test::random_seeds;
    const std::string text = plain ? kbc_test::seeded_rule_base(rng, seed) : kbc_test::shared_conditions_rule_base(rng);
    INFO("seed " << seed << "\n" << text);
    const kbc::CompiledRuleBase* code = kbc_test_random_rules[seed - 1];
    const int cap = pick(rng, 5, 120);
    engine_test::Bench interpreted(text, options(true, false, cap, code));
    engine_test::Bench compiled(text, options(true, true, cap, code));
    engine_test::Bench compiled_agenda(text, options(false, true, cap, code));
    engine_test::Bench untraced(text, options(true, true, cap, code));
    REQUIRE(interpreted.engine.compiled() == nullptr);
    REQUIRE(compiled.engine.compiled() == code);  // the fingerprint matched: this is the compiled code's rule base
    REQUIRE(compiled_agenda.engine.compiled() == code);
    engine_test::Bench* all[] = {&interpreted, &compiled, &compiled_agenda, &untraced};
    for (auto* b : all) b->engine.set_tracing(b != &untraced);
    const int t = interpreted.tpl("t"), u = interpreted.tpl("u");
    const int facts = pick(rng, 1, 5), others = pick(rng, 0, 3);
    std::vector<kbc::FactId> ids;
    for (int i = 0; i < facts + others; ++i) {
      const bool is_t = i < facts;
      kbc::FactId id = kbc::no_fact;
      for (auto* b : all) id = b->engine.assert_fact(is_t ? t : u);
      ids.push_back(id);
      for (int s = 0; s < (is_t ? 4 : 2); ++s) {
        const double v = s == 0 ? pick(rng, 0, facts - 1) : pick(rng, -2, 3);
        for (auto* b : all) b->engine.set_slot(id, s, v);
      }
    }
    for (int run = 0; run < 5; ++run) {
      INFO("run " << run);
      for (auto* b : all) b->notes.clear();
      const kbc::RunResult ri = interpreted.engine.run(), rc = compiled.engine.run(), ra = compiled_agenda.engine.run(),
                           ru = untraced.engine.run();
      require_same(interpreted, ri, compiled, rc);
      require_same(interpreted, ri, compiled_agenda, ra);
      require_same(interpreted, ri, untraced, ru);
      caps += ri.status == kbc::RunStatus::firing_cap;
      halts += ri.status == kbc::RunStatus::halted;
      const kbc::FactId f = ids[pick(rng, 0, facts + others - 1)];
      const int slot = pick(rng, 1, interpreted.engine.memory().slot_count(f) - 1);
      const double v = pick(rng, -2, 3);
      for (auto* b : all) b->engine.set_slot(f, slot, v);
      if (pick(rng, 0, 2) == 0) {
        const double p = pick(rng, 0, 3);
        for (auto* b : all) b->engine.set_parameter(0, p);
      }
    }
    multiword += plain && seed % 10 == 0;
    parameter_changes += interpreted.engine.parameter(0) != 1 || interpreted.engine.parameter(1) != 0;
    // A template's decision tree over fewer distinct conditions than its patterns test (each
    // tested once on a path): what the shared-condition bases are for.
    shared_outcomes += trees_with_shared_conditions(kbc::generate_compiled_rules(interpreted.engine.rules(), "x")) > 0;
  }
  CHECK(multiword == 6);
  CHECK(shared_outcomes >= kbc_test::shared_seeds * 2 / 3);
  CHECK(caps >= 3);
  CHECK(halts >= 1);
  CHECK(parameter_changes >= 10);
}

TEST_CASE("a compiled fixed rule base fires what the interpreter fires (a one-word group beside a two-word one)",
          "[compiled][engine]") {
  ThreeWays w(0);  // "strides"
  INFO(w.text);
  auto& [interpreted, compiled, compiled_agenda] = w.all;
  const int t = interpreted->tpl("t");
  kbc::FactId facts[2] = {kbc::no_fact, kbc::no_fact};
  for (auto* b : w.all) {
    b->engine.set_tracing(true);
    for (auto& f : facts) f = b->engine.assert_fact(t);
  }
  for (int run = 0; run < 4; ++run) {
    INFO("run " << run);
    const kbc::RunResult ri = interpreted->engine.run(), rc = compiled->engine.run(),
                         ra = compiled_agenda->engine.run();
    CHECK(ri.status == kbc::RunStatus::finished);  // refraction ends the group, not the cap
    require_same(*interpreted, ri, *compiled, rc);
    require_same(*interpreted, ri, *compiled_agenda, ra);
    for (auto* b : w.all) b->engine.set_slot(facts[run % 2], 0, 150.0 + run);  // the big group fires on it
  }
}

TEST_CASE(
    "a host function that turns the trace or a deadline check on inside a compiled group is obeyed at the next firing",
    "[compiled][engine]") {
  for (const bool deadline : {false, true}) {
    INFO((deadline ? "deadline check" : "trace") << " turned on by the third firing");
    ThreeWays w(1);  // "switches"
    auto& [interpreted, compiled, compiled_agenda] = w.all;
    for (auto* b : w.all) {
      kbc::Engine& engine = b->engine;
      engine.bind_function("flip", [&engine, deadline](const double* args, int) {
        if (args[0] == 3) {
          if (deadline) engine.set_deadline_check([](void*) { return true; }, nullptr);
          else engine.set_tracing(true);
        }
        return args[0];
      });
      b->engine.assert_fact(b->tpl("t"));
    }
    const kbc::RunResult ri = interpreted->engine.run(), rc = compiled->engine.run(),
                         ra = compiled_agenda->engine.run();
    CHECK(ri.status == (deadline ? kbc::RunStatus::deadline : kbc::RunStatus::finished));
    CHECK(ri.firings == (deadline ? 3 : 6));
    if (!deadline) CHECK(interpreted->engine.trace().firings().size() == 3);  // the three after the switch
    require_same(*interpreted, ri, *compiled, rc);
    require_same(*interpreted, ri, *compiled_agenda, ra);
  }
}

TEST_CASE("an action's run of slot writes dates each fact it changed once, at its end, in pattern order",
          "[compiled][engine][agenda]") {
  ThreeWays w(2);  // "dating"
  auto& [interpreted, compiled, compiled_agenda] = w.all;
  for (auto* b : w.all) {
    INFO((b == interpreted ? "interpreted" : b == compiled ? "compiled" : "compiled, agenda only"));
    kbc::FactId f[5];
    for (int id = 1; id <= 4; ++id) f[id] = b->add("t", {{"id", id}});
    const kbc::RunResult result = b->engine.run();
    CHECK(result.firings == 6);
    // `apart` fires first (its facts are newer): 4 dated, then (after K) 3; then `together`: 1, then 2,
    // one stamp each although 1 was written twice and after 2. `look` (which writes nothing) takes the
    // newest first.
    const auto& memory = b->engine.memory();
    CHECK(memory.stamp(f[2]) == memory.stamp(f[1]) + 1);
    CHECK(memory.stamp(f[1]) > memory.stamp(f[3]));
    CHECK(memory.stamp(f[3]) > memory.stamp(f[4]));
    CHECK(b->notes == std::vector<std::vector<double>>{{2}, {1}, {3}, {4}});
  }
  require_same(*interpreted, {}, *compiled, {});
  require_same(*interpreted, {}, *compiled_agenda, {});
}

TEST_CASE("a pass bit retested after a parameter change reads the slots as they are then",
          "[compiled][engine][agenda]") {
  ThreeWays w(3);  // "passes"
  auto& [interpreted, compiled, compiled_agenda] = w.all;
  REQUIRE(compiled->engine.compiled() == w.code);
  for (auto* b : w.all) {
    INFO((b == interpreted ? "interpreted" : b == compiled ? "compiled" : "compiled, agenda only"));
    b->engine.set_tracing(true);
    const kbc::FactId x = b->add("t", {{"id", 1}, {"a", 5}});
    const kbc::FactId y = b->add("u", {{"id", 1}});
    const int P = b->param("P");
    b->engine.run();                // pair fires: note(0)
    b->engine.set_parameter(P, 1);  // x's pass bit retested: both own conditions hold
    b->engine.run();
    b->engine.set_slot(x, b->slot_of(x, "b"), 5);  // x no longer passes
    b->engine.run();
    b->engine.set_parameter(P, 2);  // retested again: x.b < 1 is false now
    b->engine.run();
    b->engine.set_slot(y, b->slot_of(y, "v"), 1);  // y changed: its join finds no x that passes
    b->engine.run();
    CHECK(b->notes == std::vector<std::vector<double>>{{0}});
  }
  require_same(*interpreted, {}, *compiled, {});
  require_same(*interpreted, {}, *compiled_agenda, {});
}

TEST_CASE("a template too wide for a decision tree is compiled as plain tests and fires what the interpreter fires",
          "[compiled][engine]") {
  ThreeWays w(4);  // "wide"
  auto& [interpreted, compiled, compiled_agenda] = w.all;
  const std::string code = kbc::generate_compiled_rules(interpreted->engine.rules(), "wide");
  CHECK(code.find("t0_alpha(") != std::string::npos);           // the template is compiled...
  CHECK(code.find("a decision tree of") == std::string::npos);  // ...without a tree
  const int t = interpreted->tpl("t");
  kbc::FactId facts[3] = {kbc::no_fact, kbc::no_fact, kbc::no_fact};
  for (auto* b : w.all) {
    b->engine.set_tracing(true);
    for (auto& f : facts) f = b->engine.assert_fact(t);
  }
  int firings = 0, finished = 0;
  for (int run = 0; run < 120; ++run) {  // a, b, c of one fact through -1..4, -1..4, 0..3
    INFO("run " << run);
    const kbc::FactId f = facts[run % 3];
    for (auto* b : w.all) {
      b->engine.set_slot(f, 0, run % 6 - 1);
      b->engine.set_slot(f, 1, run / 6 % 6 - 1);
      b->engine.set_slot(f, 2, run / 36 % 4);
    }
    const kbc::RunResult ri = interpreted->engine.run(), rc = compiled->engine.run(),
                         ra = compiled_agenda->engine.run();
    require_same(*interpreted, ri, *compiled, rc);
    require_same(*interpreted, ri, *compiled_agenda, ra);
    firings += ri.firings;
    finished += ri.status == kbc::RunStatus::finished;  // ended with no rule left to fire, not at the cap
  }
  CHECK(firings > 120);
  CHECK(finished == 120);
}

TEST_CASE("a compiled action that writes a joined slot leaves the joins the interpreter's", "[compiled][engine]") {
  ThreeWays w(5);  // "rekey"
  auto& [interpreted, compiled, compiled_agenda] = w.all;
  for (auto* b : w.all) {
    INFO((b == interpreted ? "interpreted" : b == compiled ? "compiled" : "compiled, agenda only"));
    b->engine.set_tracing(true);
    std::vector<kbc::FactId> u;
    for (int id = 0; id <= 5; ++id) u.push_back(b->add("u", {{"id", id}, {"v", 10 + id}}));
    const kbc::FactId x = b->add("t", {{"id", 0}});
    b->engine.run();        // move fires three times (id 0 -> 3), then pair finds u 3
    b->set(u[3], "v", 23);  // u 3 changed: its join finds x, whose id is 3 now
    b->engine.run();
    b->set(u[0], "v", 20);  // ... and u 0 no longer does
    b->engine.run();
    b->set(x, "x", 1);  // two more moves: id 5
    b->engine.run();
    b->set(u[5], "v", 25);
    b->set(u[3], "v", 33);
    b->engine.run();
    CHECK(b->notes == std::vector<std::vector<double>>{{3, 13}, {3, 23}, {5, 15}, {5, 25}});
  }
  require_same(*interpreted, {}, *compiled, {});
  require_same(*interpreted, {}, *compiled_agenda, {});
}

TEST_CASE("the engine runs compiled code only for a rule base with its fingerprint", "[compiled]") {
  const std::string paper = read(std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml");
  REQUIRE_FALSE(paper.empty());
  kbc::EngineOptions with_shipped;
  with_shipped.compiled = {&test_paper_rules};

  SECTION("rules/paper.yaml as shipped, and with only its docs and comments changed") {
    engine_test::Bench shipped(paper, with_shipped);
    REQUIRE(shipped.engine.compiled() != nullptr);
    CHECK(std::string(shipped.engine.compiled()->name) == "paper");
    // Which of its patterns a node passes, compiled: the search's 13 rules, learn_from_sample's n and
    // gain_against_search's n.
    const kbc::CompiledRuleBase& code = *shipped.engine.compiled();
    REQUIRE(code.template_count == 4);  // sample, node, experience, monitor
    const int node = shipped.tpl("node");
    CHECK(code.templates[node].patterns == 15);
    CHECK(code.templates[node].alpha != nullptr);
    CHECK(code.templates[shipped.tpl("sample")].alpha == nullptr);  // no own conditions
    const std::string redocumented =
        replaced(replaced(paper, "doc: keep the augment", "doc: remember the augment"), "# Written by the controller",
                 "# Written, every sample, by the controller");
    REQUIRE(redocumented != paper);
    engine_test::Bench edited(redocumented, with_shipped);
    CHECK(edited.engine.compiled() == shipped.engine.compiled());
  }
  SECTION("a condition, an action, a salience or a group changed: interpreted") {
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"abs(n.e) <= eps]", "abs(n.e) < eps]"},
             {"n.c: n.b - (n.b - n.c) * K", "n.c: n.b - (n.b - n.c) * K * 1"},
             {"salience: 40", "salience: 41"},
             {"groups: [supervise, start, search, learn]", "groups: [supervise, start, search, learn, extra]"}}) {
      INFO(from << " -> " << to);
      const std::string text = replaced(paper, from, to);
      REQUIRE(text != paper);
      engine_test::Bench edited(text, with_shipped);
      CHECK(edited.engine.compiled() == nullptr);
    }
  }
  SECTION("two rules of the same salience swapped: interpreted (the agenda's order on a fact changed)") {
    const auto upper = paper.find("  - name: widen_upper_bound"), lower = paper.find("  - name: widen_lower_bound"),
               next = paper.find("  - name: ask_operator_upper");
    REQUIRE(upper < lower);
    REQUIRE(lower < next);
    const std::string swapped = paper.substr(0, upper) + paper.substr(lower, next - lower) +
                                paper.substr(upper, lower - upper) + paper.substr(next);
    REQUIRE(swapped.size() == paper.size());
    engine_test::Bench edited(swapped, with_shipped);
    CHECK(edited.engine.compiled() == nullptr);
  }
  SECTION("no compiled rule bases offered") {
    engine_test::Bench plain(paper);
    CHECK(plain.engine.compiled() == nullptr);
  }
}

TEST_CASE("a scenario's engine interprets its rules, the shipped ones too: the CLI compiles nothing",
          "[compiled][scenario]") {
  const std::string path = std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml";
  kbc::Diagnostics diagnostics;
  auto scenario = kbc::sim::load_scenario(path, {}, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(scenario);
  CHECK(scenario->controller.engine.compiled.empty());
  kbc::Engine engine(scenario->rules, scenario->controller.engine);
  CHECK(engine.compiled() == nullptr);
  kbc::Diagnostics rejected;
  CHECK_FALSE(kbc::sim::load_scenario(path, {{"controller.compiled", "true"}}, rejected));  // no such key any more
}
