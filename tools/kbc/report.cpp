// Summary and trace output (see report.hpp).
#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace kbc {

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
      out << "eq. (10) on " << s.name << ": |e_p| - eps <= |e_t| <= |e_p| + eps held in " << fixed(100 * s.error_bound.held_fraction, "%.2f")
          << "% of " << s.error_bound.samples << " searched samples (" << fixed(100 * s.error_bound.held_fraction_converged, "%.2f")
          << "% of the " << s.error_bound.converged << " that ended within eps; worst violation " << fixed(s.error_bound.worst_violation, "%.3g")
          << "); RMS e_p " << fixed(s.error_bound.rms_prediction_error, "%.4g") << ", RMS e_t " << fixed(s.error_bound.rms_tracking_error, "%.4g") << "\n";
  for (const auto& o : report.fault_outcomes)
    out << "fault " << o.spec.kind << " on " << report.axes[o.axis].name << " at k = " << o.spec.from << ".." << o.spec.to - 1
        << ": recovered " << (o.samples_to_recover < 0 ? std::string("never") : std::to_string(o.samples_to_recover) + " samples after it ended")
        << "; MS over it " << fixed(o.ms_kbc) << " (servo alone " << fixed(o.ms_baseline) << ")\n";
  out << "timeouts " << (report.counters.count("timeouts") ? report.counters.at("timeouts") : 0) << ", bound hits "
      << (report.counters.count("bound_hits") ? report.counters.at("bound_hits") : 0) << ", passed through "
      << report.passthrough_samples << " axis-samples"
      << (report.operator_requests ? ", operator asked " + std::to_string(report.operator_requests) + " times" : "") << "\n";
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
    if (std::isfinite(imp)) a["improvement"] = imp; else a["improvement"] = nullptr;
    a["warmup_samples"] = s.warmup_samples;
    a["ms_kbc_after_warmup"] = s.ms_kbc_after_warmup;
    a["max_augment_change"] = s.max_abs_augment_change;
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
  j["fault_outcomes"] = nlohmann::ordered_json::array();
  for (const auto& o : report.fault_outcomes)
    j["fault_outcomes"].push_back({{"kind", to_string(o.spec.kind)}, {"axis", report.axes[o.axis].name}, {"from", o.spec.from},
                                   {"to", o.spec.to}, {"recovered_at", o.recovered_at},
                                   {"samples_to_recover", o.samples_to_recover}, {"ms_kbc", o.ms_kbc},
                                   {"ms_baseline", o.ms_baseline}});
  return j.dump(2);
}

void write_trace_csv(std::ostream& out, const RunReport& report) {
  out << "k,axis,desired,reference,output,baseline_output,iterations,augment,predicted_error,passed_through,firings,fault,"
         "measured,gain,trusted\n";
  for (long k = 0; k <= report.steps; ++k) {
    for (const auto& s : report.axes) {
      const bool last = k == report.steps;
      out << k << ',' << s.name << ',' << fixed(s.desired[k], "%.17g") << ','
          << (last ? "" : fixed(s.reference[k], "%.17g")) << ',' << fixed(s.output[k], "%.17g") << ','
          << fixed(s.baseline_output[k], "%.17g") << ',' << (last ? "" : std::to_string(s.iterations[k])) << ','
          << (last ? "" : fixed(s.augment[k], "%.17g")) << ',' << (last ? "" : fixed(s.predicted_error[k], "%.17g"))
          << ',' << (last ? "" : std::to_string(static_cast<int>(s.passed_through[k]))) << ','
          << (last ? "" : std::to_string(report.firings[k])) << ','
          << (last || s.faults.empty() ? "" : to_string(s.faults[k])) << ',' << (last ? "" : fixed(s.measured[k], "%.17g"))
          << ',' << (last ? "" : fixed(s.gain[k], "%.17g")) << ','
          << (last ? "" : std::to_string(static_cast<int>(s.trusted[k]))) << '\n';
    }
  }
}

}  // namespace kbc
