// The firing trace: one record per firing, in order, with the matched facts and their slot values
// before and after the actions; nothing when tracing is off; per-rule firing counters.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "engine_fixtures.hpp"

using engine_test::Bench;
using engine_test::traced_rules;

namespace {
const char* const traced = R"yaml(
kbc: 1
name: traced
templates:
  sample: {axis: 0, target: 0}
  node: {axis: 0, x: 2, y: 0}
rules:
  - name: scale
    salience: 5
    match: {s: sample, n: node}
    if: [n.axis == s.axis, n.y == 0]
    then:
      - set: {n.x: n.x * 10, n.y: n.x + s.target}
  - name: mark
    match: {n: node}
    if: n.y > 0
    then:
      - set: {n.y: -1}
)yaml";

// Slot `slot` of the `position`-th fact of `firing`, before (after = false) or after its actions.
double traced_value(const Bench& bench, const kbc::Firing& firing, int position, int slot, bool after) {
  std::size_t at = firing.values;
  for (int i = 0; i < position; ++i)
    at += 2 * static_cast<std::size_t>(bench.engine.memory().slot_count(firing.facts[i]));
  const int n = bench.engine.memory().slot_count(firing.facts[position]);
  return bench.engine.trace().values().at(at + (after ? n : 0) + slot);
}
}  // namespace

TEST_CASE("with tracing on, each firing is recorded in order with the rule and the matched facts", "[engine][trace]") {
  Bench bench(traced);
  bench.engine.set_tracing(true);
  const auto sample = bench.add("sample", {{"target", 3}});
  const auto node = bench.add("node");
  const auto result = bench.engine.run();
  REQUIRE(result.firings == 2);
  const auto& firings = bench.engine.trace().firings();
  REQUIRE(firings.size() == 2);
  CHECK(firings[0].rule == bench.rule("scale"));
  CHECK(firings[0].fact_count == 2);
  CHECK(firings[0].facts[0] == sample);  // in the order of the rule's patterns
  CHECK(firings[0].facts[1] == node);
  CHECK(firings[1].rule == bench.rule("mark"));
  CHECK(firings[1].fact_count == 1);
  CHECK(firings[1].facts[0] == node);
  CHECK(bench.engine.trace().dropped() == 0);
}

TEST_CASE("a trace record holds each matched fact's slots before and after the rule's actions", "[engine][trace]") {
  Bench bench(traced);
  bench.engine.set_tracing(true);
  bench.add("sample", {{"target", 3}});
  bench.add("node");
  bench.engine.run();
  const auto& firings = bench.engine.trace().firings();
  REQUIRE(firings.size() == 2);
  const int axis = 0, target = 1, x = 1, y = 2;
  // scale: sample unchanged; node x 2 -> 20, y 0 -> x + target with the new x = 23
  CHECK(traced_value(bench, firings[0], 0, target, false) == 3);
  CHECK(traced_value(bench, firings[0], 0, target, true) == 3);
  CHECK(traced_value(bench, firings[0], 0, axis, true) == 0);
  CHECK(traced_value(bench, firings[0], 1, x, false) == 2);
  CHECK(traced_value(bench, firings[0], 1, y, false) == 0);
  CHECK(traced_value(bench, firings[0], 1, x, true) == 20);
  CHECK(traced_value(bench, firings[0], 1, y, true) == 23);
  // mark: y 23 -> -1
  CHECK(traced_value(bench, firings[1], 0, y, false) == 23);
  CHECK(traced_value(bench, firings[1], 0, y, true) == -1);
  CHECK(traced_value(bench, firings[1], 0, x, true) == 20);
  CHECK(bench.engine.trace().values().size() == 2 * (2 + 3) + 2 * 3);
}

TEST_CASE("with tracing off nothing is recorded", "[engine][trace]") {
  Bench bench(traced);
  CHECK_FALSE(bench.engine.trace().enabled());
  const auto node = bench.add("node");
  bench.add("sample", {{"target", 3}});
  CHECK(bench.engine.run().firings == 2);
  CHECK(bench.engine.trace().firings().empty());
  CHECK(bench.engine.trace().values().empty());

  bench.engine.set_tracing(true);
  bench.set(node, "y", 0);
  REQUIRE(bench.engine.run().firings == 2);
  REQUIRE(bench.engine.trace().firings().size() == 2);
  bench.engine.set_tracing(false);
  CHECK(bench.engine.trace().firings().empty());
  bench.set(node, "y", 0);
  CHECK(bench.engine.run().firings == 2);
  CHECK(bench.engine.trace().firings().empty());
}

TEST_CASE("the trace holds the firings of the last run only", "[engine][trace]") {
  Bench bench(traced);
  bench.engine.set_tracing(true);
  const auto node = bench.add("node");
  bench.add("sample", {{"target", 3}});
  bench.engine.run();
  CHECK(traced_rules(bench) == std::vector<std::string>{"scale", "mark"});
  bench.engine.run();
  CHECK(traced_rules(bench).empty());
  bench.set(node, "y", 5);
  bench.engine.run();
  CHECK(traced_rules(bench) == std::vector<std::string>{"mark"});
}

TEST_CASE("firings beyond the trace capacity are counted as dropped, not recorded", "[engine][trace]") {
  kbc::EngineOptions options;
  options.trace_capacity = 2;
  Bench bench(R"yaml(
kbc: 1
name: many
templates:
  item: {id: 0}
rules:
  - name: each
    match: {n: item}
    then:
      - set: {n.id: n.id}
)yaml",
              options);
  bench.engine.set_tracing(true);
  for (int i = 0; i < 5; ++i) bench.add("item", {{"id", i}});
  CHECK(bench.engine.run().firings == 5);
  const auto& firings = bench.engine.trace().firings();
  REQUIRE(firings.size() == 2);
  CHECK(bench.engine.trace().dropped() == 3);
  CHECK(traced_value(bench, firings[0], 0, 0, true) == 4);  // the newest fact fired first
  CHECK(traced_value(bench, firings[1], 0, 0, true) == 3);
}

TEST_CASE("per-rule firing counters add up every firing over all runs, traced or not", "[engine][trace]") {
  Bench bench(traced);
  const auto node = bench.add("node");
  bench.add("sample", {{"target", 3}});
  CHECK(bench.fired("scale") == 0);
  bench.engine.run();
  CHECK(bench.fired("scale") == 1);
  CHECK(bench.fired("mark") == 1);
  bench.set(node, "y", 7);  // only mark's condition holds
  bench.engine.set_tracing(true);
  bench.engine.run();
  CHECK(bench.fired("scale") == 1);
  CHECK(bench.fired("mark") == 2);
  bench.set(node, "y", 0);
  bench.engine.run();
  CHECK(bench.fired("scale") == 2);
  CHECK(bench.fired("mark") == 3);
}
