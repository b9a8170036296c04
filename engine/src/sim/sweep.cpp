// kbc sweep's grid, thread pool and tables (see sweep.hpp).
#include "kbc/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "kbc/sim/run_checks.hpp"
#include "kbc/sim/runner.hpp"

namespace kbc::sim {

namespace {

const std::string parameter_prefix = "controller.parameters.";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::optional<double> to_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string format(double v, const char* fmt = "%.12g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string exact(double v) { return std::isfinite(v) ? format(v, "%.17g") : ""; }

// Values of point `index`: the first axis varies slowest.
std::vector<std::string> values_of(const std::vector<GridAxis>& grid, std::size_t index) {
  std::vector<std::string> values(grid.size());
  for (std::size_t g = grid.size(); g-- > 0;) {
    values[g] = grid[g].values[index % grid[g].values.size()];
    index /= grid[g].values.size();
  }
  return values;
}

void run_point(const std::string& scenario_path, const std::vector<GridAxis>& grid, const SweepOptions& options,
               SweepPoint& point, std::string& scenario_name) {
  std::vector<Override> overrides = options.overrides;
  for (std::size_t g = 0; g < grid.size(); ++g) overrides.push_back(grid_override(grid[g], point.values[g]));
  Diagnostics diagnostics;
  auto scenario = load_scenario(scenario_path, overrides, diagnostics);
  std::optional<RunReport> report;
  RunOptions run;
  // Mid-run: this point's own copy of the start's state (restored before its controlled loop, never in a
  // step), then its grid values, which the loaded scenario checked, set in the engine there.
  if (options.start)
    run.resume = [&](RunSnapshot& snapshot, Diagnostics& d) {
      if (options.start->state && !restore_checkpoint(*options.start->state, snapshot, d)) return false;
      for (const GridAxis& axis : grid) {
        const auto index = scenario->rules->find_parameter(axis.path.substr(parameter_prefix.size()));
        if (!index) throw std::logic_error("--grid " + axis.name + " is no controller parameter");
        snapshot.controller.engine().set_parameter(*index, scenario->parameters[*index].value);
      }
      return true;
    };
  if (scenario) {
    scenario_name = scenario->name;
    report = run_scenario(*scenario, run, diagnostics);
  }
  point.diagnostics = diagnostics.format();
  if (!report) {
    const auto& items = diagnostics.items();
    const bool command_line = std::all_of(items.begin(), items.end(), [](const Diagnostic& d) {
      return d.severity != Severity::error || on_command_line(d.where);
    });
    point.failure_code = diagnostics.failure() == LoadFailure::missing ? 66 : command_line ? 64 : 65;
    return;
  }
  point.ok = true;
  for (const auto& s : report->axes) {
    point.axes.push_back({s.name, s.ms_baseline, s.ms_kbc, s.ms_kbc_after_warmup});
    point.ms_baseline += s.ms_baseline;
    point.ms_kbc += s.ms_kbc;
    point.ms_kbc_after_warmup += s.ms_kbc_after_warmup;
  }
  point.iterations_mean = report->iterations_mean;
  point.iterations_max = report->iterations_max;
  auto counter = [&](const char* name) { return report->counters.count(name) ? report->counters.at(name) : 0; };
  point.timeouts = counter("timeouts");
  point.bound_hits = counter("bound_hits");
  point.passthrough_samples = report->passthrough_samples;
  point.firing_cap_samples = report->firing_cap_samples;
  point.fault_samples = report->fault_samples;
  point.warnings = run_warnings(*report);
}

// Whether a is a better setting than b by (primary, secondary), ties to grid order.
bool better(double a1, double a2, std::size_t ai, double b1, double b2, std::size_t bi) {
  if (a1 != b1) return a1 < b1;
  if (a2 != b2) return a2 < b2;
  return ai < bi;
}

nlohmann::ordered_json yaml_value(const std::string& text) {
  if (auto v = to_number(text)) return *v;
  return text;
}

nlohmann::ordered_json finite(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
}

}  // namespace

std::optional<GridAxis> parse_grid(const std::string& text, std::string& error) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    error = "--grid takes NAME=start:stop:step or NAME=v1,v2,..., got '" + text + "'";
    return std::nullopt;
  }
  GridAxis axis;
  axis.name = trim(text.substr(0, eq));
  axis.path = axis.name;
  if (axis.name.empty() || axis.name.front() == '.' || axis.name.back() == '.' ||
      axis.name.find("..") != std::string::npos) {
    error = "--grid: '" + axis.name + "' is not a parameter name or a KEY.PATH";
    return std::nullopt;
  }
  const std::string spec = text.substr(eq + 1);
  if (spec.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(spec);
    std::string part;
    while (std::getline(ss, part, ':')) parts.push_back(trim(part));
    std::optional<double> start, stop, step;
    if (parts.size() == 3) {
      start = to_number(parts[0]);
      stop = to_number(parts[1]);
      step = to_number(parts[2]);
    }
    if (!start || !stop || !step) {
      error = "--grid " + axis.name + ": a range is start:stop:step with three numbers, got '" + spec + "'";
      return std::nullopt;
    }
    if (*step == 0 || (*stop - *start) / *step < 0) {
      error = "--grid " + axis.name + ": step " + parts[2] + " does not lead from " + parts[0] + " to " + parts[1];
      return std::nullopt;
    }
    const double span = (*stop - *start) / *step;
    if (span + 1 > static_cast<double>(max_sweep_points)) {
      error = "--grid " + axis.name + ": more than " + std::to_string(max_sweep_points) + " values";
      return std::nullopt;
    }
    // Inclusive of stop despite rounding: 0.3:0.9:0.1 has 7 values.
    const auto count = static_cast<std::size_t>(std::floor(span + 1e-9 * std::max(1.0, span))) + 1;
    for (std::size_t i = 0; i < count; ++i) axis.values.push_back(format(*start + static_cast<double>(i) * *step));
  } else {
    std::stringstream ss(spec);
    std::string value;
    while (std::getline(ss, value, ',')) {
      value = trim(value);
      if (value.empty()) {
        error = "--grid " + axis.name + ": an empty value in '" + spec + "'";
        return std::nullopt;
      }
      axis.values.push_back(value);
    }
    if (axis.values.empty()) {
      error = "--grid " + axis.name + ": no values";
      return std::nullopt;
    }
  }
  return axis;
}

void resolve_grid_paths(std::vector<GridAxis>& grid, const RuleBase& rules) {
  for (auto& axis : grid)
    axis.path = axis.name.find('.') == std::string::npos && rules.find_parameter(axis.name)
                    ? "controller.parameters." + axis.name
                    : axis.name;
}

std::size_t grid_points(const std::vector<GridAxis>& grid) {
  std::size_t n = 1;
  for (const auto& axis : grid) {
    if (axis.values.empty() || n > max_sweep_points / axis.values.size()) return 0;
    n *= axis.values.size();
  }
  return n;
}

std::string grid_size_text(const std::vector<GridAxis>& grid) {
  long double n = 1;
  std::string factors;
  for (const auto& axis : grid) {
    n *= static_cast<long double>(axis.values.size());
    factors += (factors.empty() ? "" : " x ") + std::to_string(axis.values.size());
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0Lf", n);
  return std::string(buf) + (grid.size() > 1 ? " (" + factors + ")" : "");
}

Override grid_override(const GridAxis& axis, const std::string& value) {
  return {axis.path, value, "--grid " + axis.name + "=" + value};
}

std::vector<std::string> not_settable_mid_run(const std::vector<GridAxis>& grid) {
  std::vector<std::string> names;
  for (const GridAxis& axis : grid)
    if (axis.path.rfind(parameter_prefix, 0) != 0 || axis.path.size() == parameter_prefix.size() ||
        axis.path.find('.', parameter_prefix.size()) != std::string::npos)
      names.push_back(axis.name);
  return names;
}

std::optional<SweepStart> run_to_sample(const Scenario& scenario, long sample, Diagnostics& diagnostics,
                                        std::string& error, int& code) {
  SweepStart start;
  start.sample = sample;
  RunOptions options;
  std::string unsaved;
  const std::string where = scenario.file + " (its run before sample " + std::to_string(sample) + ")";
  // K = 0 too: the state the run starts from, so that every point goes the same way (restored, then its values).
  options.resume = [&](RunSnapshot& snapshot, Diagnostics&) {
    if (sample == 0) start.state = checkpoint_in_memory(snapshot, where, unsaved);
    return true;
  };
  options.checkpoint = [&](const RunSnapshot& snapshot) {
    if (start.state || !unsaved.empty()) return false;  // the run ends here
    if (snapshot.cursor.next < sample) return true;
    start.state = checkpoint_in_memory(snapshot, where, unsaved);
    return false;
  };
  const auto report = run_scenario(scenario, options, diagnostics);
  if (!report) {
    code = diagnostics.failure() == LoadFailure::missing ? 66 : 65;
    error = diagnostics.format();
    return std::nullopt;
  }
  if (!unsaved.empty()) {
    code = 64;
    error = "this run cannot be continued mid-run: " + unsaved;
    return std::nullopt;
  }
  if (!start.state) {
    code = 1;
    error = "the run stopped at sample " + std::to_string(report->plant_fault.sample) + ", before sample " +
            std::to_string(sample) + ": the plant's output was not finite";
    return std::nullopt;
  }
  return start;
}

SweepTable run_sweep(const std::string& scenario_path, const std::vector<GridAxis>& grid, const SweepOptions& options) {
  SweepTable table;
  table.file = scenario_path;
  table.from = options.start ? options.start->sample : -1;
  table.grid = grid;
  const std::size_t total = grid_points(grid);
  table.points.resize(total);
  std::vector<std::string> names(total);
  for (std::size_t i = 0; i < total; ++i) {
    table.points[i].index = i;
    table.points[i].values = values_of(grid, i);
  }

  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  std::size_t done = 0;
  auto worker = [&] {
    for (std::size_t i = next++; i < total; i = next++) {
      SweepPoint& point = table.points[i];  // this thread's alone
      try {
        run_point(scenario_path, grid, options, point, names[i]);
      } catch (const std::exception& e) {
        point.ok = false;
        point.failure_code = 70;
        point.diagnostics += scenario_path + ": internal error: " + e.what() + "\n";
      }
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (options.progress) options.progress(done, total, point);
    }
  };
  const unsigned jobs = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(options.jobs, total)));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();  // the calling thread is one of the jobs
  for (auto& t : threads) t.join();

  for (std::size_t i = 0; i < total; ++i) {
    const SweepPoint& p = table.points[i];
    if (table.scenario.empty() && !names[i].empty()) table.scenario = names[i];
    if (!p.ok) continue;
    if (!table.best_by_ms || better(p.ms_kbc, p.iterations_mean, i, table.points[*table.best_by_ms].ms_kbc,
                                    table.points[*table.best_by_ms].iterations_mean, *table.best_by_ms))
      table.best_by_ms = i;
    if (!table.best_by_iterations ||
        better(p.iterations_mean, p.ms_kbc, i, table.points[*table.best_by_iterations].iterations_mean,
               table.points[*table.best_by_iterations].ms_kbc, *table.best_by_iterations))
      table.best_by_iterations = i;
  }
  return table;
}

std::string point_label(const SweepTable& table, const SweepPoint& point) {
  std::string label;
  for (std::size_t g = 0; g < table.grid.size(); ++g)
    label += (g ? " " : "") + table.grid[g].name + "=" + point.values[g];
  return label;
}

void print_sweep_table(std::ostream& out, const SweepTable& table) {
  out << "sweep of " << (table.scenario.empty() ? table.file : table.scenario) << ": " << table.points.size()
      << " points";
  if (table.from >= 0) out << ", each continuing one run from sample " << table.from;
  out << "\n";
  std::vector<std::size_t> widths;
  std::string header;
  char cell[128];
  for (const auto& axis : table.grid) {
    std::size_t w = axis.name.size();
    for (const auto& v : axis.values) w = std::max(w, v.size());
    widths.push_back(w);
    std::snprintf(cell, sizeof cell, "%*s ", static_cast<int>(w), axis.name.c_str());
    header += cell;
  }
  std::snprintf(cell, sizeof cell, "%13s %13s %11s %13s %9s %8s %8s", "MS baseline", "MS kbc", "improvement",
                "after warm-up", "iter mean", "iter max", "timeouts");
  out << header << cell << "\n";
  for (const auto& p : table.points) {
    std::string row;
    for (std::size_t g = 0; g < table.grid.size(); ++g) {
      std::snprintf(cell, sizeof cell, "%*s ", static_cast<int>(widths[g]), p.values[g].c_str());
      row += cell;
    }
    if (p.ok) {
      const double imp = p.ms_kbc > 0 ? p.ms_baseline / p.ms_kbc : INFINITY;
      std::snprintf(cell, sizeof cell, "%13.6g %13.6g %11.4g %13.6g %9.3f %8d %8llu", p.ms_baseline, p.ms_kbc, imp,
                    p.ms_kbc_after_warmup, p.iterations_mean, p.iterations_max,
                    static_cast<unsigned long long>(p.timeouts));
    } else {
      std::snprintf(cell, sizeof cell, "%13s (not run: see the diagnostics above)", "-");
    }
    out << row << cell << "\n";
  }
  auto best = [&](const char* what, const std::optional<std::size_t>& i) {
    out << "best by " << what << ": ";
    if (!i) {
      out << "none (no point ran)\n";
      return;
    }
    const SweepPoint& p = table.points[*i];
    out << point_label(table, p) << ": MS kbc " << format(p.ms_kbc, "%.6g") << " (baseline "
        << format(p.ms_baseline, "%.6g") << "), " << format(p.iterations_mean, "%.3f") << " iterations per sample\n";
  };
  best("MS", table.best_by_ms);
  best("iterations", table.best_by_iterations);
}

void write_sweep_csv(std::ostream& out, const SweepTable& table) {
  std::vector<std::string> axis_names;
  for (const auto& p : table.points)
    if (p.ok) {
      for (const auto& a : p.axes) axis_names.push_back(a.name);
      break;
    }
  out << "point";
  for (const auto& g : table.grid) out << ',' << g.name;
  out << ",status,ms_baseline,ms_kbc,improvement,ms_kbc_after_warmup";
  for (const auto& n : axis_names) out << ",ms_baseline_" << n << ",ms_kbc_" << n << ",ms_kbc_after_warmup_" << n;
  out << ",iterations_mean,iterations_max,timeouts,bound_hits,passthrough_samples,firing_cap_samples,fault_samples\n";
  for (const auto& p : table.points) {
    out << p.index;
    for (const auto& v : p.values) out << ',' << (v.find_first_of(",\"") == std::string::npos ? v : "\"" + v + "\"");
    if (!p.ok) {
      out << ",error" << std::string(4 + 3 * axis_names.size() + 7, ',') << "\n";
      continue;
    }
    out << ",ok," << exact(p.ms_baseline) << ',' << exact(p.ms_kbc) << ','
        << (p.ms_kbc > 0 ? exact(p.ms_baseline / p.ms_kbc) : "") << ',' << exact(p.ms_kbc_after_warmup);
    for (std::size_t a = 0; a < axis_names.size(); ++a) {
      const bool have = a < p.axes.size();
      out << ',' << (have ? exact(p.axes[a].ms_baseline) : "") << ',' << (have ? exact(p.axes[a].ms_kbc) : "") << ','
          << (have ? exact(p.axes[a].ms_kbc_after_warmup) : "");
    }
    out << ',' << exact(p.iterations_mean) << ',' << p.iterations_max << ',' << p.timeouts << ',' << p.bound_hits << ','
        << p.passthrough_samples << ',' << p.firing_cap_samples << ',' << p.fault_samples << "\n";
  }
}

std::string sweep_json(const SweepTable& table) {
  using json = nlohmann::ordered_json;
  json j;
  j["scenario"] = table.scenario;
  j["file"] = table.file;
  if (table.from >= 0) j["from_sample"] = table.from;
  j["grid"] = json::array();
  for (const auto& g : table.grid) {
    json values = json::array();
    for (const auto& v : g.values) values.push_back(yaml_value(v));
    j["grid"].push_back({{"name", g.name}, {"path", g.path}, {"values", values}});
  }
  auto point_json = [&](const SweepPoint& p) {
    json o;
    o["point"] = p.index;
    json settings = json::object();
    for (std::size_t g = 0; g < table.grid.size(); ++g) settings[table.grid[g].name] = yaml_value(p.values[g]);
    o["settings"] = settings;
    o["status"] = p.ok ? "ok" : "error";
    if (!p.ok) {
      o["diagnostics"] = p.diagnostics;
      return o;
    }
    o["ms_baseline"] = p.ms_baseline;
    o["ms_kbc"] = p.ms_kbc;
    o["improvement"] = p.ms_kbc > 0 ? finite(p.ms_baseline / p.ms_kbc) : json();
    o["ms_kbc_after_warmup"] = p.ms_kbc_after_warmup;
    o["axes"] = json::array();
    for (const auto& a : p.axes)
      o["axes"].push_back({{"name", a.name},
                           {"ms_baseline", a.ms_baseline},
                           {"ms_kbc", a.ms_kbc},
                           {"ms_kbc_after_warmup", a.ms_kbc_after_warmup}});
    o["iterations_per_step"] = {{"mean", p.iterations_mean}, {"max", p.iterations_max}};
    o["timeouts"] = p.timeouts;
    o["bound_hits"] = p.bound_hits;
    o["passthrough_samples"] = p.passthrough_samples;
    o["firing_cap_samples"] = p.firing_cap_samples;
    o["fault_samples"] = p.fault_samples;
    return o;
  };
  j["points"] = json::array();
  for (const auto& p : table.points) j["points"].push_back(point_json(p));
  j["best_by_ms"] = table.best_by_ms ? point_json(table.points[*table.best_by_ms]) : json();
  j["best_by_iterations"] = table.best_by_iterations ? point_json(table.points[*table.best_by_iterations]) : json();
  return j.dump(2);
}

}  // namespace kbc::sim
