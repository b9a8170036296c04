// Summary and trace output (see report.hpp).
#include "kbc/sim/report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "kbc/sim/recovery.hpp"
#include "kbc/sim/run_checks.hpp"

namespace kbc::sim {

namespace {
std::string fixed(double v, const char* format = "%.6g") {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
double improvement(const AxisSeries& s) { return s.ms_kbc > 0 ? s.ms_baseline / s.ms_kbc : INFINITY; }
}  // namespace

void print_summary_table(std::ostream& out, const RunReport& report) {
  out << "scenario " << report.scenario << ": " << report.steps << " steps, predictor " << report.predictor << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-6s %14s %14s %14s %20s\n", "axis", "MS baseline", "MS kbc", "improvement",
                "MS after warm-up");
  out << line;
  for (const auto& s : report.axes) {
    const std::string after = fixed(s.ms_kbc_after_warmup) + " (" + std::to_string(s.warmup_samples) + ")";
    std::snprintf(line, sizeof line, "%-6s %14s %14s %14s %20s\n", s.name.c_str(), fixed(s.ms_baseline).c_str(),
                  fixed(s.ms_kbc).c_str(), fixed(improvement(s), "%.4g").c_str(), after.c_str());
    out << line;
  }
  out << "iterations per sample: mean " << fixed(report.iterations_mean, "%.3f") << ", max " << report.iterations_max
      << "; firings per sample: mean " << fixed(report.firings_mean, "%.3f") << ", max " << report.firings_max
      << "; predictions per sample: " << fixed(report.predictions_mean, "%.3f") << "\n";
  for (const auto& s : report.axes)
    if (s.error_bound.samples > 0)
      out << "eq. (10) on " << s.name << ": |e_p| - eps <= |e_t| <= |e_p| + eps held in "
          << fixed(100 * s.error_bound.held_fraction, "%.2f") << "% of " << s.error_bound.samples
          << " searched samples (" << fixed(100 * s.error_bound.held_fraction_converged, "%.2f") << "% of the "
          << s.error_bound.converged << " that ended within eps; worst violation "
          << fixed(s.error_bound.worst_violation, "%.3g") << "); RMS e_p "
          << fixed(s.error_bound.rms_prediction_error, "%.4g") << ", RMS e_t "
          << fixed(s.error_bound.rms_tracking_error, "%.4g") << "\n";
  if (report.plant_fault.sample >= 0) {
    std::string names;
    for (int a : report.plant_fault.axes) names += (names.empty() ? "" : ", ") + report.axes[a].name;
    out << "fault: the plant's output on " << names
        << " was not finite (or beyond +-1e100) at k = " << report.plant_fault.sample
        << "; the controlled run stopped there, and its MS are over k = 1.." << report.plant_fault.sample - 1 << "\n";
  }
  for (const auto& o : report.fault_outcomes) {
    auto after = [](long n) { return std::to_string(n) + (n == 1 ? " sample" : " samples") + " after it ended"; };
    out << "fault " << o.spec.kind << " on " << report.axes[o.axis].name << " at k = " << o.spec.from << ".."
        << o.spec.to - 1 << ": recovered (|X - Xd| within " << fixed(o.recovery_threshold, "%.4g") << " for "
        << recovery_window << " samples) "
        << (o.samples_to_recover < 0 ? std::string("never") : after(o.samples_to_recover)) << ", searched again "
        << (o.samples_to_resume < 0 ? std::string("never") : after(o.samples_to_resume)) << "; MS over it "
        << fixed(o.ms_kbc) << " (servo alone " << fixed(o.ms_baseline) << ")\n";
  }
  // Every count of what went wrong, also when it is 0: a run that went wrong must not look normal.
  const PassthroughBreakdown passed = passthrough_breakdown(report);
  out << "passed through " << report.passthrough_samples << " axis-samples: " << passed.warmup
      << " in the predictor's warm-up, " << passed.fault << " with a fault, " << passed.untrusted
      << " after warm-up with the predictor not trusted\n";
  out << "firing cap or time budget hit on " << report.firing_cap_samples << " samples, engine faults on "
      << report.fault_samples << " samples; faults (axis-samples): ";
  if (report.fault_counts.empty()) out << "none";
  for (auto it = report.fault_counts.begin(); it != report.fault_counts.end(); ++it)
    out << (it == report.fault_counts.begin() ? "" : ", ") << it->first << " " << it->second;
  out << "\nrule counters: ";
  if (report.counters.empty()) out << "none";
  for (auto it = report.counters.begin(); it != report.counters.end(); ++it)
    out << (it == report.counters.begin() ? "" : ", ") << it->first << " " << it->second;
  out << "; operator asked " << report.operator_requests << " times\n";
}

std::string summary_json(const RunReport& report) {
  nlohmann::ordered_json j;
  j["scenario"] = report.scenario;
  j["steps"] = report.steps;
  j["predictor"] = report.predictor;
  j["axes"] = nlohmann::ordered_json::array();
  for (const auto& s : report.axes) {
    nlohmann::ordered_json a;
    a["name"] = s.name;
    a["ms_baseline"] = s.ms_baseline;
    a["ms_kbc"] = s.ms_kbc;
    const double imp = improvement(s);
    if (std::isfinite(imp)) a["improvement"] = imp;
    else a["improvement"] = nullptr;
    a["warmup_samples"] = s.warmup_samples;
    a["ms_kbc_after_warmup"] = s.ms_kbc_after_warmup;
    a["max_augment_change"] = s.max_abs_augment_change;
    a["augmented_samples"] = s.augmented_samples;
    a["error_bound_eq10"] = {{"samples", s.error_bound.samples},
                             {"converged", s.error_bound.converged},
                             {"held_fraction", s.error_bound.held_fraction},
                             {"held_fraction_converged", s.error_bound.held_fraction_converged},
                             {"worst_violation", s.error_bound.worst_violation},
                             {"rms_prediction_error", s.error_bound.rms_prediction_error},
                             {"rms_tracking_error", s.error_bound.rms_tracking_error}};
    j["axes"].push_back(a);
  }
  j["iterations_per_step"] = {{"mean", report.iterations_mean}, {"max", report.iterations_max}};
  j["firings_per_step"] = {{"mean", report.firings_mean}, {"max", report.firings_max}};
  j["predictions_per_step"] = report.predictions_mean;
  j["rules_fired"] = nlohmann::ordered_json::object();
  for (const auto& [name, count] : report.rules_fired) j["rules_fired"][name] = count;
  auto counter = [&](const char* name) { return report.counters.count(name) ? report.counters.at(name) : 0; };
  j["timeouts"] = counter("timeouts");
  j["bound_hits"] = counter("bound_hits");
  j["counters"] = report.counters;
  j["passthrough_samples"] = report.passthrough_samples;
  j["firing_cap_samples"] = report.firing_cap_samples;
  j["fault_samples"] = report.fault_samples;
  j["operator_requests"] = report.operator_requests;
  j["faults"] = report.fault_counts;
  if (report.plant_fault.sample >= 0) {  // the controlled run stopped there
    nlohmann::ordered_json axes = nlohmann::ordered_json::array();
    for (int a : report.plant_fault.axes) axes.push_back(report.axes[a].name);
    j["plant_fault"] = {{"sample", report.plant_fault.sample}, {"axes", axes}};
  }
  j["fault_outcomes"] = nlohmann::ordered_json::array();
  for (const auto& o : report.fault_outcomes)
    j["fault_outcomes"].push_back({{"kind", to_string(o.spec.kind)},
                                   {"axis", report.axes[o.axis].name},
                                   {"from", o.spec.from},
                                   {"to", o.spec.to},
                                   {"recovered_at", o.recovered_at},
                                   {"samples_to_recover", o.samples_to_recover},
                                   {"recovery_threshold", o.recovery_threshold},
                                   {"search_resumed_at", o.search_resumed_at},
                                   {"samples_to_resume", o.samples_to_resume},
                                   {"ms_kbc", o.ms_kbc},
                                   {"ms_baseline", o.ms_baseline}});
  j["warnings"] = run_warnings(report);  // what kbc run prints as `kbc: warning:` lines (run_checks.hpp)
  return j.dump(2);
}

namespace {
// An axis name as one CSV field of one row: control characters (a newline would start a row) become spaces,
// and a name with a comma or a quote is quoted, its quotes doubled (RFC 4180, which gnuplot reads).
std::string csv_field(const std::string& text) {
  std::string field;
  bool quote = false;
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) c = ' ';
    quote = quote || c == ',' || c == '"';
    field += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return quote ? '"' + field + '"' : field;
}
}  // namespace

void write_trace_csv(std::ostream& out, const RunReport& report) {
  out << "k,axis,desired,reference,output,baseline_output,iterations,augment,predicted_error,passed_through,firings,"
         "fault,"
         "measured,gain,trusted,supervision,servo_alone,reading_offset\n";
  for (long k = 0; k <= report.steps; ++k) {
    for (const auto& s : report.axes) {
      const bool last = k == report.steps;
      out << k << ',' << csv_field(s.name) << ',' << fixed(s.desired[k], "%.17g") << ','
          << (last ? "" : fixed(s.reference[k], "%.17g")) << ',' << fixed(s.output[k], "%.17g") << ','
          << fixed(s.baseline_output[k], "%.17g") << ',' << (last ? "" : std::to_string(s.iterations[k])) << ','
          << (last ? "" : fixed(s.augment[k], "%.17g")) << ',' << (last ? "" : fixed(s.predicted_error[k], "%.17g"))
          << ',' << (last ? "" : std::to_string(static_cast<int>(s.passed_through[k]))) << ','
          << (last ? "" : std::to_string(report.firings[k])) << ','
          << (last || s.faults.empty() ? "" : to_string(s.faults[k])) << ','
          << (last ? "" : fixed(s.measured[k], "%.17g")) << ',' << (last ? "" : fixed(s.gain[k], "%.17g")) << ','
          << (last ? "" : std::to_string(static_cast<int>(s.trusted[k]))) << ','
          << (last ? "" : std::to_string(s.supervision[k])) << ',' << (last ? "" : fixed(s.servo_alone[k], "%.17g"))
          << ',' << (last ? "" : fixed(s.reading_offset[k], "%.17g")) << '\n';
    }
  }
}

}  // namespace kbc::sim
