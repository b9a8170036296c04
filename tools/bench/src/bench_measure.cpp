// kbc bench's measuring loop (bench_measure.hpp).
#include "bench_measure.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "bench_realtime.hpp"
#include "bench_replicated.hpp"
#include "bench_stats.hpp"
#include "kbc/plants/arx_servo.hpp"

namespace kbc::bench {

void machine_floor_work() noexcept {
  volatile double x = 1;
  for (int i = 0; i < 200; ++i) x = x * 1.0000001 + 1e-9;
}

void measure(const Scenario& scenario, BenchLoops& loops, BenchReport& report) {
  const Subsystem* plant = loops.plant.get();
  Controller* controller = loops.controller.get();
  Controller* plain = loops.plain.get();
  HandWrittenController* hand = loops.hand.get();
  std::ofstream& dump = loops.dump;
  const int axes = plant->axes();
  const int base_axes = loops.base_axes;
  const Trajectory& xd = *scenario.trajectory;
  const int horizon = scenario.predictor.horizon;
  const long steps = scenario.steps;
  auto state = plant->make_state();
  track(controller->predictor_state(), state.get());
  if (const CompiledRuleBase* compiled = controller->engine().compiled()) report.compiled_rules = compiled->name;
  if (hand) track(hand->predictor_state(), state.get());
  if (plain) track(plain->predictor_state(), state.get());

  std::vector<double> y(axes), r_engine(axes), r_hand(axes), r_plain(axes), desired(axes), target(axes);
  std::vector<double> t_engine, t_hand, t_plain, t_floor;
  t_engine.reserve(steps);
  t_hand.reserve(steps);
  if (plain) t_plain.reserve(steps);
  if (loops.machine_floor) t_floor.reserve(steps);
  std::size_t alloc_plain = 0, alloc_floor = 0;
  long iterations_engine = 0, iterations_hand = 0, firings_engine = 0, firings_hand = 0;
  long predictions_engine = 0, predictions_hand = 0;
  std::size_t alloc_engine = 0, alloc_hand = 0;

  RealtimeSection realtime(report.realtime);  // with --realtime: locked, pinned, SCHED_FIFO until the loop ends
  for (long k = 0; k < steps; ++k) {
    plant->output(*state, y.data());
    for (int a = 0; a < axes; ++a) {
      desired[a] = xd.value(a % base_axes, k);
      target[a] = xd.value(a % base_axes, k + horizon);
    }
    const SampleInput input{k, y.data(), desired.data(), target.data()};
    const bool measured = k >= report.warmup;
    double us_engine = 0, us_hand = 0, us_plain = 0, us_floor = 0;
    StepStatus status = StepStatus::ok;
    // One loop's step, timed, with its heap allocations counted after warm-up.
    auto timed = [measured](auto&& step, double& us, std::size_t& allocations) {
      alloc_counter::Scope counting;
      const auto t0 = Clock::now();
      step();
      const auto t1 = Clock::now();
      us = microseconds(t0, t1);
      if (measured) allocations += counting.allocations();
    };
    auto engine_step = [&] {
      timed([&] { status = controller->step(input, r_engine.data()); }, us_engine, alloc_engine);
    };
    auto hand_step = [&] { timed([&] { hand->step(input, r_hand.data()); }, us_hand, alloc_hand); };
    auto plain_step = [&] { timed([&] { plain->step(input, r_plain.data()); }, us_plain, alloc_plain); };
    auto floor_step = [&] { timed([] { machine_floor_work(); }, us_floor, alloc_floor); };
    // Alternate which loop runs first, so that none always finds the caches warmed by another.
    if (k % 2 == 0) {
      engine_step();
      if (plain) plain_step();
      if (hand) hand_step();
      if (loops.machine_floor) floor_step();
    } else {
      if (loops.machine_floor) floor_step();
      if (hand) hand_step();
      if (plain) plain_step();
      engine_step();
    }
    if (measured && loops.machine_floor) t_floor.push_back(us_floor);
    if (plain) {
      for (int a = 0; a < axes; ++a)
        if (!(std::fabs(r_engine[a] - r_plain[a]) <= 1e-9 * (1 + std::fabs(r_engine[a])))) ++report.plain_mismatches;
      if (measured) t_plain.push_back(us_plain);
    }

    if (status == StepStatus::firing_cap) ++report.firing_cap_samples;
    if (status == StepStatus::fault) ++report.fault_samples;
    int it_e = 0, it_h = 0;
    for (int a = 0; a < axes; ++a) it_e += controller->report(a).iterations;
    if (hand) {
      for (int a = 0; a < axes; ++a) {
        it_h += hand->iterations(a);
        const double diff = std::fabs(r_engine[a] - r_hand[a]);
        report.max_reference_difference = std::max(report.max_reference_difference, std::isnan(diff) ? 1e300 : diff);
        if (!(diff <= 1e-9 * (1 + std::fabs(r_engine[a])))) ++report.reference_mismatches;
      }
      if (it_h != it_e || hand->last_firings() != controller->last_firings() ||
          hand->last_predictions() != controller->last_predictions())
        ++report.firing_mismatches;
    }
    if (measured) {
      t_engine.push_back(us_engine);
      iterations_engine += it_e;
      firings_engine += controller->last_firings();
      predictions_engine += controller->last_predictions();
      report.engine.iterations_max = std::max(report.engine.iterations_max, it_e);
      report.engine.firings_max = std::max(report.engine.firings_max, controller->last_firings());
      if (hand) {
        t_hand.push_back(us_hand);
        iterations_hand += it_h;
        firings_hand += hand->last_firings();
        predictions_hand += hand->last_predictions();
        report.hand_written.iterations_max = std::max(report.hand_written.iterations_max, it_h);
        report.hand_written.firings_max =
            std::max(report.hand_written.firings_max, static_cast<int>(hand->last_firings()));
      }
    }
    if (dump.is_open()) {
      const auto& s = static_cast<const ArxServoState&>(*state);
      dump << k << ' ' << s.y[0] << ' ' << s.y[1] << ' ' << s.u[0] << ' ' << s.u[1] << ' ' << desired[0] << ' '
           << target[0] << ' ' << r_engine[0] << ' ' << it_e << '\n';
    }
    plant->step(*state, r_engine.data());
    realtime.pace();
  }
  realtime.end();

  report.measured = static_cast<long>(t_engine.size());
  const double n = std::max<double>(1.0, static_cast<double>(report.measured));
  auto fill = [&](LoopFigures& f, std::vector<double>& times, std::size_t allocations, long it, long fi, long pr) {
    f.us_per_step = percentiles(times);
    f.allocations = allocations;
    f.allocations_per_step = static_cast<double>(allocations) / n;
    f.iterations_per_step = static_cast<double>(it) / n;
    f.firings_per_step = static_cast<double>(fi) / n;
    f.predictions_per_step = static_cast<double>(pr) / n;
  };
  fill(report.engine, t_engine, alloc_engine, iterations_engine, firings_engine, predictions_engine);
  if (plain) {
    report.plain.us_per_step = percentiles(t_plain);
    report.plain.allocations = alloc_plain;
    report.plain.allocations_per_step = static_cast<double>(alloc_plain) / n;
    report.ratio_to_plain = report.engine.us_per_step.median / report.plain.us_per_step.median;
  }
  if (loops.machine_floor) {
    report.has_machine_floor = true;
    report.machine_floor = percentiles(t_floor);
    report.machine_floor_allocations = alloc_floor;
  }
  if (hand) {
    fill(report.hand_written, t_hand, alloc_hand, iterations_hand, firings_hand, predictions_hand);
    report.ratio_median = report.engine.us_per_step.median / report.hand_written.us_per_step.median;
    report.ratio_mean = report.engine.us_per_step.mean / report.hand_written.us_per_step.mean;
  }
}

}  // namespace kbc::bench
