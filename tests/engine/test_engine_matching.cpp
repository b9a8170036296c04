// Matching: which instantiations (tuples of distinct facts for which every condition holds) the
// engine keeps, and how host changes to facts and parameters change them.
#include <algorithm>
#include <catch2/catch.hpp>
#include <vector>

#include "engine_fixtures.hpp"

using engine_test::Bench;
using Notes = std::vector<std::vector<double>>;

namespace {
Notes sorted(Notes notes) {
  std::sort(notes.begin(), notes.end());
  return notes;
}

const char* const single_pattern = R"yaml(
kbc: 1
name: single
templates:
  item: {id: 0, x: 0, y: 0}
parameters:
  limit: {default: 3}
functions:
  note: {args: 1}
rules:
  - name: big
    match: {n: item}
    if: [n.x > limit, n.id != 99]
    then:
      - call: note(n.id)
)yaml";

const char* const join = R"yaml(
kbc: 1
name: join
templates:
  sample: {id: 0, axis: 0}
  node: {id: 0, axis: 0}
functions:
  note: {args: 2}
rules:
  - name: pair
    match: {s: sample, n: node}
    if: n.axis == s.axis
    then:
      - call: note(s.id, n.id)
)yaml";
}  // namespace

TEST_CASE("a single-pattern rule fires once on each fact for which all its conditions hold", "[engine][matching]") {
  Bench bench(single_pattern);
  bench.add("item", {{"id", 1}, {"x", 5}});
  bench.add("item", {{"id", 2}, {"x", 3}});   // x > limit fails (3 > 3)
  bench.add("item", {{"id", 99}, {"x", 9}});  // the second condition fails
  bench.add("item", {{"id", 4}, {"x", 4}});
  CHECK(sorted(bench.run_notes()) == Notes{{1}, {4}});
  CHECK(bench.last.status == kbc::RunStatus::finished);
  CHECK(bench.last.firings == 2);
}

TEST_CASE("a host function bound as a plain function (HostCall) is called as a HostFunction is", "[engine][host]") {
  Bench bench(single_pattern);
  std::vector<double> seen;
  auto record = [](void* context, const double* args, int count) {
    static_cast<std::vector<double>*>(context)->insert(static_cast<std::vector<double>*>(context)->end(), args,
                                                       args + count);
    return 0.0;
  };
  std::string why;
  CHECK_FALSE(bench.engine.bind_function("note", kbc::HostCall{}, &why));  // nothing to call: refused
  CHECK(why == "function 'note' bound to nothing");
  CHECK_FALSE(bench.engine.bind_function("nope", kbc::HostCall{record, &seen}, &why));
  CHECK(why == "the rule base declares no function 'nope'");
  REQUIRE(bench.engine.bind_function("note", kbc::HostCall{record, &seen}));  // in place of the fixture's
  bench.add("item", {{"id", 7}, {"x", 5}});
  bench.add("item", {{"id", 8}, {"x", 1}});
  CHECK(bench.run_notes().empty());  // the HostFunction the fixture bound is no longer called
  CHECK(seen == std::vector<double>{7});
}

TEST_CASE("a two-pattern join creates exactly the tuples whose conditions hold", "[engine][matching]") {
  Bench bench(join);
  bench.add("sample", {{"id", 1}, {"axis", 0}});
  bench.add("sample", {{"id", 2}, {"axis", 1}});
  bench.add("sample", {{"id", 3}, {"axis", 1}});
  bench.add("node", {{"id", 11}, {"axis", 0}});
  bench.add("node", {{"id", 12}, {"axis", 1}});
  const auto lonely = bench.add("node", {{"id", 13}, {"axis", 2}});
  CHECK(sorted(bench.run_notes()) == Notes{{1, 11}, {2, 12}, {3, 12}});

  SECTION("a changed fact is joined again with every partner, and only its tuples fire") {
    bench.set(lonely, "axis", 1);
    CHECK(sorted(bench.run_notes()) == Notes{{2, 13}, {3, 13}});
  }
  SECTION("a new fact joins the existing ones") {
    bench.add("sample", {{"id", 4}, {"axis", 0}});
    CHECK(sorted(bench.run_notes()) == Notes{{4, 11}});
  }
}

TEST_CASE("facts in a tuple are distinct: a rule matching two facts of one template never binds one fact twice",
          "[engine][matching]") {
  Bench bench(R"yaml(
kbc: 1
name: distinct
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
  bench.add("item", {{"id", 1}});
  CHECK(bench.run_notes().empty());
  bench.add("item", {{"id", 2}});
  CHECK(sorted(bench.run_notes()) == Notes{{1, 2}, {2, 1}});
  bench.add("item", {{"id", 3}});
  CHECK(sorted(bench.run_notes()) == Notes{{1, 3}, {2, 3}, {3, 1}, {3, 2}});
}

TEST_CASE("host changes are matched at the next run, not before", "[engine][matching]") {
  Bench bench(single_pattern);
  const auto item = bench.add("item", {{"id", 1}, {"x", 5}});
  CHECK(bench.engine.agenda().items().empty());
  CHECK(bench.fired("big") == 0);
  CHECK(bench.run_notes() == Notes{{1}});

  SECTION("a slot change that makes the conditions hold again fires the rule again") {
    bench.set(item, "x", 1);
    CHECK(bench.run_notes().empty());
    bench.set(item, "x", 6);
    CHECK(bench.engine.agenda().items().empty());
    CHECK(bench.run_notes() == Notes{{1}});
  }
  SECTION("a retracted fact no longer matches") {
    bench.set(item, "x", 7);
    bench.engine.retract(item);
    CHECK(bench.run_notes().empty());
    CHECK_FALSE(bench.engine.memory().alive(item));
  }
  SECTION("a retraction removes a pending instantiation") {
    bench.set(item, "x", 7);
    bench.engine.set_max_firings_per_run(0);  // match, fire nothing
    bench.engine.run();
    REQUIRE(bench.engine.agenda().items().size() == 1);
    bench.engine.retract(item);
    CHECK(bench.engine.agenda().items().empty());
    bench.engine.set_max_firings_per_run(1000);
    CHECK(bench.run_notes().empty());
  }
  SECTION("a fact asserted after a retraction is a new fact and matches") {
    bench.engine.retract(item);
    bench.add("item", {{"id", 2}, {"x", 5}});
    CHECK(bench.run_notes() == Notes{{2}});
  }
}

TEST_CASE("a slot write that does not change the value does not re-activate a rule", "[engine][matching]") {
  Bench bench(single_pattern);
  const auto item = bench.add("item", {{"id", 1}, {"x", 5}});
  CHECK(bench.run_notes() == Notes{{1}});
  bench.set(item, "x", 5);
  bench.set(item, "y", 0);
  CHECK(bench.run_notes().empty());
  bench.set(item, "y", 1);  // a real change to a slot the conditions do not read still counts
  CHECK(bench.run_notes() == Notes{{1}});
}

TEST_CASE("an action that writes a slot's current value does not re-activate any rule", "[engine][matching]") {
  Bench bench(R"yaml(
kbc: 1
name: same_value
templates:
  item: {x: 5, y: 0}
functions:
  note: {args: 1}
rules:
  - name: rewrite
    salience: 1
    match: {n: item}
    then:
      - set: {n.x: 5, n.y: n.y}
      - call: note(1)
  - name: watch
    match: {n: item}
    then:
      - call: note(2)
)yaml");
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{1}, {2}});
  CHECK(bench.last.status == kbc::RunStatus::finished);
  CHECK(bench.run_notes().empty());
}

TEST_CASE("actions apply in order, each seeing the previous, and an asserted fact is matched in the same run",
          "[engine][matching]") {
  Bench bench(R"yaml(
kbc: 1
name: chain
templates:
  item: {x: 2, y: 0, z: 0}
  echo: {value: 0}
functions:
  note: {args: 1}
rules:
  - name: compute
    match: {n: item}
    if: n.z == 0
    then:
      - set: {n.x: n.x * 10, n.y: n.x + 1}
      - set: {n.z: n.y * 2}
      - assert: {echo: {value: n.z + 1}}
  - name: hear
    match: {e: echo}
    then:
      - call: note(e.value)
)yaml");
  const auto item = bench.add("item");
  CHECK(bench.run_notes() == Notes{{43}});
  CHECK(bench.get(item, "x") == 20);
  CHECK(bench.get(item, "y") == 21);
  CHECK(bench.get(item, "z") == 42);
}

TEST_CASE("a parameter change makes a rule that reads it start or stop matching", "[engine][matching]") {
  Bench bench(single_pattern);
  const auto item = bench.add("item", {{"id", 1}, {"x", 5}});
  bench.set_param("limit", 10);
  CHECK(bench.run_notes().empty());

  SECTION("start: the condition now holds, so the unchanged fact's instantiation fires once") {
    bench.set_param("limit", 4);
    CHECK(bench.run_notes() == Notes{{1}});
    bench.set_param("limit", 2);  // it held and still holds: no new firing
    CHECK(bench.run_notes().empty());
  }
  SECTION("stop: a pending instantiation whose condition no longer holds is dropped") {
    bench.set_param("limit", 4);
    bench.engine.set_max_firings_per_run(0);
    bench.engine.run();
    REQUIRE(bench.engine.agenda().items().size() == 1);
    bench.engine.set_max_firings_per_run(1000);
    bench.set_param("limit", 8);
    CHECK(bench.run_notes().empty());
    CHECK(bench.engine.agenda().items().empty());
  }
  SECTION("stop then start again: the instantiation is eligible again") {
    bench.set_param("limit", 4);
    CHECK(bench.run_notes() == Notes{{1}});
    bench.set_param("limit", 8);
    CHECK(bench.run_notes().empty());
    bench.set_param("limit", 4);
    CHECK(bench.run_notes() == Notes{{1}});
  }
  SECTION("a fact changed together with the parameter is matched against the new value") {
    bench.set(item, "x", 7);
    bench.set_param("limit", 6);
    CHECK(bench.run_notes() == Notes{{1}});
  }
}

TEST_CASE("a parameter written by an action is seen by the rules matched after it", "[engine][matching]") {
  Bench bench(R"yaml(
kbc: 1
name: parameter_action
templates:
  item: {x: 5}
parameters:
  limit: {default: 10, range: "[0, 100]"}
functions:
  note: {args: 1}
groups: [tune, use]
rules:
  - name: lower
    group: tune
    match: {n: item}
    then:
      - set: {limit: 1}
      - set: {limit: 200}
  - name: over
    group: use
    match: {n: item}
    if: n.x > limit
    then:
      - call: note(limit)
)yaml");
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{1}});  // 200 is outside the range and is not written
  CHECK(bench.engine.parameter(bench.param("limit")) == 1);
  CHECK(bench.engine.rejected_parameter_writes() == 1);
}

TEST_CASE("a rule that does not read a parameter is not re-activated when it changes", "[engine][matching]") {
  Bench bench(R"yaml(
kbc: 1
name: unrelated
templates:
  item: {x: 5}
parameters:
  limit: {default: 3}
functions:
  note: {args: 1}
rules:
  - name: any
    match: {n: item}
    then:
      - call: note(limit)
)yaml");
  bench.add("item");
  CHECK(bench.run_notes() == Notes{{3}});
  bench.set_param("limit", 4);
  CHECK(bench.run_notes().empty());
}

TEST_CASE("a host write to a retracted fact is ignored: nothing matches a fact that is gone", "[engine][matching]") {
  Bench bench(R"yaml(
kbc: 1
name: gone
templates:
  item: {x: 0}
functions:
  note: {args: 1}
rules:
  - name: big
    match: {n: item}
    if: [n.x > 1]
    then:
      - call: note(n.x)
)yaml");
  const kbc::FactId kept = bench.add("item");
  const kbc::FactId gone = bench.add("item");
  bench.engine.retract(gone);
  bench.set(gone, "x", 5);  // a host bug; before the guard the dead fact matched and `big` fired on it
  bench.set(kept, "x", 2);
  CHECK(bench.run_notes() == Notes{{2}});
}
