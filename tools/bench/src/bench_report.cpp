// kbc bench's report (bench.hpp): the JSON, the text table, and the problems --check reports.
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "bench.hpp"

namespace kbc::bench {

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}
// {"median": .., "p99": .., "p99_9": .., "max": .., "mean": .., "over_10us": .., "over_50us": ..}
std::string percentiles_json(const Percentiles& p) {
  std::ostringstream o;
  o << "{\"median\": " << num(p.median) << ", \"p99\": " << num(p.p99) << ", \"p99_9\": " << num(p.p999)
    << ", \"max\": " << num(p.max) << ", \"mean\": " << num(p.mean) << ", \"over_10us\": " << p.over_10us
    << ", \"over_50us\": " << p.over_50us << "}";
  return o.str();
}
void loop_json(std::ostream& o, const LoopFigures& f, const char* indent) {
  o << "{\n"
    << indent << "  \"us_per_step\": " << percentiles_json(f.us_per_step) << ",\n"
    << indent << "  \"allocations_per_step\": " << num(f.allocations_per_step) << ",\n"
    << indent << "  \"allocations\": " << f.allocations << ",\n"
    << indent << "  \"iterations_per_step\": " << num(f.iterations_per_step) << ",\n"
    << indent << "  \"iterations_max\": " << f.iterations_max << ",\n"
    << indent << "  \"firings_per_step\": " << num(f.firings_per_step) << ",\n"
    << indent << "  \"firings_max\": " << f.firings_max << ",\n"
    << indent << "  \"predictions_per_step\": " << num(f.predictions_per_step) << "\n"
    << indent << "}";
}
// "realtime": null without --realtime, else what took effect.
void realtime_json(std::ostream& o, const RealtimeFigures& rt) {
  if (!rt.requested) {
    o << "  \"realtime\": null,\n";
    return;
  }
  auto optional = [](const std::optional<long>& v) { return v ? std::to_string(*v) : std::string("null"); };
  o << "  \"realtime\": {\"mlockall\": " << (rt.mlockall ? "true" : "false")
    << ", \"sched_fifo\": " << (rt.sched_fifo ? "true" : "false") << ", \"priority\": " << rt.priority
    << ", \"cpu\": " << rt.cpu << ", \"stack_prefault_kib\": " << rt.stack_prefault_kib
    << ", \"busy_us\": " << rt.busy_us << ", \"pause_us\": " << rt.pause_us << ", \"pauses\": " << rt.pauses
    << ", \"involuntary_switches\": " << rt.involuntary_switches << ", \"minor_faults\": " << rt.minor_faults
    << ", \"major_faults\": " << rt.major_faults << ", \"sched_rt_runtime_us\": " << optional(rt.rt_runtime_us)
    << ", \"sched_rt_period_us\": " << optional(rt.rt_period_us) << ", \"warnings\": [";
  for (std::size_t i = 0; i < rt.warnings.size(); ++i) o << (i ? ", " : "") << quoted(rt.warnings[i]);
  o << "]},\n";
}
}  // namespace

std::string bench_json(const BenchReport& r) {
  std::ostringstream o;
  const LoopFigures& e = r.engine;
  o << "{\n"
    << "  \"scenario\": " << quoted(r.scenario) << ",\n"
    << "  \"rule_file\": " << quoted(r.rule_file) << ",\n"
    << "  \"predictor\": " << quoted(r.predictor) << ",\n"
    << "  \"axes\": " << r.axes << ",\n"
    << "  \"rules\": " << r.rules << ",\n"
    << "  \"irrelevant_rules\": " << r.irrelevant_rules << ",\n"
    << "  \"compiled_rules\": " << (r.compiled_rules.empty() ? std::string("null") : quoted(r.compiled_rules)) << ",\n"
    << "  \"steps\": " << r.steps << ",\n"
    << "  \"warmup\": " << r.warmup << ",\n"
    << "  \"measured_steps\": " << r.measured << ",\n"
    << "  \"us_per_step\": " << percentiles_json(e.us_per_step) << ",\n"
    << "  \"allocations_per_step\": " << num(e.allocations_per_step) << ",\n"
    << "  \"allocations\": " << e.allocations << ",\n"
    << "  \"allocations_counted\": " << (r.allocations_counted ? "true" : "false") << ",\n"
    << "  \"iterations_per_step\": " << num(e.iterations_per_step) << ",\n"
    << "  \"iterations_max\": " << e.iterations_max << ",\n"
    << "  \"firings_per_step\": " << num(e.firings_per_step) << ",\n"
    << "  \"firings_max\": " << e.firings_max << ",\n"
    << "  \"predictions_per_step\": " << num(e.predictions_per_step) << ",\n"
    << "  \"bounds\": {\"iterations_per_axis\": " << r.iteration_bound << ", \"firings_per_axis\": " << r.firing_bound
    << "},\n"
    << "  \"firing_cap_samples\": " << r.firing_cap_samples << ",\n"
    << "  \"fault_samples\": " << r.fault_samples << ",\n";
  if (r.has_hand_written) {
    o << "  \"hand_written\": ";
    loop_json(o, r.hand_written, "  ");
    o << ",\n"
      << "  \"ratio_to_hand_written\": " << num(r.ratio_median) << ",\n"
      << "  \"ratio_of_means\": " << num(r.ratio_mean) << ",\n"
      << "  \"agreement\": {\"max_reference_difference\": " << num(r.max_reference_difference)
      << ", \"reference_mismatches\": " << r.reference_mismatches << ", \"count_mismatches\": " << r.firing_mismatches
      << "},\n";
  } else {
    o << "  \"hand_written\": null,\n  \"hand_written_absent\": " << quoted(r.hand_written_absent) << ",\n"
      << "  \"ratio_to_hand_written\": null,\n";
  }
  if (r.has_plain)
    o << "  \"without_irrelevant_rules\": {\"us_per_step\": {\"median\": " << num(r.plain.us_per_step.median)
      << ", \"p99\": " << num(r.plain.us_per_step.p99) << ", \"max\": " << num(r.plain.us_per_step.max)
      << ", \"mean\": " << num(r.plain.us_per_step.mean) << "}, \"allocations\": " << r.plain.allocations
      << ", \"reference_mismatches\": " << r.plain_mismatches << "},\n"
      << "  \"ratio_to_without_irrelevant_rules\": " << num(r.ratio_to_plain) << ",\n";
  if (r.has_machine_floor)
    o << "  \"machine_floor\": {\"us_per_step\": " << percentiles_json(r.machine_floor)
      << ", \"allocations\": " << r.machine_floor_allocations
      << ", \"work\": \"200 dependent multiply-adds on a volatile, timed in the same loop\"},\n";
  else o << "  \"machine_floor\": null,\n";
  realtime_json(o, r.realtime);
  o << "  \"load_ms\": " << num(r.load_ms) << ",\n"
    << "  \"load_cpu_ms\": " << num(r.load_cpu_ms) << ",\n";
  if (r.runner_steps > 0)
    o << "  \"runner\": {\"steps\": " << r.runner_steps << ", \"seconds\": " << num(r.runner_seconds)
      << ", \"samples_per_second\": " << num(r.runner_samples_per_second) << "}\n";
  else o << "  \"runner\": null\n";
  o << "}";
  return o.str();
}

void print_bench_table(std::ostream& out, const BenchReport& r) {
  out << "scenario " << r.scenario << " (" << r.predictor << " predictor, " << r.axes << " axis"
      << (r.axes > 1 ? "es" : "") << ", " << r.rules << " rules";
  if (r.irrelevant_rules) out << " of which " << r.irrelevant_rules << " irrelevant";
  out << "), " << r.measured << " steps measured after " << r.warmup << " of warm-up\n";
  out << (r.compiled_rules.empty() ? std::string("rules interpreted")
                                   : "rules compiled into kbc (" + r.compiled_rules + ")")
      << "\n\n";
  out << std::fixed << std::setprecision(3);
  auto row = [&](const char* name, const LoopFigures& f) {
    out << std::left << std::setw(14) << name << std::right << std::setw(10) << f.us_per_step.median << std::setw(10)
        << f.us_per_step.p99 << std::setw(10) << f.us_per_step.max << std::setw(10) << f.us_per_step.mean
        << std::setw(12) << f.allocations_per_step << std::setw(12) << f.iterations_per_step << std::setw(10)
        << f.firings_per_step << "\n";
  };
  out << std::left << std::setw(14) << "loop" << std::right << std::setw(10) << "median" << std::setw(10) << "p99"
      << std::setw(10) << "max" << std::setw(10) << "mean" << std::setw(12) << "allocs/step" << std::setw(12)
      << "iter/step" << std::setw(10) << "fire/step"
      << "\n";
  out << std::left << std::setw(14) << "" << std::right << std::setw(40) << "(us per control step)"
      << "\n";
  row("engine", r.engine);
  if (r.has_hand_written) {
    row("hand-written", r.hand_written);
    out << "\nratio engine / hand-written: " << std::setprecision(2) << r.ratio_median << " (medians), " << r.ratio_mean
        << " (means)\n";
    out << "agreement: max |r_engine - r_hand| = " << std::scientific << std::setprecision(2)
        << r.max_reference_difference << std::fixed << ", " << r.reference_mismatches << " reference and "
        << r.firing_mismatches << " count mismatches\n";
  } else {
    out << "\nno hand-written comparison: " << r.hand_written_absent << "\n";
  }
  if (r.has_machine_floor) {
    const Percentiles& f = r.machine_floor;
    out << std::fixed << std::setprecision(3) << "machine floor (200 multiply-adds, timed in the same loop): median "
        << f.median << ", p99 " << f.p99 << ", max " << f.max << " us; " << f.over_10us << " steps over 10 us, "
        << f.over_50us << " over 50 us (engine: " << r.engine.us_per_step.over_10us << " and "
        << r.engine.us_per_step.over_50us << ")\n";
  }
  if (r.has_plain)
    out << std::fixed << std::setprecision(3)
        << "without the irrelevant rules, side by side: " << r.plain.us_per_step.median
        << " us per step (median); ratio " << std::setprecision(2) << r.ratio_to_plain << ", " << r.plain_mismatches
        << " references differ\n";
  if (!r.allocations_counted) out << "(allocations not counted: no allocation hook in this binary)\n";
  if (r.realtime.requested)
    out << "realtime: mlockall " << (r.realtime.mlockall ? "on" : "off") << ", SCHED_FIFO "
        << (r.realtime.sched_fifo ? "priority " + std::to_string(r.realtime.priority) : std::string("off")) << ", CPU "
        << (r.realtime.cpu >= 0 ? std::to_string(r.realtime.cpu) : std::string("not pinned")) << ", "
        << r.realtime.pauses << " pauses of " << r.realtime.pause_us << " us; while measuring "
        << r.realtime.involuntary_switches << " preemptions, " << r.realtime.minor_faults << " minor and "
        << r.realtime.major_faults << " major page faults\n";
  out << std::setprecision(3) << "rule file loads in " << r.load_ms << " ms (median; " << r.load_cpu_ms
      << " ms of CPU)\n";
  if (r.runner_steps > 0)
    out << "scenario runner end to end: " << std::setprecision(0) << r.runner_samples_per_second << " samples/s ("
        << r.runner_steps << " steps in " << std::setprecision(4) << r.runner_seconds << " s)\n";
}

std::vector<std::string> check_counts(const BenchReport& r) {
  std::vector<std::string> problems;
  auto say = [&](const std::string& s) { problems.push_back(s); };
  if (!r.allocations_counted) say("allocations were not counted (no allocation hook)");
  if (r.engine.allocations != 0)
    say(std::to_string(r.engine.allocations) + " heap allocations in " + std::to_string(r.measured) +
        " control steps after warm-up (expected 0)");
  if (r.engine.iterations_max > r.iteration_bound * r.axes)
    say("a step took " + std::to_string(r.engine.iterations_max) + " iterations (bound " +
        std::to_string(r.iteration_bound * r.axes) + ")");
  if (r.engine.firings_max > r.firing_bound * r.axes)
    say("a step took " + std::to_string(r.engine.firings_max) + " firings (bound " +
        std::to_string(r.firing_bound * r.axes) + ")");
  if (r.firing_cap_samples || r.fault_samples)
    say(std::to_string(r.firing_cap_samples) + " samples hit the firing cap, " + std::to_string(r.fault_samples) +
        " faulted");
  if (r.has_plain && r.plain_mismatches)
    say(std::to_string(r.plain_mismatches) +
        " references differ from those of the rule base without the irrelevant rules");
  if (r.has_machine_floor && r.machine_floor_allocations)
    say(std::to_string(r.machine_floor_allocations) +
        " heap allocations counted in the machine floor's steps, "
        "which call nothing (expected 0: the counting is at fault)");
  if (r.has_plain && r.plain.allocations)
    say(std::to_string(r.plain.allocations) + " heap allocations in the rule base without the irrelevant rules");
  if (r.has_hand_written) {
    if (r.reference_mismatches)
      say(std::to_string(r.reference_mismatches) + " references differ from the hand-written search's");
    if (r.firing_mismatches)
      say(std::to_string(r.firing_mismatches) +
          " samples where firings, iterations or predictions differ from the "
          "hand-written search's");
  }
  return problems;
}

}  // namespace kbc::bench
