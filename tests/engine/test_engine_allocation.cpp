// Counts, not times: after warm-up, a run of the paper's search allocates nothing on the heap.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "engine_fixtures.hpp"

using engine_test::Bench;

namespace {
// The decision-tree search of rules/paper.yaml, copied so that edits to the shipped rules do not
// change what this test measures.
const char* const paper_search = R"yaml(
kbc: 1
name: paper_search
templates:
  sample: {axis: 0, k: -1, desired: 0, target: 0}
  node: {axis: 0, k: -1, a: 0, b: 0, c: 0, e: 0, target: 0, iter: 0, best_c: 0, best_e: 0, done: 1}
parameters:
  K: {default: 0.6, range: "(0, 1)"}
  eps: {default: 0.01, range: "(0, inf)"}
  a0: {default: -30}
  b0: {default: 30}
  N: {default: 60, range: "[1, inf)", integer: true}
functions:
  predict: {args: 2}
groups: [start, search]
rules:
  - name: start_at_root
    group: start
    match: {s: sample, n: node}
    if: [n.axis == s.axis, n.k != s.k]
    then:
      - set:
          n.k: s.k
          n.target: s.target
          n.a: a0
          n.b: b0
          n.c: 0
          n.iter: 0
          n.e: predict(n.axis, 0) - s.target
          n.best_c: 0
          n.best_e: n.e
          n.done: 0
  - name: remember_best
    group: search
    salience: 40
    match: {n: node}
    if: [n.done == 0, abs(n.e) < abs(n.best_e)]
    then:
      - set: {n.best_c: n.c, n.best_e: n.e}
  - name: converged
    group: search
    salience: 30
    match: {n: node}
    if: [n.done == 0, abs(n.e) <= eps]
    then:
      - set: {n.done: 1}
  - name: timeout
    group: search
    salience: 20
    match: {n: node}
    if: [n.done == 0, abs(n.e) > eps, n.iter >= N]
    then:
      - set: {n.c: n.best_c, n.e: n.best_e, n.done: 1}
  - name: increase
    group: search
    salience: 10
    match: {n: node}
    if: [n.done == 0, n.e < 0, abs(n.e) > eps, n.iter < N]
    then:
      - set:
          n.a: n.c
          n.c: n.b - (n.b - n.c) * K
          n.iter: n.iter + 1
          n.e: predict(n.axis, n.c) - n.target
  - name: decrease
    group: search
    salience: 10
    match: {n: node}
    if: [n.done == 0, n.e > 0, abs(n.e) > eps, n.iter < N]
    then:
      - set:
          n.b: n.c
          n.c: n.a + (n.b - n.a) * K
          n.iter: n.iter + 1
          n.e: predict(n.axis, n.c) - n.target
)yaml";

struct Search {
  Bench bench{paper_search};
  kbc::FactId samples[2] = {kbc::no_fact, kbc::no_fact};
  kbc::FactId nodes[2] = {kbc::no_fact, kbc::no_fact};
  int k = 0;

  Search() {
    // X̂ = 0.5 + 0.8 c on axis 0, -1 + 1.5 c on axis 1: every target in reach has a root in (a0, b0).
    bench.engine.bind_function(
        "predict", [](const double* args, int) { return args[0] == 0 ? 0.5 + 0.8 * args[1] : -1.0 + 1.5 * args[1]; });
    for (int axis = 0; axis < 2; ++axis) {
      samples[axis] = bench.add("sample", {{"axis", axis}});
      nodes[axis] = bench.add("node", {{"axis", axis}});
    }
  }
  // One control sample: new targets on both axes, then the search.
  kbc::RunResult step() {
    ++k;
    for (int axis = 0; axis < 2; ++axis) {
      bench.set(samples[axis], "k", k);
      bench.set(samples[axis], "target", 5.0 * std::sin(0.1 * k + axis));
    }
    return bench.engine.run();
  }
};
}  // namespace

TEST_CASE("the allocation counter counts heap allocations only while armed", "[engine][allocation]") {
  std::size_t armed_count = 0;
  {
    alloc_counter::Scope scope;
    std::vector<int> v(100);
    v[0] = 1;
    armed_count = scope.allocations();
  }
  CHECK(armed_count == 1);
  const std::size_t before = alloc_counter::count();
  std::vector<int> unarmed(100);
  CHECK(alloc_counter::count() == before);
}

TEST_CASE("after warm-up, running the paper's search performs zero heap allocations", "[engine][allocation]") {
  Search search;
  const bool tracing = GENERATE(false, true);
  search.bench.engine.set_tracing(tracing);
  for (int i = 0; i < 3; ++i) REQUIRE(search.step().status == kbc::RunStatus::finished);

  int firings = 0;
  bool all_finished = true;
  std::size_t allocations = 0;
  {
    alloc_counter::Scope scope;
    for (int i = 0; i < 200; ++i) {
      const auto result = search.step();
      firings += result.firings;
      all_finished = all_finished && result.status == kbc::RunStatus::finished;
    }
    allocations = scope.allocations();
  }
  INFO("tracing " << tracing);
  CHECK(allocations == 0);
  CHECK(all_finished);
  CHECK(firings > 200 * 2 * 3);  // the search really ran: a start and several iterations per axis
  for (int axis = 0; axis < 2; ++axis) {
    CHECK(search.bench.get(search.nodes[axis], "done") == 1);
    CHECK(std::fabs(search.bench.get(search.nodes[axis], "e")) <= 0.01);
  }
}
