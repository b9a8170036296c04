// kbc validate's certificate: Section IV's premises, the direction of the search rules, and rules
// that can re-trigger themselves.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "kbc/sim/certify.hpp"

namespace {
std::string paper() {
  std::ifstream in(std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
kbc::sim::Certificate certify_text(const std::string& text, std::string& output) {
  kbc::Diagnostics d;
  auto rules = kbc::RuleBase::load_string(text, "paper.yaml", d);
  INFO(d.format());
  REQUIRE(rules);
  std::ostringstream out;
  const auto c = kbc::sim::certify(*rules, out);
  output = out.str();
  return c;
}
}  // namespace

TEST_CASE(
    "rules/paper.yaml is certified: K in (0, 1), eps > 0, a0 < 0 < b0, and increase/decrease move c the right way",
    "[certify]") {
  std::string out;
  const auto c = certify_text(paper(), out);
  INFO(out);
  CHECK(c.failures == 0);
  CHECK(c.warnings == 0);
  CHECK_THAT(out, Catch::Contains("certified: K in (0, 1)"));
  CHECK_THAT(out, Catch::Contains("certified: eps > 0"));
  CHECK_THAT(out, Catch::Contains("certified: a0 < 0 < b0"));
  CHECK_THAT(out, Catch::Contains("certified: rule 'increase' moves c toward the side the sign of e demands"));
  CHECK_THAT(out, Catch::Contains("certified: rule 'decrease' moves c toward the side the sign of e demands"));
}

TEST_CASE("a search rule that moves c the wrong way fails the certificate", "[certify]") {
  std::string text = paper();
  const std::string right = "if: [n.done == 0, n.e < 0, abs(n.e) > eps, n.iter < N]";
  REQUIRE(text.find(right) != std::string::npos);
  text.replace(text.find(right), right.size(),
               "if: [n.done == 0, n.e > 0, abs(n.e) > eps, n.iter < N]");  // increase on e > 0
  std::string out;
  const auto c = certify_text(text, out);
  INFO(out);
  CHECK(c.failures >= 1);
  CHECK_THAT(out, Catch::Contains("error: rule 'increase' moves c away from the side the sign of e demands"));
}

TEST_CASE("a rule that changes what it matches without reading it is flagged as re-triggering itself", "[certify]") {
  std::string text = paper() +
                     "\n  - name: spin\n    group: search\n    match: {n: node}\n    if: n.done == 0\n"
                     "    then:\n      - set: {n.back: n.back + 1}\n";
  std::string out;
  const auto c = certify_text(text, out);
  CHECK(c.warnings == 1);
  CHECK_THAT(out, Catch::Contains("warning: rule 'spin' can re-trigger itself without bound: it changes n.back"));
}
