// A list of conjunctions over shared conditions, tested as a decision tree: the C++ statements that
// compiled_codegen.cpp puts into a direct group's `best` function (the first entry whose conditions all
// hold) and a template's `alpha` function (every such entry).
//
// The conditions must be pure — no host call, no write — as the loader sees to for rule conditions, so
// that testing one once instead of once per entry that has it is unseen. The statements test each
// condition at most once on any path: an outcome found while testing one entry is known to the later
// ones, so a condition known to be false rules out every later entry that has it, and one known to be
// true is not tested again. The tree's nodes are (next entry, what is known about the conditions the
// entries from there on test); nodes that agree are shared, so it grows with the number of distinct
// outcomes that matter, not exponentially; past `max_nodes` nodes emit_decision_tests() writes the plain
// tests instead, one entry after another.
#pragma once

#include <string>
#include <vector>

namespace kbc::detail {

struct DecisionList {
  // Per distinct condition: a C++ expression that is true when it holds, e.g.
  // "truthy(r6_if0(S, P, nullptr))".
  std::vector<std::string> tests;
  // Per entry: its conditions (indexes into tests), in the order they are to be tested. Entry i is
  // bit i of `candidates` in the generated code; at most 64 entries.
  std::vector<std::vector<int>> entries;
};

enum class DecisionResult {
  first,  // `return i;` for the first entry among candidates whose conditions hold, else `return -1;`
  every,  // bit i of `passes` (declared by the caller) for each such entry; then `return passes;`
};

enum class CandidateTest {
  before,  // an entry's bit in `candidates` is tested before its conditions: no entry outside it is tested
  after,   // only once its conditions hold: fewer tests when nearly every entry is a candidate, but every
           // entry's conditions may be tested, so they must all be valid on any input that has a candidate
           // (with no candidate at all, nothing is tested)
};

// The statements, indented by two spaces, headed by a comment "// C conditions, D distinct: a decision
// tree of N nodes" (or ": plain tests" past max_nodes nodes, where each entry's bit comes first).
std::string emit_decision_tests(const DecisionList& list, DecisionResult result, CandidateTest candidate,
                                int max_nodes);

}  // namespace kbc::detail
