// The paper's eq. (10) check: |e_p| - eps <= |e_t| <= |e_p| + eps, with X̂ᶠ the predictor's own output.
#include <catch2/catch.hpp>
#include <cmath>

#include "kbc/sim/runner.hpp"

namespace {
kbc::sim::RunReport one_sample(double desired_next, double output_next, double predicted_output) {
  kbc::sim::RunReport r;
  r.steps = 1;
  kbc::sim::AxisSeries s;
  s.desired = {0, desired_next};
  s.output = {0, output_next};
  s.predicted_output = {predicted_output, NAN};
  s.passed_through = {0, 0};
  r.axes.push_back(s);
  return r;
}
}  // namespace

TEST_CASE("eq. (10) holds on a search that ended within eps of the desired output", "[eq10]") {
  auto r = one_sample(1.0, 1.5, 1.004);  // X̂ - Xd = 0.004 <= eps; e_p = 0.496, e_t = 0.5
  kbc::sim::check_error_bound(r, 1, 0.01);
  const auto& b = r.axes[0].error_bound;
  CHECK(b.samples == 1);
  CHECK(b.converged == 1);
  CHECK(b.held_fraction == 1.0);
  CHECK(b.worst_violation == 0.0);
  CHECK(b.rms_tracking_error == Approx(0.5));
  CHECK(b.rms_prediction_error == Approx(0.496));
}

TEST_CASE("a search that stopped outside eps (a timeout) can break eq. (10), and the report shows by how much",
          "[eq10]") {
  auto r = one_sample(1.0, 1.5, 1.3);  // X̂ - Xd = 0.3 > eps: e_p = 0.2, e_t = 0.5 > 0.2 + 0.01
  kbc::sim::check_error_bound(r, 1, 0.01);
  const auto& b = r.axes[0].error_bound;
  CHECK(b.samples == 1);
  CHECK(b.converged == 0);
  CHECK(b.held_fraction == 0.0);
  CHECK(b.worst_violation == Approx(0.29));
}

TEST_CASE("passed-through samples have no prediction and are not checked", "[eq10]") {
  auto r = one_sample(1.0, 1.5, 1.0);
  r.axes[0].passed_through[0] = 1;
  kbc::sim::check_error_bound(r, 1, 0.01);
  CHECK(r.axes[0].error_bound.samples == 0);
}
