// Backward chaining: goals proved by the rules that conclude them, sub-goals, cycles, depth.
#include <catch2/catch.hpp>

#include "engine_fixtures.hpp"
#include "kbc/rules/engine.hpp"

namespace {
const char* chooser = R"yaml(
templates:
  node: {c: 0, learned: 0, ok: 0}
goals:
  start_node: {args: [node], doc: where the search starts}
  trusted: {args: [node]}
groups: [main]
rules:
  - name: from_learned
    concludes: start_node
    salience: 10
    match: {n: node}
    if: n.learned == 1
    requires: ["trusted(n)"]
    then: [set: {n.c: 5}]
  - name: from_root
    concludes: start_node
    match: {n: node}
    then: [set: {n.c: 0}]
  - name: trust_when_ok
    concludes: trusted
    match: {n: node}
    if: n.ok == 1
    then: [set: {n.ok: 2}]
  - name: choose
    match: {n: node}
    if: n.c == 0 && n.learned >= 0
    then: [prove: start_node(n)]
)yaml";

struct Chooser {
  std::shared_ptr<const kbc::RuleBase> rules;
  std::unique_ptr<kbc::Engine> engine;
  kbc::FactId node = kbc::no_fact;
  explicit Chooser(kbc::EngineOptions options = {}) {
    kbc::Diagnostics d;
    rules = kbc::RuleBase::load_string(chooser, "chooser.yaml", d);
    INFO(d.format());
    REQUIRE(rules);
    engine = std::make_unique<kbc::Engine>(rules, options);
    engine->set_tracing(true);
    node = engine->assert_fact(0);
  }
  void set(const char* slot, double v) { engine->set_slot(node, *rules->templates[0].slot(slot), v); }
  double get(const char* slot) const { return engine->slot(node, *rules->templates[0].slot(slot)); }
  bool prove_start() { return engine->prove(*rules->find_goal("start_node"), &node, 1); }
};
}  // namespace

TEST_CASE("a goal is proved by its highest-salience rule whose conditions and sub-goals hold", "[backward]") {
  Chooser c;
  c.set("learned", 1);
  c.set("ok", 1);
  CHECK(c.prove_start());
  CHECK(c.get("c") == 5);   // from_learned ran its actions
  CHECK(c.get("ok") == 2);  // after trust_when_ok proved the sub-goal
  const auto& proofs = c.engine->trace().proofs();
  REQUIRE(proofs.size() == 2);  // the sub-goal ends first
  CHECK(c.rules->goals[proofs[0].goal].name == "trusted");
  CHECK(proofs[0].depth == 1);
  CHECK(proofs[1].depth == 0);
  CHECK(c.rules->rules[proofs[1].rule].name == "from_learned");
}

TEST_CASE("when a rule's sub-goal fails, the next rule for the goal is tried", "[backward]") {
  Chooser c;
  c.set("learned", 1);  // ok stays 0: 'trusted' cannot be proved
  c.set("c", 9);
  CHECK(c.prove_start());
  CHECK(c.get("c") == 0);  // from_root
  const auto& proofs = c.engine->trace().proofs();
  REQUIRE(proofs.size() == 2);
  CHECK(proofs[0].outcome == kbc::ProofStep::Outcome::failed);
  CHECK(c.rules->rules[proofs[1].rule].name == "from_root");
}

TEST_CASE("a forward rule proves a goal with `prove:`, and the trace ties the proof to that firing", "[backward]") {
  Chooser c;
  c.set("learned", 1);
  c.set("ok", 1);
  c.engine->run();
  CHECK(c.get("c") == 5);
  const auto& trace = c.engine->trace();
  REQUIRE(trace.firings().size() == 1);
  CHECK(c.rules->rules[trace.firings()[0].rule].name == "choose");
  REQUIRE(!trace.proofs().empty());
  CHECK(trace.proofs().back().firing == 0);
  CHECK(c.engine->firing_count(*c.rules->find_rule("from_learned")) == 1);
}

TEST_CASE("rules that conclude goals never fire on their own from the agenda", "[backward]") {
  Chooser c;
  c.set("c", 3);  // 'choose' does not match; nothing asks for start_node
  c.engine->run();
  CHECK(c.engine->trace().firings().empty());
  CHECK(c.get("c") == 3);
}

TEST_CASE("sub-goals deeper than max_proof_depth fail instead of recursing", "[backward]") {
  kbc::EngineOptions options;
  options.max_proof_depth = 0;
  Chooser c(options);
  c.set("learned", 1);
  c.set("ok", 1);
  CHECK(c.prove_start());  // from_learned needs depth 1: it fails, from_root proves
  CHECK(c.get("c") == 0);
  CHECK(c.engine->trace().proofs()[0].outcome == kbc::ProofStep::Outcome::too_deep);
}

TEST_CASE("a goal that depends on itself is rejected when the rule file loads", "[backward]") {
  const char* cyclic = R"yaml(
templates: {node: {x: 0}}
goals:
  a: {args: [node]}
  b: {args: [node]}
rules:
  - {name: ra, concludes: a, match: {n: node}, requires: ["b(n)"], then: [set: {n.x: 1}]}
  - {name: rb, concludes: b, match: {n: node}, requires: ["a(n)"], then: [set: {n.x: 2}]}
)yaml";
  kbc::Diagnostics d;
  CHECK_FALSE(kbc::RuleBase::load_string(cyclic, "cyclic.yaml", d));
  CHECK_THAT(d.format(), Catch::Contains("depends on itself: a -> b -> a"));
}

TEST_CASE("a goal without a concluding rule, or proved with the wrong arguments, is a load error", "[backward]") {
  const char* bad = R"yaml(
templates: {node: {x: 0}, other: {y: 0}}
goals:
  lonely: {args: [node]}
  pick: {args: [node]}
rules:
  - {name: rp, concludes: pick, match: {n: node}, then: [set: {n.x: 1}]}
  - {name: caller, match: {o: other}, then: [prove: pick(o)]}
)yaml";
  kbc::Diagnostics d;
  CHECK_FALSE(kbc::RuleBase::load_string(bad, "bad.yaml", d));
  CHECK_THAT(d.format(), Catch::Contains("goal 'lonely' has no rule that concludes it"));
  CHECK_THAT(d.format(), Catch::Contains("argument 1 of 'pick' must be a 'node'"));
}

// A goal rule whose conditions on parameters alone are false is not tried (prove_goal reads its gate);
// the gate follows the parameters, so the rule proves the goal once they change, and stops again.
TEST_CASE("a goal rule is tried only while its conditions on parameters hold, as they change", "[backward]") {
  const char* text = R"yaml(
templates:
  node: {c: 0}
parameters:
  on: {default: 0}
  level: {default: 1}
goals:
  start: {args: [node]}
groups: [main]
rules:
  - name: when_on
    concludes: start
    salience: 10
    match: {n: node}
    if: [on == 1, level > 2, n.c >= 0]
    then: [set: {n.c: 7}]
  - name: otherwise
    concludes: start
    match: {n: node}
    then: [set: {n.c: 1}]
)yaml";
  kbc::Diagnostics d;
  auto rules = kbc::RuleBase::load_string(text, "gated.yaml", d);
  INFO(d.format());
  REQUIRE(rules);
  kbc::Engine engine(rules, {});
  const kbc::FactId node = engine.assert_fact(0);
  const int goal = *rules->find_goal("start");
  const int on = *rules->find_parameter("on"), level = *rules->find_parameter("level");
  auto prove = [&] { return engine.prove(goal, &node, 1) ? engine.slot(node, 0) : -1.0; };
  CHECK(prove() == 1);  // both parameter conditions false
  engine.set_parameter(on, 1);
  CHECK(prove() == 1);  // one still false
  engine.set_parameter(level, 3);
  CHECK(prove() == 7);
  engine.set_parameter(on, 0);
  CHECK(prove() == 1);
  engine.set_parameter(on, 1);
  engine.set_slot(node, 0, -5);  // the gate open, a condition on the fact false
  CHECK(prove() == 1);
}

TEST_CASE("a proof asked by the host reads its arguments as they were asked, though the goal rules change them",
          "[backward]") {
  // The host passes the live facts of `node` as the argument array; the goal rule retracts the first,
  // which moves the other into its place in that array.
  engine_test::Bench b(R"yaml(
kbc: 1
templates:
  node: {c: 0}
goals:
  g: {args: [node]}
groups: [main]
rules:
  - name: drop
    concludes: g
    match: {n: node}
    then: [retract: n]
)yaml");
  b.engine.set_tracing(true);
  const kbc::FactId first = b.add("node");
  const kbc::FactId second = b.add("node");
  const kbc::FactId* live = b.engine.memory().facts_of(0).data();
  REQUIRE(live[0] == first);
  CHECK(b.engine.prove(0, live, 1));
  CHECK_FALSE(b.engine.memory().alive(first));
  CHECK(b.engine.memory().alive(second));
  const auto& proofs = b.engine.trace().proofs();
  REQUIRE(proofs.size() == 1);
  CHECK(proofs[0].arguments[0] == first);
  CHECK(proofs[0].outcome == kbc::ProofStep::Outcome::proved);
  const kbc::FactId too_many[kbc::max_patterns_per_rule + 1] = {second, second, second, second, second};
  CHECK_FALSE(b.engine.prove(0, too_many, kbc::max_patterns_per_rule + 1));  // more arguments than a rule binds
  CHECK(b.engine.memory().alive(second));
}
