// Each rule of rules/paper.yaml: given working memory, the expected firing and result.
#include <catch2/catch.hpp>
#include <cmath>

#include "paper_fixture.hpp"

TEST_CASE("new_sample + start_at_root: a new sample resets the node to the root ([a0, b0], c = 0) and predicts there",
          "[paper]") {
  PaperSearch s;
  s.y0 = 1.0;
  s.gain = 2.0;
  s.set_parameter("eps", 1e9);  // stop right after the root so only the start is seen
  s.sample_at(5, 4.0);
  REQUIRE(s.fired().size() >= 1);
  CHECK(s.fired()[0] == "new_sample");
  REQUIRE(s.engine->trace().proofs().size() == 1);  // start_node proved by the root rule (learn_start = 0)
  CHECK(s.rules->rules[s.engine->trace().proofs()[0].rule].name == "start_at_root");
  CHECK(s.node_slot("a") == -30);
  CHECK(s.node_slot("b") == 30);
  CHECK(s.node_slot("k") == 5);
  CHECK(s.node_slot("iter") == 0);
  CHECK(s.node_slot("e") == Approx(1.0 - 4.0));  // predict(axis, 0) - target
  CHECK(s.node_slot("best_e") == Approx(-3.0));
  CHECK(s.predictions == 1);
}

TEST_CASE("new_sample fires once per sample: the same sample number does not restart the search", "[paper]") {
  PaperSearch s;
  s.sample_at(1, 4.0);
  const auto first = s.fired();
  CHECK(std::count(first.begin(), first.end(), "new_sample") == 1);
  s.engine->run();
  CHECK(s.fired().empty());
}

TEST_CASE("increase: e < 0 searches [c, b] with c = b - (b - c) K and predicts again", "[paper]") {
  PaperSearch s;
  s.y0 = 0.0;
  s.gain = 1.0;
  s.set_parameter("N", 1);  // one iteration, then the timeout rule ends the search
  s.sample_at(1, 10.0);     // root: e = 0 - 10 < 0
  const auto fired = s.fired();
  REQUIRE(fired.size() >= 2);
  CHECK(fired[1] == "increase");
  const auto c = s.node_after_each("c", {"increase"});
  REQUIRE(c.size() == 1);
  CHECK(c[0] == Approx(30 - (30 - 0) * 0.6));  // 12
  CHECK(s.node_after_each("a", {"increase"})[0] == 0);
  CHECK(s.node_after_each("e", {"increase"})[0] == Approx(12 - 10.0));
}

TEST_CASE("decrease: e > 0 searches [a, c] with c = a + (c - a) K", "[paper]") {
  PaperSearch s;
  s.y0 = 5.0;
  s.gain = 1.0;
  s.set_parameter("N", 1);
  s.sample_at(1, 0.0);  // root: e = 5 > 0
  const auto c = s.node_after_each("c", {"decrease"});
  REQUIRE(c.size() == 1);
  CHECK(c[0] == Approx(-30 + (0 - -30) * 0.6));  // -12
  CHECK(s.node_after_each("b", {"decrease"})[0] == 0);
}

TEST_CASE("converged: |e| <= eps stops the search and keeps c", "[paper]") {
  PaperSearch s;
  s.y0 = 3.0;
  s.gain = 1.0;
  s.sample_at(1, 3.005);  // root error -0.005, within eps = 0.01
  CHECK(s.fired() == std::vector<std::string>{"new_sample", "converged"});
  CHECK(s.node_slot("done") == 1);
  CHECK(s.node_slot("c") == 0);
}

TEST_CASE("remember_best keeps the augment with the smallest |e| seen", "[paper]") {
  PaperSearch s;
  s.y0 = 0.0;
  s.gain = 1.0;
  s.set_parameter("N", 1);
  s.sample_at(1, 10.0);  // root |e| = 10; after increase c = 12, |e| = 2: better
  const auto fired = s.fired();
  CHECK(std::count(fired.begin(), fired.end(), "remember_best") == 1);
  CHECK(s.node_slot("best_c") == Approx(12));
  CHECK(s.node_slot("best_e") == Approx(2));
}

TEST_CASE("timeout: after N iterations without |e| <= eps, stop with the best c seen", "[paper]") {
  PaperSearch s;
  s.y0 = 0.0;
  s.gain = 1.0;
  s.set_parameter("N", 3);
  s.sample_at(1, 100.0);  // the root cannot reach 100 within [a0, b0] = [-30, 30]
  const auto fired = s.fired();
  CHECK(fired.back() == "timeout");
  CHECK(std::count(fired.begin(), fired.end(), "increase") == 3);
  CHECK(s.node_slot("done") == 1);
  CHECK(s.node_slot("c") == Approx(s.node_slot("best_c")));
  const double best = s.node_slot("c");
  for (double c : s.node_after_each("c", {"increase"})) CHECK(std::fabs(c - 100) >= std::fabs(best - 100));
  CHECK(s.engine->firing_count(*s.rules->find_rule("timeout")) == 1);
}
