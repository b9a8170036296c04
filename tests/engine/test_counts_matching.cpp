// The engine's matching shortcuts (native comparisons, gates, shared and cached own conditions, pass
// bits, range indexes, equality joins, skipped joins, the agenda's heaps) against the definition:
// random changes to facts and parameters, and after each run the rules that fired must be exactly the
// instantiations that hold (every tuple of distinct live facts, every condition evaluated on the
// expression machine) and are not refracted (fired before, with none of their facts changed since
// and holding at every run since). Counts of firings, not times.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "engine_fixtures.hpp"

namespace {

using Tuple = std::vector<double>;  // rule index, then the facts' ids

// Rules over two templates: bands, abs, != (false with NaN), parameters in own conditions and in
// gates, expressions the matcher cannot compile natively, equality joins with and without own
// conditions (on two patterns and on three); `extra` more single-pattern rules with bands push the
// templates past 64 patterns. note(rule, ids...) records the instantiation, -1 for no fact.
std::string rule_base(int extra) {
  std::ostringstream r;
  r << R"yaml(kbc: 1
name: differential
templates:
  a: {id: 0, x: 0, y: 0, k: 0}
  b: {id: 0, x: 0, k: 0}
parameters:
  p: {default: 0}
  q: {default: 1}
functions:
  note: {args: 4}
rules:
  - name: band
    match: {n: a}
    if: [n.x > -1, n.x <= 2]
    then:
      - call: note(0, n.id, -1, -1)
  - name: abs_param
    match: {n: a}
    if: [abs(n.y) < p, n.x != 1]
    then:
      - call: note(1, n.id, -1, -1)
  - name: gated
    match: {n: a}
    if: [q > 0.5, n.k == 1]
    then:
      - call: note(2, n.id, -1, -1)
  - name: expression
    match: {n: a}
    if: ["n.x * n.y > 1 || (n.k >= 2 && n.y - p < 0)"]
    then:
      - call: note(3, n.id, -1, -1)
  - name: join
    match: {s: a, t: b}
    if: [s.k == t.k, t.x > s.x]
    then:
      - call: note(4, s.id, t.id, -1)
  - name: open_join
    match: {s: b, t: a}
    if: [t.y == s.x]
    then:
      - call: note(5, s.id, t.id, -1)
  - name: gated_join
    match: {s: a, t: b}
    if: [q < 0.5, s.k == t.k, s.y != t.x]
    then:
      - call: note(6, s.id, t.id, -1)
  - name: same_template
    match: {s: a, t: a}
    if: [s.k == t.k, s.x < t.x]
    then:
      - call: note(7, s.id, t.id, -1)
  - name: join_own
    match: {s: a, t: b}
    if: [s.k == t.k, t.x > 0, s.y < 1]
    then:
      - call: note(8, s.id, t.id, -1)
  - name: triple
    match: {s: a, t: b, u: a}
    if: [s.k == t.k, u.k == t.k, u.x > s.x, t.x < 2, u.y >= 0]
    then:
      - call: note(9, s.id, t.id, u.id)
)yaml";
  for (int i = 0; i < extra; ++i)
    r << "  - name: extra" << i << "\n    match: {n: " << (i % 2 ? "a" : "b") << "}\n    if: [n.x > " << (i % 7) - 2
      << ", n.x < " << (i % 7) - 1 << ".5]\n    then:\n      - call: note(" << 10 + i << ", n.id, -1, -1)\n";
  return r.str();
}

// Which instantiations hold now, by the definition.
std::set<Tuple> holding(const kbc::RuleBase& rules, const kbc::Engine& engine) {
  std::set<Tuple> out;
  const auto& memory = engine.memory();
  for (std::size_t ri = 0; ri < rules.rules.size(); ++ri) {
    const kbc::Rule& rule = rules.rules[ri];
    const int n = static_cast<int>(rule.patterns.size());
    std::vector<kbc::FactId> tuple(n);
    std::vector<const double*> slots(n);
    std::function<void(int)> bind = [&](int p) {
      if (p == n) {
        kbc::EvalContext context;
        context.facts = slots.data();
        context.parameters = engine.parameters().data();
        for (const auto& c : rule.conditions) {
          const double v = kbc::evaluate(c.test, context);
          if (!(v != 0.0) || std::isnan(v)) return;
        }
        Tuple t{static_cast<double>(ri)};
        for (int i = 0; i < n; ++i) t.push_back(memory.slots(tuple[i])[0]);  // slot 0 is the id
        while (t.size() < 4) t.push_back(-1);
        out.insert(t);
        return;
      }
      for (kbc::FactId f : memory.facts_of(rule.patterns[p].template_index)) {
        if (std::find(tuple.begin(), tuple.begin() + p, f) != tuple.begin() + p) continue;
        tuple[p] = f;
        slots[p] = memory.slots(f);
        bind(p + 1);
      }
    };
    bind(0);
  }
  return out;
}

void differential(int extra, unsigned seed) {
  engine_test::Bench bench(rule_base(extra));
  std::mt19937 random(seed);
  const double values[] = {-3, -1, -0.0, 0, 0.5, 1, 1.5, 2, 3, std::nan("")};
  auto value = [&] { return values[random() % 10]; };
  std::vector<kbc::FactId> live;
  std::map<kbc::FactId, int> version;  // bumped by every real change of a fact
  int next_id = 1;
  // Refracted instantiations: the versions of their facts when they fired.
  std::map<Tuple, std::vector<int>> refracted;
  std::map<double, kbc::FactId> by_id;
  auto add = [&](const char* tpl) {
    const kbc::FactId f = bench.add(tpl, {{"id", next_id}, {"x", value()}, {"k", std::floor(random() % 3)}});
    by_id[next_id++] = f;
    live.push_back(f);
    ++version[f];
  };
  for (int i = 0; i < 4; ++i) add(i % 2 ? "a" : "b");
  for (int step = 0; step < 400; ++step) {
    const int changes = 1 + static_cast<int>(random() % 3);
    for (int c = 0; c < changes; ++c) {
      const auto what = static_cast<unsigned>(random() % 20);
      if (what < 13 && !live.empty()) {
        const kbc::FactId f = live[random() % live.size()];
        const bool is_a = bench.rules->templates[bench.engine.memory().template_of(f)].name == "a";
        const char* slot = is_a ? (what % 3 == 0 ? "x" : what % 3 == 1 ? "y" : "k") : (what % 2 ? "x" : "k");
        const double before = bench.get(f, slot);
        const double v = std::string(slot) == "k" ? std::floor(random() % 3) : value();
        bench.set(f, slot, v);
        if (std::memcmp(&before, &v, sizeof v) != 0 && before != v) ++version[f];
      } else if (what < 16) {
        bench.set_param(what % 2 ? "p" : "q", value());
      } else if (what < 18 && live.size() < 12) {
        add(what % 2 ? "a" : "b");
      } else if (!live.empty()) {
        const std::size_t i = random() % live.size();
        bench.engine.retract(live[i]);
        ++version[live[i]];
        live.erase(live.begin() + static_cast<long>(i));
      }
    }
    const auto now = holding(*bench.rules, bench.engine);
    std::set<Tuple> expected;
    for (const Tuple& t : now) {
      auto it = refracted.find(t);
      bool eligible = it == refracted.end();
      if (!eligible)
        for (std::size_t i = 1; i < t.size(); ++i)
          if (t[i] >= 0 && version[by_id[t[i]]] != it->second[i - 1]) eligible = true;
      if (eligible) expected.insert(t);
    }
    for (auto it = refracted.begin(); it != refracted.end();)  // stopped holding: eligible when it holds again
      it = now.count(it->first) ? std::next(it) : refracted.erase(it);
    const auto notes = bench.run_notes();
    const std::set<Tuple> fired(notes.begin(), notes.end());
    INFO("extra rules " << extra << ", seed " << seed << ", step " << step);
    REQUIRE(notes.size() == fired.size());  // nothing fired twice
    REQUIRE(fired == expected);
    for (const Tuple& t : fired) {
      std::vector<int> v;
      for (std::size_t i = 1; i < t.size(); ++i) v.push_back(t[i] >= 0 ? version[by_id[t[i]]] : 0);
      refracted[t] = v;
    }
  }
}

}  // namespace

TEST_CASE("the optimised matcher fires exactly the eligible instantiations of the definition", "[counts][matching]") {
  const int extra = GENERATE(0, 100);  // 100 more rules: more than 64 patterns per template
  const unsigned seed = GENERATE(1u, 2u, 3u);
  differential(extra, seed);
}
