// kbc bench --irrelevant F (bench.hpp): the rule file with rules added that never match.
#include <sstream>

#include "bench.hpp"

namespace kbc::bench {

std::string with_irrelevant_rules(const std::string& text, int rule_count, int factor, std::string& why_not) {
  const std::size_t templates = text.find("\ntemplates:\n");
  const std::size_t groups = text.find("\ngroups: [");
  const std::size_t rules = text.find("\nrules:\n");
  if (templates == std::string::npos || groups == std::string::npos || rules == std::string::npos ||
      text.find("\n  node: {") == std::string::npos || text.find("\n  sample: {") == std::string::npos) {
    why_not =
        "irrelevant rules need a rule file laid out as rules/paper.yaml (templates node and sample, "
        "a flow list of groups, rules last)";
    return "";
  }
  for (std::size_t at = text.find('\n', rules + 1); at != std::string::npos && at + 1 < text.size();
       at = text.find('\n', at + 1)) {
    const char c = text[at + 1];
    if (c != ' ' && c != '#' && c != '\n' && c != '-') {
      why_not = "irrelevant rules are appended to the rule list, which must come last in the file";
      return "";
    }
  }
  const std::size_t groups_end = text.find(']', groups);
  std::string out = text.substr(0, templates) + "\ntemplates:\n  bench_other: {id: 0, x: 0}\n" +
                    text.substr(templates + 12, groups_end - (templates + 12)) + ", bench_idle" +
                    text.substr(groups_end);
  if (out.back() != '\n') out += '\n';
  const int count = rule_count * factor;
  std::ostringstream r;
  for (int i = 0; i < count; ++i) {
    r << "  - name: bench_irrelevant_" << i << "\n";
    switch (i % 5) {
      case 0:  // a template nothing asserts
        r << "    group: search\n    match: {q: bench_other}\n    if: [q.x > " << i << "]\n    then:\n"
          << "      - set: {q.x: 0}\n";
        break;
      case 1:  // a group of its own, an axis that does not exist
        r << "    group: bench_idle\n    match: {n: node}\n    if: [n.axis == " << -(i + 1) << "]\n    then:\n"
          << "      - set: {n.back: 0}\n";
        break;
      case 2:  // a band of the error above any the search meets
        r << "    group: search\n    match: {n: node}\n    if: [n.done == 0, n.e > " << 1000 + i << ", n.e < "
          << 1000 + i << ".5]\n    then:\n      - set: {n.c: n.best_c}\n";
        break;
      case 3:  // and one below
        r << "    group: search\n    match: {n: node}\n    if: [n.done == 0, n.e > " << -1000 - i << ".5, n.e < "
          << -1000 - i << "]\n    then:\n      - set: {n.c: n.best_c}\n";
        break;
      default:  // a join whose sample band the trajectory never enters
        r << "    group: start\n    match: {s: sample, n: node}\n    if: [s.desired > " << 1000 + i
          << ", n.axis == s.axis]\n    then:\n      - set: {n.back: 0}\n";
        break;
    }
  }
  return out + r.str();
}

}  // namespace kbc::bench
