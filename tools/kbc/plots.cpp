// The paper-style figures of a run, drawn by gnuplot (see plots.hpp).
#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <set>
#include <sstream>

extern char** environ;

namespace kbc {
using namespace sim;  // the run report, the atomic writes

namespace {

std::string number(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// The y range both tracking panels share, so that baseline and controlled compare at a glance.
std::pair<double, double> tracking_range(const AxisSeries& s, PlotWindow window) {
  double low = INFINITY, high = -INFINITY;
  for (const auto* series : {&s.desired, &s.output, &s.baseline_output})
    for (long k = window.first; k <= window.last; ++k)
      if (const double v = (*series)[k]; std::isfinite(v)) {
        low = std::min(low, v);
        high = std::max(high, v);
      }
  if (!(low <= high)) return {-1, 1};
  const double span = high > low ? high - low : std::max(1.0, std::fabs(high) * 0.2);
  return {low - 0.06 * span, high + 0.28 * span};  // headroom for the key
}

// The columns of plot.csv after k, at sample k of one axis.
constexpr int plot_columns = 8;
std::array<double, plot_columns> plot_row(const AxisSeries& s, long k) {
  return {s.desired[k],
          s.reference[k],
          s.output[k],
          s.baseline_output[k],
          static_cast<double>(s.iterations[k]),
          s.augment[k],
          std::fabs(s.output[k] - s.desired[k]),
          std::fabs(s.baseline_output[k] - s.desired[k])};
}

void write_plot_row(std::ostream& out, long k, const std::array<double, plot_columns>& row) {
  out << k;
  for (double v : row) out << ',' << (std::isnan(v) ? std::string("NaN") : number(v, "%.9g"));
  out << '\n';
}

// The smallest positive tracking error of the axis in the window and the largest (either loop), for the log
// scale; nullopt when there is none (the error panel is then linear).
std::optional<std::pair<double, double>> error_range(const AxisSeries& s, PlotWindow window) {
  double low = INFINITY, high = 0;
  for (long k = window.first; k <= window.last; ++k) {
    const auto row = plot_row(s, k);
    for (double e : {row[6], row[7]})
      if (std::isfinite(e) && e > 0) {
        low = std::min(low, e);
        high = std::max(high, e);
      }
  }
  if (!(high > 0)) return std::nullopt;
  return std::make_pair(low / 2, high * 4);  // headroom for the key
}

// Stems unique among the axes: a repeated one gets _<axis index>.
std::vector<std::string> axis_stems(const RunReport& report) {
  std::vector<std::string> stems;
  std::set<std::string> used{"plot", "trace", "summary"};  // the other files of DIR
  for (std::size_t a = 0; a < report.axes.size(); ++a) {
    std::string stem = file_stem(report.axes[a].name);
    if (used.count(stem)) stem += "_" + std::to_string(a);
    used.insert(stem);
    stems.push_back(stem);
  }
  return stems;
}

}  // namespace

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) out += ' ';  // a newline or carriage return would end the command
    else if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

std::string file_stem(const std::string& axis_name) {
  std::string out;
  for (char c : axis_name) {
    const bool keep =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
    out += keep ? c : '_';
  }
  if (out.empty() || out.front() == '.') out.insert(out.begin(), '_');
  return out;
}

PlotWindow clamp_window(const RunReport& report, PlotWindow window) {
  const long last_sample = std::max(0L, report.steps - 1);
  window.last = window.last < 0 ? last_sample : std::min(window.last, last_sample);
  window.first = std::clamp(window.first, 0L, window.last);
  return window;
}

long plot_bucket(long samples) {
  if (samples <= max_plot_rows) return 1;
  const long buckets = max_plot_rows / 2;
  return (samples + buckets - 1) / buckets;
}

std::string plot_data_csv(const RunReport& report, PlotWindow window) {
  window = clamp_window(report, window);
  const long bucket = plot_bucket(window.last - window.first + 1);
  std::ostringstream out;
  out << "# k,desired,reference,output,baseline_output,iterations,augment,error,baseline_error";
  if (bucket > 1) out << " (per " << bucket << " samples: their minimum, then their maximum)";
  out << '\n';
  for (std::size_t a = 0; a < report.axes.size(); ++a) {
    const AxisSeries& s = report.axes[a];
    out << (a ? "\n\n" : "");
    for (long start = window.first; start <= window.last; start += bucket) {
      const long end = std::min(window.last, start + bucket - 1);
      if (bucket == 1) {
        write_plot_row(out, start, plot_row(s, start));
        continue;
      }
      std::array<double, plot_columns> low, high;
      low.fill(NAN);
      high.fill(NAN);
      for (long k = start; k <= end; ++k) {
        const auto row = plot_row(s, k);
        for (int c = 0; c < plot_columns; ++c) {
          if (std::isnan(row[c])) continue;
          if (!(row[c] >= low[c])) low[c] = row[c];  // NaN until the first number
          if (!(row[c] <= high[c])) high[c] = row[c];
        }
      }
      write_plot_row(out, start, low);
      write_plot_row(out, end, high);
    }
  }
  return out.str();
}

std::string gnuplot_script(const RunReport& report, PlotWindow window) {
  window = clamp_window(report, window);
  const long bucket = plot_bucket(window.last - window.first + 1);
  const std::vector<std::string> stems = axis_stems(report);
  const std::size_t axes = report.axes.size();
  std::ostringstream gp;
  gp << "# Figures of scenario " << gnuplot_string(report.scenario)
     << ", written by `kbc run --out`. Edit freely and rerun:\n"
        "#   gnuplot DIR/plot.gp      (from any directory; it reads trace.csv next to itself)\n"
        "# Per axis: <axis>.svg and <axis>.png: the baseline (Xr = Xd) and the knowledge-based controller side by\n"
        "# side, desired trajectory dashed and actual output solid; the tracking error |X - Xd| of both (log\n"
        "# scale) and the augment c; the reference input and the iterations of the search per sample.\n"
        "# plot.csv columns: 1 k, 2 desired, 3 reference, 4 output, 5 baseline_output, 6 iterations, 7 augment,\n"
        "# 8 error |X - Xd|, 9 baseline_error (the servo alone); one block per axis (index a, from 0). A window of\n"
        "# more than "
     << max_plot_rows
     << " samples has, per bucket of samples, their minimum and then their maximum.\n"
        "# trace.csv next to it has every sample and column.\n"
        "script = ARG0\n"
        "i = strlen(script)\n"
        "while (i > 0 && script[i:i] ne '/') { i = i - 1 }\n"
        "dir = (i > 0) ? script[1:i-1] : '.'\n"
        "if (exists('kbc_dir')) { dir = kbc_dir }  # gnuplot -e \"kbc_dir='elsewhere'\" plot.gp\n"
        "data = dir . '/plot.csv'\n"
        "axes = "
     << axes
     << "\n"
        "set datafile separator ','\n"
        "set style line 1 lc rgb 'black' lw 1.5 dt (8, 5)  # desired Xd: dashed\n"
        "set style line 2 lc rgb 'black' lw 1.5 dt solid    # actual X: solid\n"
        "set style line 3 lc rgb '#1f4e99' lw 1.3 dt solid  # reference Xr\n"
        "set style line 4 lc rgb '#a02828' lw 1.0           # iterations\n"
        "set style line 5 lc rgb '#909090' lw 1.2 dt solid  # the servo alone: its error\n"
        "set style line 6 lc rgb '#2a7a2a' lw 1.2 dt solid  # augment c\n"
        "set grid lc rgb '#e0e0e0' lw 0.8\n"
        "set key top right opaque box lc rgb '#c0c0c0' samplen 3 spacing 1.1\n"
        "set xlabel 'sample k'\n"
        "set tics nomirror out\n"
        "set border 3\n"
        "set xrange ["
     << window.first << ":" << std::max(window.last, window.first + 1) << "]\n";
  for (std::size_t a = 0; a < axes; ++a) {
    const AxisSeries& s = report.axes[a];
    const auto [low, high] = tracking_range(s, window);
    const auto errors = error_range(s, window);
    const double improvement = s.ms_kbc > 0 ? s.ms_baseline / s.ms_kbc : INFINITY;
    const std::string rows = "data index " + std::to_string(a);
    const std::string title =
        report.scenario + ", axis " + s.name + ": MS baseline " + number(s.ms_baseline) + ", MS kbc " +
        number(s.ms_kbc) + (std::isfinite(improvement) ? " (improvement " + number(improvement, "%.3g") + "x)" : "") +
        (window.first > 0 || window.last < report.steps - 1
             ? "; samples " + std::to_string(window.first) + " to " + std::to_string(window.last)
             : "") +
        (bucket > 1 ? "; each line the minimum and maximum per " + std::to_string(bucket) + " samples" : "");
    gp << "\n# axis " << gnuplot_string(s.name) << "\n"
       << "do for [ext in 'svg png'] {\n"
          "  if (ext eq 'svg') {\n"
          "    set terminal svg size 1200,1150 dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
          "  } else {\n"
          "    set terminal pngcairo size 1200,1150 enhanced font 'Helvetica,11' background rgb 'white'\n"
          "  }\n"
       << "  set output dir . '/' . " << gnuplot_string(stems[a]) << " . '.' . ext\n"
       << "  set multiplot layout 3,2 title " << gnuplot_string(title) << " noenhanced\n"
       << "  set ylabel " << gnuplot_string(s.name) << " noenhanced\n"
       << "  set yrange [" << number(low, "%.10g") << ":" << number(high, "%.10g") << "]\n"
       << "  set title 'baseline: X_r = X_d'\n"
       << "  plot " << rows << " using 1:2 with lines ls 1 title 'desired X_d', \\\n"
       << "       " << rows << " using 1:5 with lines ls 2 title 'actual X'\n"
       << "  set title 'knowledge-based controller: X_r = X_d + c'\n"
       << "  plot " << rows << " using 1:2 with lines ls 1 title 'desired X_d', \\\n"
       << "       " << rows << " using 1:4 with lines ls 2 title 'actual X'\n"
       << "  set title 'tracking error |X - X_d|" << (errors ? " (log scale)" : "") << "'\n"
       << "  set ylabel 'error'\n";
    if (errors)  // an error of 0 has no place on the log scale: undefined, not drawn
      gp << "  set logscale y\n"
         << "  set format y '10^{%T}'\n"
         << "  set yrange [" << number(errors->first, "%.6g") << ":" << number(errors->second, "%.6g") << "]\n"
         << "  plot " << rows << " using 1:($9 > 0 ? $9 : NaN) with lines ls 5 title 'servo alone', \\\n"
         << "       " << rows << " using 1:($8 > 0 ? $8 : NaN) with lines ls 2 title 'kbc'\n"
         << "  unset logscale y\n"
         << "  set format y '% h'\n";
    else
      gp << "  set yrange [0:1]\n"
         << "  plot " << rows << " using 1:9 with lines ls 5 title 'servo alone', \\\n"
         << "       " << rows << " using 1:8 with lines ls 2 title 'kbc'\n";
    gp << "  set title 'augment c = X_r - X_d'\n"
       << "  set ylabel 'c'\n"
       << "  set autoscale y\n"
       << "  set offsets 0, 0, graph 0.05, graph 0.05\n"
       << "  unset key\n"
       << "  plot " << rows << " using 1:7 with lines ls 6 notitle\n"
       << "  set key on\n"
       << "  set title 'reference input'\n"
       << "  set ylabel " << gnuplot_string(s.name) << " noenhanced\n"
       << "  set offsets 0, 0, graph 0.28, graph 0.06\n"
       << "  plot " << rows << " using 1:2 with lines ls 1 title 'desired X_d', \\\n"
       << "       " << rows << " using 1:3 with lines ls 3 title 'reference X_r'\n"
       << "  set title 'iterations of the search per sample'\n"
       << "  set ylabel 'iterations'\n"
       << "  set yrange [0:*]\n"
       << "  set offsets 0, 0, graph 0.05, 0\n"
       << "  unset key\n"
       << "  plot " << rows << " using 1:6 with impulses ls 4 notitle\n"
       << "  unset multiplot\n"
       << "  set key on\n"
       << "  set offsets 0, 0, 0, 0\n"
          "  set output\n"
          "}\n";
  }
  return gp.str();
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path || !*path) return "";
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

namespace {
// Runs `program script` with its stdout sent to stderr (stdout carries kbc's results) and its stdin from
// /dev/null; the exit status, or -1 if it could not be started.
int run_gnuplot(const std::string& program, const std::string& script) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  std::string arg0 = program, arg1 = script;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  std::fflush(stdout);
  std::fflush(stderr);
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// Why gnuplot must not open `image` for writing (it would follow a link, block on a FIFO or write into a
// device), or "" when it is absent or a regular file.
std::string not_writable_image(const std::string& image) {
  struct stat st {};
  if (::lstat(image.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  return image + (S_ISLNK(st.st_mode) ? " is a symbolic link" : " is not a regular file");
}
}  // namespace

PlotOutcome write_plots(const std::string& dir, const RunReport& report, const WrittenFile& trace,
                        std::ostream& warnings, PlotWindow window) {
  PlotOutcome outcome;
  const std::string script = dir + "/plot.gp", data = dir + "/trace.csv", plot_data = dir + "/plot.csv";
  try {
    const WriteStatus data_written = write_file_atomically(plot_data, plot_data_csv(report, window));
    if (!data_written) {
      outcome.error = data_written;
      return outcome;
    }
    const WriteStatus written = write_file_atomically(script, gnuplot_script(report, window));
    if (!written) {
      outcome.error = written;
      return outcome;
    }
    outcome.script = script;
    const std::string gnuplot = find_on_path("gnuplot");
    if (gnuplot.empty()) {
      warnings << "kbc: warning: gnuplot not found: wrote " << script << "; run `gnuplot " << script
               << "` to render (Debian: apt-get install gnuplot-nox)\n";
      return outcome;
    }
    // gnuplot reads only the two regular files just written and writes only regular files.
    std::string refused;
    if (!is_written_file(script, written.file)) refused = script + " is no longer the file kbc wrote";
    else if (!is_written_file(data, trace)) refused = data + " is no longer the file kbc wrote";
    else if (!is_written_file(plot_data, data_written.file)) refused = plot_data + " is no longer the file kbc wrote";
    for (const auto& stem : axis_stems(report))
      for (const char* ext : {".svg", ".png"})
        if (refused.empty()) refused = not_writable_image(dir + "/" + stem + ext);
    if (!refused.empty()) {
      warnings << "kbc: warning: " << refused << ": gnuplot not run; the data and the script are in " << dir << "\n";
      return outcome;
    }
    const int status = run_gnuplot(gnuplot, script);
    if (status != 0) {
      warnings << "kbc: warning: gnuplot " << script << " failed ("
               << (status < 0 ? "cannot run" : "status " + std::to_string(status))
               << "); the data and the script are in " << dir << "\n";
      return outcome;
    }
    outcome.rendered = true;
    for (const auto& stem : axis_stems(report))
      for (const char* ext : {".svg", ".png"}) outcome.images.push_back(dir + "/" + stem + ext);
  } catch (const std::exception& e) {
    warnings << "kbc: warning: plots not made: " << e.what() << "\n";
  }
  return outcome;
}

}  // namespace kbc
