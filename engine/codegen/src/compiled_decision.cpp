// emit_decision_tests() (compiled_decision.hpp): a node per (entry, known outcomes), written once with a
// label, reached by goto; the plain tests when there would be too many.
#include "compiled_decision.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <sstream>

namespace kbc::detail {

namespace {

// Entry i's bit in `candidates` and `passes`, as a C++ literal.
std::string bit_literal(int i) {
  std::ostringstream s;
  s << "0x" << std::hex << (std::uint64_t{1} << i) << "ull";
  return s.str();
}

// What the statements return after the last entry.
const char* past_the_end(DecisionResult result) {
  return result == DecisionResult::first ? "return -1;" : "return passes;";
}

enum Known : char { unknown = '.', holds = 'T', fails = 'F' };  // per condition, in a node's `known`

class TreeWriter {
 public:
  TreeWriter(const DecisionList& list, DecisionResult result, CandidateTest candidate, int max_nodes)
      : list_(list), result_(result), candidate_(candidate), max_nodes_(max_nodes), last_use_(list.tests.size(), -1) {
    for (std::size_t e = 0; e < list.entries.size(); ++e)
      for (int c : list.entries[e]) last_use_[static_cast<std::size_t>(c)] = static_cast<int>(e);
  }

  // The tree's statements, or nothing past max_nodes nodes.
  std::optional<std::string> write() {
    if (candidate_ == CandidateTest::after) out_ << "  if (!candidates) " << jump(end) << "\n";
    if (node(0, std::string(list_.tests.size(), unknown)) == end) out_ << "  " << jump(end) << "\n";
    for (std::size_t n = 0; n < nodes_.size() && !too_many_; ++n) write_node(static_cast<int>(n));
    if (too_many_) return std::nullopt;
    return out_.str();
  }
  int nodes() const { return static_cast<int>(nodes_.size()); }

 private:
  struct Node {
    int entry;
    std::string known;
  };
  static constexpr int end = -1;  // past the last entry

  // The node for testing from entry `i` on with `known`: the entries a known failure rules out skipped,
  // the outcomes no entry from there on tests forgotten (so that nodes that agree are one).
  int node(int i, std::string known) {
    const int n = static_cast<int>(list_.entries.size());
    while (i < n && ruled_out(i, known)) ++i;
    if (i == n) return end;
    for (std::size_t c = 0; c < known.size(); ++c)
      if (last_use_[c] < i) known[c] = unknown;
    const auto [at, added] = ids_.emplace(std::to_string(i) + ":" + known, static_cast<int>(nodes_.size()));
    if (added) {
      nodes_.push_back({i, std::move(known)});
      too_many_ = too_many_ || static_cast<int>(nodes_.size()) > max_nodes_;
    }
    return at->second;
  }

  bool ruled_out(int i, const std::string& known) const {
    for (int c : list_.entries[static_cast<std::size_t>(i)])
      if (known[static_cast<std::size_t>(c)] == fails) return true;
    return false;
  }

  std::string jump(int to) const { return to != end ? "goto N" + std::to_string(to) + ";" : past_the_end(result_); }

  void write_node(int n) {
    const int i = nodes_[static_cast<std::size_t>(n)].entry;
    std::string known = nodes_[static_cast<std::size_t>(n)].known;  // a copy: node() may grow nodes_
    const std::string bit = bit_literal(i);
    if (n > 0) out_ << "N" << n << ":;\n";  // the first node is where the function starts; nothing jumps to it
    if (candidate_ == CandidateTest::before)
      out_ << "  if (!(candidates & " << bit << ")) " << jump(node(i + 1, known)) << "\n";
    for (int c : list_.entries[static_cast<std::size_t>(i)]) {
      char& k = known[static_cast<std::size_t>(c)];
      if (k == holds) continue;  // tested on the way here, or earlier in this entry
      k = fails;
      out_ << "  if (!(" << list_.tests[static_cast<std::size_t>(c)] << ")) " << jump(node(i + 1, known)) << "\n";
      k = holds;
    }
    // The entry holds: with its bit tested before, it is the result; tested after, only if it is set.
    const bool tested = candidate_ == CandidateTest::before;
    const std::string result =
        result_ == DecisionResult::first ? "return " + std::to_string(i) + ";" : "passes |= " + bit + ";";
    out_ << "  " << (tested ? "" : "if (candidates & " + bit + ") ") << result << "\n";
    if (tested && result_ == DecisionResult::first) return;  // nothing after a return
    out_ << "  " << jump(node(i + 1, known)) << "\n";
  }

  const DecisionList& list_;
  const DecisionResult result_;
  const CandidateTest candidate_;
  const int max_nodes_;
  std::vector<int> last_use_;  // per condition: the last entry that tests it
  std::vector<Node> nodes_;
  std::map<std::string, int> ids_;
  bool too_many_ = false;
  std::ostringstream out_;
};

// Each entry's bit, then its conditions, one entry after another.
std::string plain_tests(const DecisionList& list, DecisionResult result) {
  std::ostringstream out;
  for (std::size_t i = 0; i < list.entries.size(); ++i) {
    const std::string bit = bit_literal(static_cast<int>(i));
    out << "  if ((candidates & " << bit << ")";
    for (int c : list.entries[i]) out << "\n      && " << list.tests[static_cast<std::size_t>(c)];
    out << ")\n    " << (result == DecisionResult::first ? "return " + std::to_string(i) : "passes |= " + bit) << ";\n";
  }
  out << "  " << past_the_end(result) << "\n";
  return out.str();
}

}  // namespace

std::string emit_decision_tests(const DecisionList& list, DecisionResult result, CandidateTest candidate,
                                int max_nodes) {
  std::size_t conditions = 0;
  for (const auto& entry : list.entries) conditions += entry.size();
  const std::string head =
      "  // " + std::to_string(conditions) + " conditions, " + std::to_string(list.tests.size()) + " distinct: ";
  TreeWriter tree(list, result, candidate, max_nodes);
  if (auto statements = tree.write())
    return head + "a decision tree of " + std::to_string(tree.nodes()) + " nodes\n" + *statements;
  return head + "plain tests (a decision tree would have more than " + std::to_string(max_nodes) + " nodes)\n" +
         plain_tests(list, result);
}

}  // namespace kbc::detail
