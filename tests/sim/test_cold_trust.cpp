// Trust from a rest (issue 23): the arm with its accurate model, cold. The first motion after the rest is used
// with a gain the data had not determined (kbc's kick swings the output); the window rule then withdraws
// trust, and the model the kick identified must be trusted again once the data determine its gain, not only
// once the kick's errors leave the naive rule's long memory (40 samples on, or never).
#include <unistd.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"

namespace {
std::string write_scenario(const std::string& text) {
  const std::string dir = "/tmp/kbc_test_cold_trust_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/one_move.yaml";
  std::ofstream(path) << text;
  return path;
}

// One point-to-point move per joint from a rest of 20 samples, then a dwell; the servo's model exact.
const char* one_move = R"(name: one_move_from_rest
steps: 120
sample_time: 0.01
plant:
  type: two_link_arm
  links:
    - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
    - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
  gravity: 9.81
servo:
  type: computed_torque
  kp: 986.96
  kd: 62.83
  model:
    links:
      - {length: 1.0, com: 0.5, mass: 20, inertia: 0.8}
      - {length: 1.0, com: 0.5, mass: 10, inertia: 0.2}
    gravity: 9.81
trajectory:
  q1:
    type: segments
    pieces:
    - {type: hold, samples: 20}
    - {type: move, to: 0.6, samples: 60}
    - {type: hold, samples: 40}
  q2:
    type: segments
    pieces:
    - {type: hold, samples: 20}
    - {type: move, to: -0.4, samples: 60}
    - {type: hold, samples: 40}
predictor: {type: self_tuning, horizon: 2, initial_covariance: 1.0e6}
controller:
  rules: RULES
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
)";
}  // namespace

TEST_CASE("after the first motion from a rest, a model whose gain the data determine is trusted again soon",
          "[trust][predictors]") {
  std::string text = one_move;
  text.replace(text.find("RULES"), 5, std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml");
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(write_scenario(text), {}, d);
  INFO(d.format());
  REQUIRE(scenario);
  const auto report = kbc::sim::run_scenario(*scenario, {}, d);
  REQUIRE(report);
  for (const auto& axis : report->axes) {
    INFO(axis.name);
    long used = 0;  // the first sample the model was used, then the first it was not
    while (used <= report->steps && !axis.trusted[used]) ++used;
    REQUIRE(used < 40);
    long lost = used;
    while (lost <= report->steps && axis.trusted[lost]) ++lost;
    long again = lost;
    while (again <= report->steps && !axis.trusted[again]) ++again;
    CHECK(again - lost <= 15);  // the rule before: 40 samples on q1, never on q2 (x0.63 the servo alone)
    CHECK(axis.ms_kbc < axis.ms_baseline);
  }
}
