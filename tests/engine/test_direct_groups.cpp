// Direct groups (engine_direct.cpp) fire without the agenda; they must fire exactly what the agenda
// would. Random rule bases, run side by side with EngineOptions::direct_groups on and off: the same
// firings in the same order, the same facts, parameters, statuses and agendas after every run.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "engine_fixtures.hpp"
#include "random_rule_base.hpp"

namespace {

using engine_test::agenda_of;
using engine_test::firings;
using kbc_test::pick;
using kbc_test::Rng;

struct Pair {
  engine_test::Bench agenda, direct;
  Pair(const std::string& text, int cap) : agenda(text, options(false, cap)), direct(text, options(true, cap)) {
    agenda.engine.set_tracing(true);
    direct.engine.set_tracing(true);
  }
  static kbc::EngineOptions options(bool direct, int cap) {
    kbc::EngineOptions o;
    o.direct_groups = direct;
    o.max_firings_per_run = cap;
    return o;
  }
};

}  // namespace

TEST_CASE("a direct group fires what the agenda fires, in the same order, on random rule bases", "[engine][direct]") {
  int direct_groups_seen = 0, multiword = 0, parameter_flushes = 0, caps = 0, halts = 0, reasserted = 0;
  for (int seed = 1; seed <= 400; ++seed) {
    Rng rng(static_cast<unsigned>(seed));
    const std::string text = kbc_test::seeded_rule_base(rng, seed);
    INFO("seed " << seed << "\n" << text);
    Pair pair(text, pick(rng, 5, 120));
    kbc::Engine& a = pair.agenda.engine;
    kbc::Engine& d = pair.direct.engine;
    const int t = pair.agenda.tpl("t"), u = pair.agenda.tpl("u");
    const int facts = pick(rng, 1, 5), others = pick(rng, 0, 3);
    std::vector<kbc::FactId> ids;
    for (int i = 0; i < facts + others; ++i) {
      const bool is_t = i < facts;
      const kbc::FactId fa = a.assert_fact(is_t ? t : u), fd = d.assert_fact(is_t ? t : u);
      REQUIRE(fa == fd);
      ids.push_back(fa);
      const int slots = is_t ? 4 : 2;
      for (int s = 0; s < slots; ++s) {
        const double v = s == 0 ? pick(rng, 0, facts - 1) : pick(rng, -2, 3);
        a.set_slot(fa, s, v);
        d.set_slot(fd, s, v);
      }
    }
    for (int run = 0; run < 5; ++run) {
      INFO("run " << run);
      pair.agenda.notes.clear();
      pair.direct.notes.clear();
      const kbc::RunResult ra = a.run(), rd = d.run();
      REQUIRE(firings(d) == firings(a));
      REQUIRE(pair.direct.notes == pair.agenda.notes);  // the host called alike, in the same order
      REQUIRE(rd.status == ra.status);
      REQUIRE(rd.firings == ra.firings);
      for (kbc::FactId f = 0; f < a.memory().capacity(); ++f) {
        REQUIRE(d.memory().alive(f) == a.memory().alive(f));
        if (!a.memory().alive(f)) continue;
        for (int s = 0; s < a.memory().slot_count(f); ++s) REQUIRE(d.slot(f, s) == a.slot(f, s));
        REQUIRE(d.memory().stamp(f) == a.memory().stamp(f));
      }
      REQUIRE(d.parameters() == a.parameters());
      REQUIRE(agenda_of(d) == agenda_of(a));
      caps += ra.status == kbc::RunStatus::firing_cap;
      halts += ra.status == kbc::RunStatus::halted;
      // The host changes a slot and sometimes a parameter between runs, the same in both.
      const kbc::FactId f = ids[pick(rng, 0, facts + others - 1)];
      const int slot = pick(rng, 1, a.memory().slot_count(f) - 1);
      const double v = pick(rng, -2, 3);
      a.set_slot(f, slot, v);
      d.set_slot(f, slot, v);
      if (pick(rng, 0, 2) == 0) {
        const double p = pick(rng, 0, 3);
        a.set_parameter(0, p);
        d.set_parameter(0, p);
      }
      if (pick(rng, 0, 3) == 0) {  // a fact retracted and one asserted in its place (its id reused)
        const std::size_t i = static_cast<std::size_t>(pick(rng, 0, facts + others - 1));
        const int tpl = a.memory().template_of(ids[i]);
        a.retract(ids[i]);
        d.retract(ids[i]);
        const kbc::FactId fa = a.assert_fact(tpl), fd = d.assert_fact(tpl);
        REQUIRE(fa == fd);
        ids[i] = fa;
        const double w = pick(rng, -2, 3);
        a.set_slot(fa, 1, w);
        d.set_slot(fd, 1, w);
        ++reasserted;
      }
    }
    direct_groups_seen += 1;
    multiword += seed % 10 == 0;  // more than 64 rules: several words
    parameter_flushes += a.parameter(0) != 1 || a.parameter(1) != 0;
  }
  // The cases that matter were met (the generator is not degenerate).
  CHECK(direct_groups_seen == 400);
  CHECK(multiword >= 30);
  CHECK(caps >= 20);
  CHECK(halts >= 5);
  CHECK(parameter_flushes >= 50);
  CHECK(reasserted >= 200);
}

TEST_CASE("a direct group's changes reach a later group's join", "[engine][direct]") {
  engine_test::Bench bench(
      "kbc: 1\nname: g\ntemplates:\n  t: {a: 0}\ngroups: [one, two]\nrules:\n"
      "  - name: single\n    group: one\n    match: {x: t}\n    if: [x.a < 3]\n    then:\n      - set: {x.a: \"x.a + "
      "1\"}\n"
      "  - name: join\n    group: two\n    match: {x: t, y: t}\n    if: [x.a < y.a]\n    then:\n      - set: {x.a: "
      "y.a}\n");
  bench.engine.set_tracing(true);
  const kbc::FactId f = bench.add("t", {{"a", 0}});
  bench.add("t", {{"a", 5}});
  bench.run_notes();
  // The direct group runs x.a up to 3, then the join lifts it to 5: what the agenda does too.
  CHECK(bench.get(f, "a") == 5);
  CHECK(bench.fired("single") == 3);
  CHECK(bench.fired("join") == 1);
}

// A join in a later group that only a parameter change makes true, when the fact it joins changed
// earlier in the same settle.
TEST_CASE("a join that a parameter change makes true is found though its fact changed too", "[engine][direct]") {
  const std::string two_firings = R"yaml(
kbc: 1
name: late_join
templates:
  t: {a: 0, b: 0}
  u: {v: 0}
parameters:
  P: {default: 0}
functions:
  note: {args: 1}
groups: [d, j]
rules:
  - name: r1
    group: d
    salience: 10
    match: {x: t}
    if: [x.a < 1]
    then:
      - set: {x.a: 1}
  - name: r2
    group: d
    match: {x: u}
    if: [x.v < 1]
    then:
      - set: {P: 1}
  - name: join
    group: j
    match: {x: t, y: u}
    if: [x.b + y.v < P]
    then:
      - call: note(P)
)yaml";
  std::string one_firing = two_firings;  // r1 changes its fact and P in one firing
  one_firing.replace(one_firing.find("      - set: {x.a: 1}"), 21, "      - set: {x.a: 1, P: 1}");
  for (int one = 0; one < 2; ++one)
    for (bool direct : {false, true}) {
      const std::string& text = one ? one_firing : two_firings;
      INFO((direct ? "direct groups, " : "agenda, ") << (one ? "one firing" : "two firings"));
      engine_test::Bench bench(text, Pair::options(direct, kbc::EngineOptions{}.max_firings_per_run));
      bench.add("t");
      bench.add("u");
      CHECK(bench.run_notes() == std::vector<std::vector<double>>{{1}});
    }
}

// A host function that writes another fact, retracts one or asserts one while a direct group fires:
// the group re-matches everything then, as the agenda does after every firing.
TEST_CASE("a host function that changes other facts during a direct group's firing is matched as the agenda would",
          "[engine][direct]") {
  const std::string text = R"yaml(
kbc: 1
name: meddling_host
templates:
  t: {id: 0, a: 0}
functions:
  poke: {args: 2}
groups: [d]
rules:
  - name: step
    group: d
    salience: 5
    match: {x: t}
    if: [x.a < 3]
    then:
      - set: {x.a: "x.a + 1"}
      - call: poke(x.id, x.a)
  - name: low
    group: d
    match: {x: t}
    if: [x.a >= 3]
    then:
      - call: poke(-1, x.id)
)yaml";
  for (int mode = 0; mode < 3; ++mode) {  // 0: write another fact, 1: retract one, 2: assert one
    std::vector<std::string> runs[2];
    for (bool direct : {false, true}) {
      engine_test::Bench bench(text, Pair::options(direct, kbc::EngineOptions{}.max_firings_per_run));
      bench.engine.set_tracing(true);
      std::vector<kbc::FactId> facts;
      for (int i = 0; i < 3; ++i) facts.push_back(bench.add("t", {{"id", static_cast<double>(i)}}));
      kbc::Engine& e = bench.engine;
      const int a = bench.slot_of(facts[0], "a"), t = bench.tpl("t");
      bench.engine.bind_function("poke", [&, mode](const double* args, int) {
        if (args[0] < 0) return 0.0;
        const kbc::FactId other = facts[(static_cast<int>(args[0]) + 1) % 3];
        if (mode == 0 && e.memory().alive(other)) e.set_slot(other, a, e.slot(other, a) - 1);
        if (mode == 1 && args[1] == 2) e.retract(other);
        if (mode == 2 && args[1] == 1 && e.memory().facts_of(t).size() < 5) e.assert_fact(t);
        return 0.0;
      });
      const kbc::RunResult r = e.run();
      runs[direct].push_back(firings(e) + "status " + kbc::to_string(r.status));
      for (kbc::FactId f = 0; f < e.memory().capacity(); ++f)
        if (e.memory().alive(f)) runs[direct].push_back(std::to_string(f) + ": " + std::to_string(e.slot(f, a)));
    }
    INFO("mode " << mode);
    CHECK(runs[1] == runs[0]);
    CHECK(std::count(runs[0][0].begin(), runs[0][0].end(), '@') >= 4);  // it fired, the host meddling
  }
}

TEST_CASE("activations kept for the next direct group meet a parameter change as the agenda's would",
          "[engine][direct]") {
  // `mark` makes `later` hold on the fact while the first group runs, so the engine keeps that
  // activation for the second group (a one-word direct group); `shut` then changes P, under which
  // `later` no longer holds, and halts before the second group: the agenda must not keep it.
  Pair pair(R"yaml(
kbc: 1
name: deferred
templates:
  t: {x: 0}
parameters:
  P: {default: 0}
groups: [first, second]
rules:
  - name: mark
    group: first
    salience: 10
    match: {f: t}
    if: [f.x == 0]
    then: [set: {f.x: 1}]
  - name: shut
    group: first
    match: {f: t}
    if: [f.x == 1, P == 0]
    then: [set: {P: 1}, halt]
  - name: pairs
    group: first
    doc: two patterns, so that the first group runs on the agenda
    match: {f: t, g: t}
    if: [f.x < 0]
    then: [set: {f.x: 0}]
  - name: later
    group: second
    match: {f: t}
    if: [f.x > P]
    then: [set: {f.x: 3}]
)yaml",
            50);
  for (auto* b : {&pair.agenda, &pair.direct}) b->add("t");
  for (int run = 0; run < 3; ++run) {
    INFO("run " << run);
    const kbc::RunResult a = pair.agenda.engine.run(), d = pair.direct.engine.run();
    REQUIRE(d.status == a.status);
    REQUIRE(firings(pair.direct.engine) == firings(pair.agenda.engine));
    REQUIRE(agenda_of(pair.direct.engine) == agenda_of(pair.agenda.engine));
    if (run == 0) {
      CHECK(a.status == kbc::RunStatus::halted);
      CHECK(pair.agenda.engine.agenda().items().empty());  // `later` held before P changed, not after
    }
    for (auto* b : {&pair.agenda, &pair.direct}) b->set_param("P", run == 0 ? 0.5 : 0);  // `later` holds again
  }
  CHECK(pair.agenda.fired("later") == 2);  // run 1: on x = 1, then on x = 3 (its firing changed the fact)
  CHECK(pair.direct.fired("later") == 2);
}

namespace {

// Runs `text` with direct groups off and on; the host function pr(v) proves the goal `ok` on the fact
// `on(bench)` gives when v >= 0, from inside the firing. Returns per engine the firings and status of each
// run and the agenda after the first.
struct ProofMidFiring {
  std::string firings[2];
  std::vector<std::tuple<int, kbc::FactId, kbc::FactId>> agenda[2];
};
template <class Setup>
ProofMidFiring prove_mid_firing(const std::string& text, Setup setup, int runs) {
  ProofMidFiring out;
  for (const bool direct : {false, true}) {
    engine_test::Bench b(text, Pair::options(direct, 50));
    b.engine.set_tracing(true);
    const kbc::FactId target = setup(b);
    b.engine.bind_function("pr", [&b, target](const double* args, int) {
      if (args[0] >= 0) b.engine.prove(0, &target, 1);
      return 0.0;
    });
    for (int run = 0; run < runs; ++run) {
      const kbc::RunResult r = b.engine.run();
      out.firings[direct] += firings(b.engine) + kbc::to_string(r.status) + " | ";
      if (run == 0) out.agenda[direct] = agenda_of(b.engine);
    }
  }
  return out;
}

}  // namespace

// Found by a review: a host function that proves a goal settles in the middle of a direct group's firing.
TEST_CASE("a host function that proves a goal during a direct group's firing leaves what the agenda would",
          "[engine][direct]") {
  const std::string head =
      "kbc: 1\nname: proof\ntemplates:\n  t: {x: 0, y: 0}\nfunctions:\n  pr: {args: 1}\n"
      "goals:\n  ok: {args: [t]}\ngroups: [d]\nrules:\n";
  const std::string quiet_goal = "  - name: yes\n    concludes: ok\n    match: {n: t}\n    then: [call: pr(-1)]\n";
  const auto one_fact = [](engine_test::Bench& b) { return b.add("t"); };
  SECTION("the fact's activations, which the group took from those kept for it, are the agenda's after the proof") {
    const auto out = prove_mid_firing(head + quiet_goal + R"yaml(
  - name: step
    group: d
    salience: 5
    match: {f: t}
    if: [f.x < 1]
    then: [set: {f.y: 1}, call: pr(1)]
  - name: other
    group: d
    match: {f: t}
    if: [f.x < 1]
    then: [call: pr(-1)]
)yaml",
                                      one_fact, 2);
    CHECK(out.firings[1] == out.firings[0]);
    CHECK(out.agenda[1] == out.agenda[0]);
  }
  SECTION("the outcomes of conditions on a slot written before the proof are not kept") {
    const auto out = prove_mid_firing(head + quiet_goal + R"yaml(
  - name: step
    group: d
    salience: 5
    match: {f: t}
    if: [f.x < 2]
    then: [set: {f.x: "f.x + 1"}, call: pr(f.x)]
  - name: low
    group: d
    match: {f: t}
    if: [f.x >= 2]
    then: [call: pr(-1)]
)yaml",
                                      one_fact, 2);
    CHECK(out.firings[1] == out.firings[0]);
    CHECK(out.agenda[1] == out.agenda[0]);
  }
  SECTION("a goal rule that writes another fact of the group is matched before that fact fires") {
    const auto out = prove_mid_firing(
        head + R"yaml(
  - name: yes
    concludes: ok
    match: {n: t}
    then: [set: {n.x: 5}]
  - name: step
    group: d
    match: {f: t}
    if: [f.x < 1]
    then: [set: {f.y: 1}, call: pr(f.y)]
)yaml",
        [](engine_test::Bench& b) {
          const kbc::FactId h = b.add("t");
          b.add("t");
          return h;
        },
        1);
    CHECK(out.firings[1] == out.firings[0]);
  }
}
