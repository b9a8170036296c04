// Conflict resolution (salience, recency, rule order, fact ids), refraction, the firing cap,
// groups and halt. Firing order is observed through a `note(...)` host call in each rule.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "engine_fixtures.hpp"

using engine_test::Bench;
using Notes = std::vector<std::vector<double>>;

TEST_CASE("the activation with the higher salience fires first, whatever the file order", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: salience
templates:
  item: {id: 0}
functions:
  note: {args: 1}
rules:
  - name: low
    salience: -5
    match: {n: item}
    then:
      - call: note(1)
  - name: plain
    match: {n: item}
    then:
      - call: note(2)
  - name: high
    salience: 7
    match: {n: item}
    then:
      - call: note(3)
)yaml");
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{3}, {2}, {1}});
}

TEST_CASE("at equal salience the instantiation on the more recently asserted fact fires first", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: recency
templates:
  item: {id: 0}
functions:
  note: {args: 1}
rules:
  - name: each
    match: {n: item}
    then:
      - call: note(n.id)
)yaml");
  bench.add("item", {{"id", 1}});
  bench.add("item", {{"id", 2}});
  bench.add("item", {{"id", 3}});
  CHECK(bench.run_notes() == Notes{{3}, {2}, {1}});
}

TEST_CASE("recency beats file order: a later rule on a newer fact fires before an earlier rule", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: recency_over_order
templates:
  item: {id: 0, kind: 0}
functions:
  note: {args: 2}
rules:
  - name: first
    match: {n: item}
    if: n.kind == 1
    then:
      - call: note(1, n.id)
  - name: second
    match: {n: item}
    if: n.kind == 2
    then:
      - call: note(2, n.id)
)yaml");
  const auto a = bench.add("item", {{"id", 10}, {"kind", 1}});
  const auto b = bench.add("item", {{"id", 20}, {"kind", 2}});
  CHECK(bench.run_notes() == Notes{{2, 20}, {1, 10}});

  SECTION("a host slot change makes a fact the most recent") {
    bench.set(b, "id", 21);
    bench.set(a, "id", 11);
    CHECK(bench.run_notes() == Notes{{1, 11}, {2, 21}});
  }
  SECTION("the last change counts, even for a fact first changed earlier in the same batch") {
    bench.set(a, "id", 11);
    bench.set(b, "id", 21);
    bench.set(a, "id", 12);  // a is now changed more recently than b
    CHECK(bench.run_notes() == Notes{{1, 12}, {2, 21}});
  }
}

TEST_CASE("at equal salience and recency the rule earlier in the file fires first", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: file_order
templates:
  item: {id: 0}
functions:
  note: {args: 1}
rules:
  - name: zeta
    match: {n: item}
    then:
      - call: note(1)
  - name: alpha
    match: {n: item}
    then:
      - call: note(2)
  - name: mid
    match: {n: item}
    then:
      - call: note(3)
)yaml");
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{1}, {2}, {3}});
}

TEST_CASE("instantiations of one rule on the same facts in another order fire by fact id", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: fact_ids
templates:
  item: {id: 0}
functions:
  note: {args: 2}
rules:
  - name: pair
    match: {a: item, b: item}
    then:
      - call: note(a.id, b.id)
)yaml");
  const auto one = bench.add("item", {{"id", 1}});
  const auto two = bench.add("item", {{"id", 2}});
  REQUIRE(one < two);
  CHECK(bench.run_notes() == Notes{{1, 2}, {2, 1}});
}

TEST_CASE("a fired instantiation does not fire again until one of its facts changes", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: refraction
templates:
  item: {id: 0, x: 0}
  other: {v: 0}
functions:
  note: {args: 1}
rules:
  - name: first
    salience: 1
    match: {n: item}
    then:
      - call: note(1)
  - name: second
    match: {n: item, o: other}
    then:
      - call: note(2)
)yaml");
  const auto item = bench.add("item");
  const auto other = bench.add("other");
  CHECK(bench.run_notes() == Notes{{1}, {2}});
  CHECK(bench.run_notes().empty());
  CHECK(bench.run_notes().empty());
  bench.set(other, "v", 1);  // only the join's instantiation contains `other`
  CHECK(bench.run_notes() == Notes{{2}});
  bench.set(item, "x", 1);
  CHECK(bench.run_notes() == Notes{{1}, {2}});
  CHECK(bench.fired("first") == 2);
  CHECK(bench.fired("second") == 3);
}

TEST_CASE("a self-retriggering rule stops at exactly max_firings_per_run with status firing_cap", "[engine][agenda]") {
  kbc::EngineOptions options;
  options.max_firings_per_run = 25;
  Bench bench(R"yaml(
kbc: 1
name: runaway
templates:
  item: {x: 0}
rules:
  - name: bump
    match: {n: item}
    then:
      - set: {n.x: n.x + 1}
)yaml",
              options);
  const auto item = bench.add("item");
  auto result = bench.engine.run();
  CHECK(result.status == kbc::RunStatus::firing_cap);
  CHECK(result.firings == 25);
  CHECK(bench.get(item, "x") == 25);
  CHECK(bench.fired("bump") == 25);
  bench.engine.set_max_firings_per_run(7);  // the pending activation carries over to the next run
  result = bench.engine.run();
  CHECK(result.status == kbc::RunStatus::firing_cap);
  CHECK(result.firings == 7);
  CHECK(bench.get(item, "x") == 32);
}

TEST_CASE("a run that needs exactly max_firings_per_run firings finishes", "[engine][agenda]") {
  kbc::EngineOptions options;
  options.max_firings_per_run = 5;
  Bench bench(R"yaml(
kbc: 1
name: exact
templates:
  item: {x: 0}
groups: [count, after]
rules:
  - name: bump
    group: count
    match: {n: item}
    if: n.x < 5
    then:
      - set: {n.x: n.x + 1}
)yaml",
              options);
  const auto item = bench.add("item");
  const auto result = bench.engine.run();
  CHECK(bench.get(item, "x") == 5);
  CHECK(result.firings == 5);
  CHECK(result.status == kbc::RunStatus::finished);
}

TEST_CASE("the cap counts firings across groups", "[engine][agenda]") {
  kbc::EngineOptions options;
  options.max_firings_per_run = 3;
  Bench bench(R"yaml(
kbc: 1
name: cap_groups
templates:
  item: {id: 0}
functions:
  note: {args: 1}
groups: [one, two]
rules:
  - name: a
    group: one
    match: {n: item}
    then:
      - call: note(1)
  - name: b
    group: two
    match: {n: item}
    then:
      - call: note(2)
)yaml",
              options);
  bench.add("item", {{"id", 1}});
  bench.add("item", {{"id", 2}});
  CHECK(bench.run_notes() == Notes{{1}, {1}, {2}});
  CHECK(bench.last.status == kbc::RunStatus::firing_cap);
  CHECK(bench.run_notes() == Notes{{2}});
  CHECK(bench.last.status == kbc::RunStatus::finished);
}

namespace {
const char* const two_groups = R"yaml(
kbc: 1
name: groups
templates:
  item: {x: 0, flag: 0}
functions:
  note: {args: 2}
groups: [early, late]
rules:
  - name: shout
    group: late
    salience: 100
    match: {n: item}
    if: n.flag == 0
    then:
      - set: {n.flag: 1}
      - call: note(2, n.x)
  - name: count
    group: early
    match: {n: item}
    if: n.x < 3
    then:
      - set: {n.x: n.x + 1}
      - call: note(1, n.x)
  - name: react
    group: early
    match: {n: item}
    if: n.flag == 1
    then:
      - call: note(3, n.x)
)yaml";
}  // namespace

TEST_CASE("groups run in declared order: a later group's rule waits until the earlier group is exhausted",
          "[engine][agenda]") {
  Bench bench(two_groups);
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{1, 1}, {1, 2}, {1, 3}, {2, 3}});
}

TEST_CASE("an activation of an earlier group created while a later group runs waits for the next run",
          "[engine][agenda]") {
  Bench bench(two_groups);
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{1, 1}, {1, 2}, {1, 3}, {2, 3}});
  CHECK(bench.fired("react") == 0);
  REQUIRE(bench.engine.agenda().items().size() == 1);
  CHECK(bench.engine.agenda().items()[0].rule == bench.rule("react"));
  CHECK(bench.run_notes() == Notes{{3, 3}});
  CHECK(bench.last.status == kbc::RunStatus::finished);
}

TEST_CASE("halt ends the run with status halted; what is left waits for the next run", "[engine][agenda]") {
  Bench bench(R"yaml(
kbc: 1
name: halting
templates:
  item: {done: 0}
functions:
  note: {args: 1}
groups: [first, second]
rules:
  - name: stop
    group: first
    salience: 10
    match: {n: item}
    if: n.done == 0
    then:
      - call: note(1)
      - halt
  - name: rest
    group: first
    match: {n: item}
    then:
      - call: note(2)
  - name: later
    group: second
    match: {n: item}
    then:
      - call: note(3)
)yaml");
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{1}});
  CHECK(bench.last.status == kbc::RunStatus::halted);
  CHECK(bench.last.firings == 1);
  CHECK(bench.run_notes() == Notes{{2}, {3}});
  CHECK(bench.last.status == kbc::RunStatus::finished);
}

// A rule's `set` values run as one program per run of slot writes (engine_plan.cpp's plan_programs): each value
// sees the writes before it, a write of an equal value (-0 for 0, the same NaN) changes nothing, so refraction
// holds, and a parameter write between writes splits the run without changing what it computes.
TEST_CASE("set values see the writes before them and an equal value is no change, direct or through the agenda",
          "[engine][agenda]") {
  for (const bool direct : {true, false}) {
    INFO("direct groups " << direct);
    kbc::EngineOptions options;
    options.direct_groups = direct;
    options.max_firings_per_run = 50;
    Bench bench(R"yaml(
kbc: 1
name: set_runs
templates:
  item: {key: 0, x: 0, y: 0, z: 5, w: 0, v: 0, n: 0}
  other: {key: 0}
parameters:
  p: {default: 1}
functions:
  note: {args: 4}
groups: [main, after]
rules:
  - name: chain
    group: main
    match: {i: item}
    if: i.n == 0
    then:
      - set: {i.x: i.x + 1, i.y: i.x * 10, i.z: "i.y > 5 ? -i.n : 1", i.w: sqrt(-1), p: i.y + p, i.v: p, i.key: i.y, i.n: 1}
      - call: note(i.x, i.y, p, i.key)
  - name: same
    group: main
    match: {i: item}
    if: i.n == 1
    then:
      - set: {i.z: 0, i.w: sqrt(-1), i.x: i.x}
      - call: note(i.z, i.x, 0, 0)
  - name: joined
    group: after
    match: {i: item, o: other}
    if: i.key == o.key
    then:
      - call: note(-1, i.key, 0, 0)
)yaml",
                options);
    const kbc::FactId item = bench.add("item");
    bench.add("other", {{"key", 10}});
    CHECK(bench.run_notes() == Notes{{1, 10, 11, 10}, {0, 1, 0, 0}, {-1, 10, 0, 0}});
    CHECK(bench.last.status == kbc::RunStatus::finished);
    CHECK(bench.last.firings == 3);  // `same` once: its writes change nothing
    CHECK(std::signbit(bench.get(item, "z")));
    CHECK(std::isnan(bench.get(item, "w")));
    CHECK(bench.get(item, "v") == 11);  // the parameter as written just before
  }
}
