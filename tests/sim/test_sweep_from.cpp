// kbc sweep --from K: every grid point continues one run of the scenario from sample K, from its own copy of that
// run's state, its controller parameters set there. From sample 0 it is the sweep run from scratch; a point with
// the scenario's values is that run, bit for bit; another point is the run whose parameter changed at K.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "kbc/sim/runner.hpp"
#include "kbc/sim/sweep.hpp"

namespace {

using namespace kbc::sim;

const std::string noise = std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_noise.yaml";

GridAxis axis(const std::string& text, const Scenario& scenario) {
  std::string error;
  std::vector<GridAxis> grid{*parse_grid(text, error)};
  resolve_grid_paths(grid, *scenario.rules);
  return grid[0];
}

Scenario loaded(const std::vector<Override>& overrides = {}) {
  kbc::Diagnostics diagnostics;
  auto scenario = load_scenario(noise, overrides, diagnostics);
  REQUIRE(scenario);
  return *scenario;
}

SweepTable sweep_from(long sample, const std::vector<GridAxis>& grid, unsigned jobs = 2) {
  SweepOptions options;
  options.jobs = jobs;
  if (sample >= 0) {
    kbc::Diagnostics diagnostics;
    std::string error;
    int code = 0;
    options.start = run_to_sample(loaded(), sample, diagnostics, error, code);
    INFO(error);
    REQUIRE(options.start);
    REQUIRE(options.start->sample == sample);
  }
  return run_sweep(noise, grid, options);
}

// Every figure of a point, exactly.
void require_same_points(const SweepTable& a, const SweepTable& b) {
  REQUIRE(a.points.size() == b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const SweepPoint &p = a.points[i], &q = b.points[i];
    INFO("point " << i);
    REQUIRE(p.ok);
    REQUIRE(q.ok);
    CHECK(p.ms_kbc == q.ms_kbc);
    CHECK(p.ms_baseline == q.ms_baseline);
    CHECK(p.ms_kbc_after_warmup == q.ms_kbc_after_warmup);
    CHECK(p.iterations_mean == q.iterations_mean);
    CHECK(p.iterations_max == q.iterations_max);
    CHECK(p.timeouts == q.timeouts);
    CHECK(p.bound_hits == q.bound_hits);
    CHECK(p.passthrough_samples == q.passthrough_samples);
    CHECK(p.warnings == q.warnings);
  }
}

}  // namespace

TEST_CASE("a sweep from sample 0 gives exactly the points of the sweep run from scratch", "[sweep][state]") {
  const Scenario base = loaded();
  // K and eps away from the scenario's 0.6 and 0.01: each point's values must replace the restored ones.
  const std::vector<GridAxis> grid{axis("K=0.3,0.6,0.8", base), axis("eps=0.002,0.01", base)};
  const SweepTable plain = sweep_from(-1, grid), from_zero = sweep_from(0, grid);
  CHECK(plain.from == -1);
  CHECK(from_zero.from == 0);
  require_same_points(plain, from_zero);
  CHECK(plain.points[0].ms_kbc != plain.points[3].ms_kbc);  // the values matter
}

TEST_CASE(
    "a sweep from sample 700: the scenario's own values give its run bit for bit, another value the run "
    "whose parameter changed at 700",
    "[sweep][state]") {
  const Scenario base = loaded();
  const std::vector<GridAxis> grid{axis("K=0.3,0.6", base)};  // the scenario's K is 0.6
  const SweepTable table = sweep_from(700, grid);
  REQUIRE(table.points.size() == 2);
  REQUIRE(table.points[0].ok);
  REQUIRE(table.points[1].ok);
  CHECK(table.from == 700);

  kbc::Diagnostics diagnostics;
  const auto whole = run_scenario(base, {}, diagnostics);
  REQUIRE(whole);
  CHECK(table.points[1].ms_kbc == whole->axes[0].ms_kbc);
  CHECK(table.points[1].iterations_mean == whole->iterations_mean);

  // K = 0.3 from sample 700: the run of the scenario as it is, K set to 0.3 in its engine before sample 700.
  RunOptions changed;
  const int k_index = *base.rules->find_parameter("K");
  changed.before_step = [&](long k, kbc::Controller& c) {
    if (k == 700) c.engine().set_parameter(k_index, 0.3);
  };
  const auto changed_run = run_scenario(base, changed, diagnostics);
  REQUIRE(changed_run);
  CHECK(table.points[0].ms_kbc == changed_run->axes[0].ms_kbc);
  CHECK(table.points[0].iterations_mean == changed_run->iterations_mean);
  // ... which is neither the run with K = 0.6 nor the one with K = 0.3 from the start.
  CHECK(table.points[0].ms_kbc != whole->axes[0].ms_kbc);
  const SweepTable plain = sweep_from(-1, grid);
  CHECK(table.points[0].ms_kbc != plain.points[0].ms_kbc);
}

TEST_CASE("a sweep from sample 700 gives the same table with 1 and 2 threads", "[sweep][state]") {
  const Scenario base = loaded();
  const std::vector<GridAxis> grid{axis("K=0.3,0.5,0.7", base), axis("eps=0.005,0.01", base)};
  require_same_points(sweep_from(700, grid, 1), sweep_from(700, grid, 2));
}

TEST_CASE("a sweep from a sample is refused for a grid that is not of controller parameters", "[sweep]") {
  const Scenario base = loaded();
  CHECK(not_settable_mid_run({axis("K=0.5", base), axis("eps=0.01", base), axis("controller.parameters.N=10", base)})
            .empty());
  CHECK(not_settable_mid_run({axis("K=0.5", base), axis("predictor.type=oracle", base), axis("steps=100", base)}) ==
        std::vector<std::string>{"predictor.type", "steps"});
}
