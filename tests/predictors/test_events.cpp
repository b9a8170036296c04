// ControllerEvents: the host's listeners get a step's firings (in order, as the trace has them) and its
// faults after the step, with bounded work and no allocation.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "kbc/control/events.hpp"
#include "kbc/plants/arx_servo.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "paper_loop.hpp"

namespace {

std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

// Counts what it is told; its storage is reserved up front, so that delivering allocates nothing.
struct CountingListener final : kbc::ControllerListener {
  std::vector<int> rules;  // the rules of the current step's firings
  std::vector<std::pair<long, kbc::Fault>> faults;
  long steps = 0, firings = 0;
  kbc::StepStatus last = kbc::StepStatus::ok;
  CountingListener() {
    rules.reserve(4096);
    faults.reserve(64);
  }
  void rule_fired(const kbc::Controller&, long, const kbc::Firing& firing) override {
    rules.push_back(firing.rule);
    ++firings;
  }
  void fault(const kbc::Controller&, long k, int, kbc::Fault fault) override { faults.emplace_back(k, fault); }
  void step_done(const kbc::Controller&, long, kbc::StepStatus status) override {
    ++steps;
    last = status;
  }
};

}  // namespace

TEST_CASE("listeners get each step's firings and faults after the step, without allocation", "[events]") {
  kbc::Diagnostics d;
  auto rules = kbc::RuleBase::load_file(source("rules/paper.yaml"), d);
  REQUIRE(rules);
  kbc::SelfTuningOptions predictor_options;
  auto predictor = std::make_shared<kbc::SelfTuningPredictor>(1, predictor_options);
  kbc::ControllerOptions options;
  options.functions.emplace_back("ask_operator", [](const double* args, int) { return 2 * args[2]; });
  auto controller = kbc::Controller::create(rules, predictor, 1, rules->default_parameters(), options, d);
  INFO(d.format());
  REQUIRE(controller);
  kbc::ControllerEvents events(*controller);
  CHECK(controller->engine().trace().enabled());
  CountingListener listener, second;
  events.add(listener);
  events.add(second);
  const kbc::ArxServo plant(paper_loop());
  auto state = plant.make_state();
  std::size_t allocations = 0;
  long fired = 0;
  for (long k = 0; k < 200; ++k) {
    double y = 0, xr = 0;
    plant.measure(*state, &y);
    if (k == 120) y = std::nan("");  // a bad measurement: the measurement fault
    const double t = static_cast<double>(k), xd = 20 * std::sin(2 * M_PI * t / 60),
                 target = 20 * std::sin(2 * M_PI * (t + 1) / 60);
    const kbc::StepStatus status = controller->step({k, &y, &xd, &target}, &xr);
    listener.rules.clear();
    {
      alloc_counter::Scope counting;
      events.deliver(k, status);
      allocations += counting.allocations();
    }
    REQUIRE(static_cast<int>(listener.rules.size()) == controller->last_firings());
    const auto& trace = controller->engine().trace().firings();
    for (std::size_t i = 0; i < trace.size(); ++i) CHECK(listener.rules[i] == trace[i].rule);
    CHECK(listener.last == status);
    fired += controller->last_firings();
    plant.step(*state, &xr);
  }
  CHECK(allocations == 0);
  CHECK(listener.steps == 200);
  CHECK(listener.firings == fired);
  CHECK(fired > 200);
  CHECK(second.firings == listener.firings);  // every listener, in the order added
  REQUIRE(!listener.faults.empty());          // the bad measurement's sample first; none before it
  CHECK(listener.faults[0] == std::make_pair(120L, kbc::Fault::measurement));
  CHECK(events.dropped() == 0);
  events.remove(second);
  CHECK(events.listeners() == 1);
}
