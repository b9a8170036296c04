// Random rule bases for the tests that hold one way of running rules to another (test_direct_groups.cpp,
// test_compiled.cpp and the generator of the compiled code it runs, tests/compiled/). Templates t {id a b c}
// and u {id v}, parameters P and Q, a host function note(v), a goal mark(t) (two rules, one gated on P,
// proved by the join in `after`); groups before (a join), direct (the rules under test), after (a join
// reading what they wrote) and second (another direct group, often empty).
#pragma once

#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace kbc_test {

using Rng = std::mt19937;

inline int pick(Rng& rng, int low, int high) { return std::uniform_int_distribution<int>(low, high)(rng); }

// A condition on x (a fact of t: slots id a b c; of u: id v), some reading parameters P and Q.
inline std::string condition(Rng& rng, bool on_t) {
  if (!on_t) {
    switch (pick(rng, 0, 2)) {
      case 0: return "x.v < " + std::to_string(pick(rng, 0, 3));
      case 1: return "x.v >= P";
      default: return "Q == 0";
    }
  }
  const char* slot[] = {"x.a", "x.b", "x.c"};
  const std::string s = slot[pick(rng, 0, 2)], r = slot[pick(rng, 0, 2)];
  switch (pick(rng, 0, 8)) {
    case 0: return s + " < " + std::to_string(pick(rng, -2, 3));
    case 1: return s + " >= " + r;
    case 2: return "abs(" + s + " - " + r + ") <= 1";
    case 3: return s + " + " + r + " > P";
    case 4: return "P > " + std::to_string(pick(rng, 0, 3));  // a gate
    case 5: return s + " == 1 || " + r + " == 2";
    case 6: return s + " != " + r;
    case 7: return "(" + s + " > 0 ? " + r + " : 1) < Q + 2";  // on the expression machine
    default: return s + " > -1";
  }
}

// An action's assignment; many of them stop changing anything after a while (refraction then matters).
inline std::string assignment(Rng& rng, bool on_t) {
  if (!on_t) {
    switch (pick(rng, 0, 2)) {
      case 0: return "x.v: \"min(x.v + 1, 3)\"";
      case 1: return "x.v: 0";
      default: return "Q: \"1 - Q\"";
    }
  }
  switch (pick(rng, 0, 8)) {
    case 0: return "x.a: \"min(x.a + 1, 3)\"";
    case 1: return "x.b: \"max(x.b - 1, -2)\"";
    case 2: return "x.c: x.a";
    case 3: return "x.a: 0";
    case 4: return "x.c: \"min(x.c + x.b, 2)\"";
    case 5: return "P: \"min(P + 1, 4)\"";
    case 6: return "Q: \"1 - Q\"";
    case 7: return "x.b: \"x.a - x.c\"";
    default: return "x.c: 1";
  }
}

// A few conditions per template that every rule of a base draws its own from, so that the rules share
// many of them (what the compiled decision trees of engine/src/rules/compiled_decision.hpp are for).
struct ConditionPool {
  std::vector<std::string> t, u;
};
inline ConditionPool draw_condition_pool(Rng& rng) {
  ConditionPool pool;
  for (int i = pick(rng, 3, 5); i > 0; --i) pool.t.push_back(condition(rng, true));
  for (int i = pick(rng, 1, 2); i > 0; --i) pool.u.push_back(condition(rng, false));
  return pool;
}

// Groups: before (a join, so not direct), the direct group under test, after (a join reading what it
// wrote), and second (another direct group, often empty). Conditions from `pool` when there is one.
inline std::string random_rule_base(Rng& rng, int rules, const ConditionPool* pool = nullptr) {
  std::ostringstream out;
  out << "kbc: 1\nname: random\ntemplates:\n  t: {id: 0, a: 0, b: 0, c: 0}\n  u: {id: 0, v: 0}\n"
         "parameters:\n  P: {default: 1}\n  Q: {default: 0}\nfunctions:\n  note: {args: 1}\n"
         "goals:\n  mark: {args: [t]}\n"
         "groups: [before, direct, after, second]\nrules:\n"
         "  - name: mark_when_a\n    concludes: mark\n    salience: 5\n    match: {x: t}\n"
         "    if: [x.a > 0, P > 1]\n    then:\n      - set: {x.c: \"min(x.c + 1, 2)\"}\n      - call: note(x.c)\n"
         "  - name: mark_otherwise\n    concludes: mark\n    match: {x: t}\n    then:\n"
         "      - set: {x.c: \"min(x.c, 0)\"}\n"
         "  - name: before_join\n    group: before\n    match: {x: t, y: u}\n"
         "    if: [x.id == y.id, y.v > x.b + Q, x.b < 3]\n    then:\n      - set: {x.b: \"x.b + 1\"}\n";
  const int second = pick(rng, 0, 4);  // a second direct group, of fewer words than the first
  for (int i = 0; i < rules + second; ++i) {
    const bool on_t = pick(rng, 0, 4) != 0;
    out << "  - name: r" << i << "\n    group: " << (i < rules ? "direct" : "second")
        << "\n    salience: " << 5 * pick(rng, 0, 2) << "\n"
        << "    match: {x: " << (on_t ? "t" : "u") << "}\n";
    const int conditions = pick(rng, 0, 3);
    if (conditions > 0) {
      out << "    if:\n";
      const std::vector<std::string>* from = pool ? (on_t ? &pool->t : &pool->u) : nullptr;
      for (int c = 0; c < conditions; ++c) {
        const std::string text =
            from ? (*from)[static_cast<std::size_t>(pick(rng, 0, static_cast<int>(from->size()) - 1))]
                 : condition(rng, on_t);
        out << "      - \"" << text << "\"\n";
      }
    }
    out << "    then:\n";
    const int sets = pick(rng, 1, 2);
    for (int s = 0; s < sets; ++s) out << "      - set: {" << assignment(rng, on_t) << "}\n";
    if (pick(rng, 0, 6) == 0) out << "      - call: note(" << (on_t ? "x.a" : "x.v") << ")\n";
    if (pick(rng, 0, 40) == 0) out << "      - halt\n";
  }
  out << "  - name: after_join\n    group: after\n    match: {x: t, y: u}\n"
         "    if: [x.id == y.id, x.a > y.v + P - 2]\n    then:\n      - set: {y.v: \"y.v + 1\"}\n"
         "      - call: note(y.v)\n      - prove: mark(x)\n";
  return out.str();
}

// The rule base of a seed as the tests draw it: 1 to 14 rules under test, 65 to 90 (several mask words)
// for every tenth seed. `rng` is left where the drawing ends.
inline std::string seeded_rule_base(Rng& rng, int seed) {
  const int rules = seed % 10 == 0 ? pick(rng, 65, 90) : pick(rng, 1, 14);
  return random_rule_base(rng, rules);
}

// A rule base whose rules share their conditions (draw_condition_pool): 4 to 14 rules under test.
inline std::string shared_conditions_rule_base(Rng& rng) {
  const ConditionPool pool = draw_condition_pool(rng);
  return random_rule_base(rng, pick(rng, 4, 14), &pool);
}

// Fixed rule bases for cases the random ones reach too rarely, compiled by tests/compiled/ as well:
// a one-word direct group beside one of more than 64 rules (so a fact's masks are two words apart), whose
// rule fires without changing its fact: refraction, not a firing cap, must end the group; a group whose
// host function may turn the trace or a deadline check on; rules whose writes show how changes are dated;
// a join whose pass bit a parameter change retests; a group too wide for a decision tree.
inline std::vector<std::string> fixed_rule_bases() {
  std::ostringstream out;
  out << "kbc: 1\nname: strides\ntemplates:\n  t: {a: 0, b: 0}\ngroups: [big, small]\nrules:\n";
  for (int i = 0; i < 65; ++i)
    out << "  - name: big" << i << "\n    group: big\n    match: {x: t}\n    if: [x.a > " << 100 + i
        << "]\n    then: [set: {x.a: " << i << "}]\n";
  out << "  - name: same\n    group: small\n    match: {x: t}\n    then: [set: {x.b: x.b}]\n"
         "  - name: count\n    group: small\n    salience: -1\n    match: {x: t}\n    if: [x.b < 2]\n"
         "    then: [set: {x.b: \"x.b + 1\"}]\n";
  // A one-word group whose firings call a host function (which may turn the trace or a deadline check on).
  const std::string switches = R"yaml(kbc: 1
name: switches
templates:
  t: {a: 0, n: 0}
functions:
  flip: {args: 1}
groups: [count]
rules:
  - name: step
    group: count
    match: {x: t}
    if: [x.n < 6]
    then: [set: {x.n: "x.n + 1", x.a: "flip(x.n)"}]
)yaml";
  // Rules whose slot writes are dated once per run of writes, in pattern order (rules/README.md).
  const std::string dating = R"yaml(kbc: 1
name: dating
templates:
  t: {id: 0, x: 0, y: 0}
parameters:
  K: {default: 0}
functions:
  note: {args: 1}
groups: [change, look]
rules:
  - name: together
    group: change
    doc: one run of writes, q first and p last
    match: {p: t, q: t}
    if: [p.id == 1, q.id == 2, p.x == 0]
    then:
      - set: {q.x: 1, p.x: 1, p.y: 5}
  - name: apart
    group: change
    doc: two runs, ended by the parameter write between them
    match: {p: t, q: t}
    if: [p.id == 3, q.id == 4, p.x == 0]
    then:
      - set: {q.x: 1}
      - set: {K: 1}
      - set: {p.x: 1}
  - name: look
    group: look
    match: {f: t}
    if: [f.x == 1]
    then:
      - call: note(f.id)
)yaml";
  // A join whose pattern x has own conditions on a slot and on a parameter: a change of P retests x's
  // pass bit, with the outcome of x.b < 1 as it is after x.b changed (compiled code keeps no outcomes).
  const std::string passes = R"yaml(kbc: 1
name: passes
templates:
  t: {id: 0, a: 0, b: 0}
  u: {id: 0, v: 0}
parameters:
  P: {default: 0}
functions:
  note: {args: 1}
groups: [look]
rules:
  - name: pair
    group: look
    match: {x: t, y: u}
    if: [x.a > P, x.b < 1, x.id == y.id]
    then:
      - call: note(x.b)
)yaml";
  // Sixty rules in one group drawing three conditions each from twelve: too many distinct outcomes for
  // a decision tree (compiled_decision.hpp; over 10 000 nodes), so the group's test and the template's
  // pass bits are compiled as plain tests one rule after another. Each rule that holds fires once after
  // a change (the first sets x.d, the others change nothing), so a group's run ends with none left.
  std::ostringstream wide;
  wide << "kbc: 1\nname: wide\ntemplates:\n  t: {a: 0, b: 0, c: 0, d: 0}\ngroups: [many]\nrules:\n";
  auto pooled = [](int k) {
    const char* form[] = {"x.a > ", "x.b < ", "x.c != "};
    return form[k / 4] + std::to_string(k % 4);
  };
  for (int i = 0; i < 60; ++i)
    wide << "  - name: w" << i << "\n    group: many\n    match: {x: t}\n    if: [" << pooled(i * 5 % 12) << ", "
         << pooled((i * 7 + 3) % 12) << ", " << pooled((i * 11 + 8) % 12) << "]\n    then: [set: {x.d: 1}]\n";
  // A direct group whose compiled actions write a slot a later group's equality join reads (x.id) beside one it
  // does not (x.x), and the join that finds its partner by that slot.
  const std::string rekey = R"yaml(kbc: 1
name: rekey
templates:
  t: {id: 0, x: 0}
  u: {id: 0, v: 0}
functions:
  note: {args: 2}
groups: [move, look]
rules:
  - name: move
    group: move
    match: {x: t}
    if: [x.x < 3]
    then: [set: {x.id: "x.id + 1", x.x: "x.x + 1"}]
  - name: pair
    group: look
    match: {x: t, y: u}
    if: [x.id == y.id]
    then:
      - call: note(x.id, y.v)
)yaml";
  return {out.str(), switches, dating, passes, wide.str(), rekey};
}

}  // namespace kbc_test
