// Description and state: a controller cloned mid-run, or saved and loaded into a fresh one, goes on exactly as
// the original would have, bit for bit, without disturbing it; an engine's copy calls its own functions.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "alloc_counter.hpp"
#include "engine_fixtures.hpp"
#include "kbc/predictors/oracle.hpp"
#include "kbc/rules/state_io.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/report.hpp"
#include "kbc/sim/runner.hpp"

namespace {

struct Case {
  const char* scenario;
  std::vector<kbc::sim::Override> overrides;
};

// A scenario's controlled loop, stepped by hand: the controller and the plant it controls.
struct Loop {
  kbc::sim::Scenario scenario;
  std::unique_ptr<kbc::Controller> controller;
  std::unique_ptr<kbc::SubsystemState> plant;
  long k = 0;

  explicit Loop(const Case& c) {
    kbc::Diagnostics diagnostics;
    auto loaded = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/" + c.scenario + ".yaml",
                                          c.overrides, diagnostics);
    INFO(diagnostics.format());
    REQUIRE(loaded);
    scenario = std::move(*loaded);
    kbc::ControllerOptions options = scenario.controller;
    if (scenario.rules->find_function("ask_operator"))
      options.functions.emplace_back("ask_operator",
                                     [f = scenario.operator_factor](const double* a, int) { return a[2] * f; });
    controller = kbc::Controller::create(scenario.rules, kbc::sim::make_predictor(scenario), scenario.subsystem->axes(),
                                         scenario.parameters, options, diagnostics);
    INFO(diagnostics.format());
    REQUIRE(controller);
    plant = scenario.subsystem->make_state();
    track();
  }
  // A second loop in this one's state: the controller cloned, the plant copied.
  Loop(const Loop& other, std::unique_ptr<kbc::Controller> cloned)
      : scenario(other.scenario), controller(std::move(cloned)), plant(other.plant->clone()), k(other.k) {
    track();
  }
  void track() {
    if (auto* oracle = dynamic_cast<kbc::OracleState*>(&controller->predictor_state())) oracle->track(plant.get());
  }
  // Steps up to sample `end` (exclusive); per sample, each axis's reference and report as bits.
  std::vector<std::uint64_t> run_to(long end) {
    const int axes = scenario.subsystem->axes();
    const int horizon = scenario.predictor.horizon;
    std::vector<double> seen(axes), desired(axes), target(axes), references(axes);
    std::vector<std::uint64_t> out;
    auto bits = [&out](double v) {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      out.push_back(b);
    };
    for (; k < end; ++k) {
      scenario.subsystem->measure(*plant, seen.data());
      for (int a = 0; a < axes; ++a) {
        desired[a] = scenario.trajectory->value(a, k);
        target[a] = scenario.trajectory->value(a, k + horizon);
      }
      controller->step({k, seen.data(), desired.data(), target.data()}, references.data());
      for (int a = 0; a < axes; ++a) {
        const kbc::AxisReport& r = controller->report(a);
        bits(references[a]);
        for (double v : {r.reference, r.augment, r.predicted_error, r.predicted_output, r.servo_alone, r.gain}) bits(v);
        out.push_back(static_cast<std::uint64_t>(r.iterations) << 32 | static_cast<std::uint64_t>(r.fault) << 8 |
                      static_cast<std::uint64_t>(r.passed_through) << 1 | r.supervised);
        out.push_back(static_cast<std::uint64_t>(r.supervision));
      }
      out.push_back(static_cast<std::uint64_t>(controller->last_firings()));
      scenario.subsystem->step(*plant, references.data());
    }
    return out;
  }
};

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"paper_linear_sine", {}},
      {"paper_linear_noise", {{"steps", "600"}}},
      {"paper_linear_noise", {{"steps", "600"}, {"predictor.type", "oracle"}}},
      {"paper_robot_inaccurate_sine", {}},
      {"paper_robot_inaccurate_sine", {{"predictor.type", "oracle"}}},
  };
  return all;
}

std::string name_of(const Case& c) {
  std::string name = c.scenario;
  for (const auto& o : c.overrides) name += " " + o.path + "=" + o.value;
  return name;
}

}  // namespace

TEST_CASE("a controller cloned at k = 150 steps on exactly as the original, and stepping it leaves the original alone",
          "[state]") {
  for (const Case& c : cases()) {
    INFO(name_of(c));
    Loop whole(c);
    const long steps = whole.scenario.steps;
    const auto expected = whole.run_to(steps);  // never cloned

    Loop original(c);
    const auto head = original.run_to(150);
    auto copy = original.controller->clone();
    REQUIRE(copy);
    Loop clone(original, std::move(copy));
    // The clone first, to the end: were any state shared, the original's rest of the run would differ.
    const auto clone_tail = clone.run_to(steps);
    const auto original_tail = original.run_to(steps);
    std::vector<std::uint64_t> original_run = head, clone_run = head;
    original_run.insert(original_run.end(), original_tail.begin(), original_tail.end());
    clone_run.insert(clone_run.end(), clone_tail.begin(), clone_tail.end());
    CHECK(clone_tail.size() == original_tail.size());
    CHECK(original_run == expected);
    CHECK(clone_run == expected);
  }
}

TEST_CASE("a controller cloned with its host functions replaced calls the replacements, and steps on as the original",
          "[state]") {
  // The rules ask the operator most samples: bounds of +-0.5, bound_action 2, an operator who keeps the bound.
  const Case asking{"paper_linear_sine",
                    {{"controller.parameters.eps", "1e-9"},
                     {"controller.parameters.bound_action", "2"},
                     {"controller.parameters.b0", "0.5"},
                     {"controller.parameters.a0", "-0.5"},
                     {"controller.operator", "{factor: 1}"}}};
  Loop original(asking);
  original.run_to(150);
  long calls = 0;
  const double factor = original.scenario.operator_factor;  // the original's function, counted
  auto copy = original.controller->clone({{"ask_operator", [&calls, factor](const double* a, int) {
                                             ++calls;
                                             return a[2] * factor;
                                           }}});
  REQUIRE(copy);
  Loop clone(original, std::move(copy));
  const long steps = original.scenario.steps;
  const auto clone_tail = clone.run_to(steps);
  CHECK(calls > 0);
  const long clone_calls = calls;
  CHECK(original.run_to(steps) == clone_tail);
  CHECK(calls == clone_calls);  // the original still calls its own
  CHECK_FALSE(original.controller->clone({{"nonesuch", [](const double*, int) { return 0.0; }}}));
}

TEST_CASE("a cloned controller steps without allocating, like the original", "[state][allocation]") {
  Loop original(cases()[0]);
  original.run_to(150);
  auto copy = original.controller->clone();
  REQUIRE(copy);
  Loop clone(original, std::move(copy));
  clone.run_to(151);  // the loop's own vectors: its first samples allocate them
  std::vector<double> xd(1), target(1), r(1), y(1);
  std::size_t allocations = 0;
  {
    alloc_counter::Scope scope;
    for (long k = 151; k < 400; ++k) {
      clone.scenario.subsystem->measure(*clone.plant, y.data());
      xd[0] = clone.scenario.trajectory->value(0, k);
      target[0] = clone.scenario.trajectory->value(0, k + 1);
      clone.controller->step({k, y.data(), xd.data(), target.data()}, r.data());
      clone.scenario.subsystem->step(*clone.plant, r.data());
    }
    allocations = scope.allocations();
  }
  CHECK(allocations == 0);
  CHECK(clone.controller->last_run_status() == kbc::RunStatus::finished);
}

TEST_CASE("a controller's state saved at k = 150 and loaded into a fresh controller steps on exactly as the original",
          "[state]") {
  for (const Case& c : cases()) {
    INFO(name_of(c));
    Loop original(c);
    original.run_to(150);
    kbc::StateWriter out;
    original.controller->save_state(out);
    REQUIRE(out.ok());
    REQUIRE(original.plant->save(out));

    Loop fresh(c);
    kbc::StateReader in(out.data().data(), out.data().size());
    REQUIRE(fresh.controller->load_state(in));
    REQUIRE(fresh.plant->load(in));
    INFO(in.error());
    CHECK(in.at_end());
    fresh.k = 150;
    fresh.track();
    const long steps = original.scenario.steps;
    CHECK(fresh.run_to(steps) == original.run_to(steps));
  }
}

TEST_CASE("a controller's state does not load into a controller of another rule base or another predictor", "[state]") {
  Loop sine(cases()[0]);
  sine.run_to(50);
  kbc::StateWriter out;
  sine.controller->save_state(out);
  REQUIRE(out.ok());
  Loop arm(cases()[3]);
  kbc::StateReader in(out.data().data(), out.data().size());
  CHECK_FALSE(arm.controller->load_state(in));
  CHECK_FALSE(in.error().empty());
  for (std::size_t cut : {std::size_t{0}, std::size_t{7}, out.data().size() / 2, out.data().size() - 1}) {
    Loop fresh(cases()[0]);
    kbc::StateReader truncated(out.data().data(), cut);
    INFO("cut at " << cut);
    CHECK_FALSE(fresh.controller->load_state(truncated));
  }
}

TEST_CASE("a controller's state does not load into one whose predictor has other options", "[state]") {
  Loop noise({"paper_linear_noise", {{"steps", "300"}}});
  noise.run_to(150);
  kbc::StateWriter out;
  noise.controller->save_state(out);
  REQUIRE(out.ok());
  // The same sizes of state, other behaviour: each used to load, and the loop then stepped otherwise.
  for (const char* option : {"predictor.horizon=2", "predictor.iteration=eq6", "predictor.forgetting=0.9",
                             "predictor.warmup=50", "predictor.trust=naive"}) {
    const std::string text = option;
    const auto eq = text.find('=');
    INFO(option);
    Loop other({"paper_linear_noise", {{"steps", "300"}, {text.substr(0, eq), text.substr(eq + 1)}}});
    kbc::StateReader in(out.data().data(), out.data().size());
    CHECK_FALSE(other.controller->load_state(in));
    CHECK(in.error().find("predictor configured otherwise") != std::string::npos);
  }
  Loop same({"paper_linear_noise", {{"steps", "300"}}});
  kbc::StateReader in(out.data().data(), out.data().size());
  CHECK(same.controller->load_state(in));
}

TEST_CASE("an engine's copy calls its own copy of each bound function and keeps its own facts", "[state][engine]") {
  const std::string text = R"yaml(
kbc: 1
name: copy
templates:
  counter: {n: 0, calls: 0}
functions:
  tick: {args: 0}
rules:
  - name: count
    match: {c: counter}
    if: c.n < 3
    then:
      - set: {c.n: c.n + 1, c.calls: tick()}
)yaml";
  auto rules = engine_test::load_rules(text);
  kbc::Engine engine(rules);
  engine.bind_function("tick", [calls = 0](const double*, int) mutable { return static_cast<double>(++calls); });
  const kbc::FactId fact = engine.assert_fact(0);
  engine.run();
  REQUIRE(engine.slot(fact, 0) == 3);
  REQUIRE(engine.slot(fact, 1) == 3);
  kbc::Engine copy(engine);
  copy.set_slot(fact, 0, 0);
  copy.run();
  CHECK(copy.slot(fact, 1) == 6);    // its own copy of the function, which had counted 3 calls
  CHECK(engine.slot(fact, 0) == 3);  // the original's fact untouched
  engine.set_slot(fact, 0, 1);
  engine.run();
  CHECK(engine.slot(fact, 1) == 5);  // the original's function never saw the copy's calls
  CHECK(copy.firing_count(0) == 6);
  CHECK(engine.firing_count(0) == 5);
}

namespace {
// What kbc run --out writes of a report: summary.json and trace.csv, side by side.
std::string outputs(const kbc::sim::RunReport& report) {
  std::ostringstream out;
  out << kbc::sim::summary_json(report) << "\n";
  kbc::sim::write_trace_csv(out, report);
  return out.str();
}
}  // namespace

TEST_CASE(
    "a run stopped at a checkpoint at k = 150 and resumed from its file gives the same summary and trace, bit "
    "for bit, as the run never stopped",
    "[state][checkpoint]") {
  const std::string dir = "/tmp/kbc_test_state_" + std::to_string(::getpid());
  REQUIRE(std::system(("mkdir -p " + dir).c_str()) == 0);
  for (const Case& c : cases()) {
    INFO(name_of(c));
    kbc::Diagnostics diagnostics;
    auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/" + c.scenario + ".yaml",
                                            c.overrides, diagnostics);
    REQUIRE(scenario);
    const auto whole = kbc::sim::run_scenario(*scenario, {}, diagnostics);
    REQUIRE(whole);

    const kbc::sim::CheckpointKey key{kbc::rule_base_fingerprint(*scenario->rules), 42};
    const std::string path = dir + "/run.ckpt";
    kbc::sim::RunOptions first;
    std::string error;
    first.checkpoint = [&](const kbc::sim::RunSnapshot& snapshot) {
      if (snapshot.cursor.next < 150) return true;
      const auto contents = kbc::sim::checkpoint_contents(key, snapshot, error);
      REQUIRE(contents);
      std::ofstream(path, std::ios::binary) << *contents;
      return false;  // the run stops here, as if killed
    };
    const auto stopped = kbc::sim::run_scenario(*scenario, first, diagnostics);
    REQUIRE(stopped);
    CHECK(outputs(*stopped) != outputs(*whole));

    const auto checkpoint = kbc::sim::read_checkpoint(path, key, scenario->steps, diagnostics);
    INFO(diagnostics.format());
    REQUIRE(checkpoint);
    CHECK(checkpoint->sample == 150);
    kbc::sim::RunOptions second;
    second.resume = [&](kbc::sim::RunSnapshot& snapshot, kbc::Diagnostics& d) {
      return kbc::sim::restore_checkpoint(*checkpoint, snapshot, d);
    };
    const auto resumed = kbc::sim::run_scenario(*scenario, second, diagnostics);
    REQUIRE(resumed);
    CHECK(outputs(*resumed) == outputs(*whole));
  }
  std::system(("rm -rf " + dir).c_str());
}
