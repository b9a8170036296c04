// The paper-style figures of a run, drawn by gnuplot (see plots.hpp).
#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
std::pair<double, double> tracking_range(const AxisSeries& s) {
  double low = INFINITY, high = -INFINITY;
  for (const auto* series : {&s.desired, &s.output, &s.baseline_output})
    for (double v : *series)
      if (std::isfinite(v)) {
        low = std::min(low, v);
        high = std::max(high, v);
      }
  if (!(low <= high)) return {-1, 1};
  const double span = high > low ? high - low : std::max(1.0, std::fabs(high) * 0.2);
  return {low - 0.06 * span, high + 0.28 * span};  // headroom for the key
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
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                      c == '_' || c == '.';
    out += keep ? c : '_';
  }
  if (out.empty() || out.front() == '.') out.insert(out.begin(), '_');
  return out;
}

std::string gnuplot_script(const RunReport& report) {
  const std::vector<std::string> stems = axis_stems(report);
  const std::size_t axes = report.axes.size();
  std::ostringstream gp;
  gp << "# Figures of scenario " << gnuplot_string(report.scenario)
     << ", written by `kbc run --out`. Edit freely and rerun:\n"
        "#   gnuplot DIR/plot.gp      (from any directory; it reads trace.csv next to itself)\n"
        "# Per axis: <axis>.svg and <axis>.png: the baseline (Xr = Xd) and the knowledge-based controller side by\n"
        "# side, desired trajectory dashed and actual output solid, then the reference input and the iterations\n"
        "# of the search per sample.\n"
        "# trace.csv columns: 1 k, 2 axis, 3 desired, 4 reference, 5 output, 6 baseline_output, 7 iterations, ...\n"
        "# (one row per sample and axis, so axis a of n is every n-th data row from row a).\n"
        "script = ARG0\n"
        "i = strlen(script)\n"
        "while (i > 0 && script[i:i] ne '/') { i = i - 1 }\n"
        "dir = (i > 0) ? script[1:i-1] : '.'\n"
        "if (exists('kbc_dir')) { dir = kbc_dir }  # gnuplot -e \"kbc_dir='elsewhere'\" plot.gp\n"
        "data = dir . '/trace.csv'\n"
        "axes = "
     << axes
     << "\n"
        "set datafile separator ','\n"
        "set style line 1 lc rgb 'black' lw 1.5 dt (8, 5)  # desired Xd: dashed\n"
        "set style line 2 lc rgb 'black' lw 1.5 dt solid    # actual X: solid\n"
        "set style line 3 lc rgb '#1f4e99' lw 1.3 dt solid  # reference Xr\n"
        "set style line 4 lc rgb '#a02828' lw 1.0           # iterations\n"
        "set grid lc rgb '#e0e0e0' lw 0.8\n"
        "set key top right opaque box lc rgb '#c0c0c0' samplen 3 spacing 1.1\n"
        "set xlabel 'sample k'\n"
        "set tics nomirror out\n"
        "set border 3\n"
        "set xrange [0:"
     << report.steps << "]\n";
  for (std::size_t a = 0; a < axes; ++a) {
    const AxisSeries& s = report.axes[a];
    const auto [low, high] = tracking_range(s);
    const double improvement = s.ms_kbc > 0 ? s.ms_baseline / s.ms_kbc : INFINITY;
    const std::string rows = "data skip 1 every axes::" + std::to_string(a);
    const std::string title = report.scenario + ", axis " + s.name + ": MS baseline " + number(s.ms_baseline) +
                              ", MS kbc " + number(s.ms_kbc) +
                              (std::isfinite(improvement) ? " (improvement " + number(improvement, "%.3g") + "x)" : "");
    gp << "\n# axis " << gnuplot_string(s.name) << "\n"
       << "do for [ext in 'svg png'] {\n"
          "  if (ext eq 'svg') {\n"
          "    set terminal svg size 1200,800 dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
          "  } else {\n"
          "    set terminal pngcairo size 1200,800 enhanced font 'Helvetica,11' background rgb 'white'\n"
          "  }\n"
       << "  set output dir . '/' . " << gnuplot_string(stems[a]) << " . '.' . ext\n"
       << "  set multiplot layout 2,2 title " << gnuplot_string(title) << " noenhanced\n"
       << "  set ylabel " << gnuplot_string(s.name) << " noenhanced\n"
       << "  set yrange [" << number(low, "%.10g") << ":" << number(high, "%.10g") << "]\n"
       << "  set title 'baseline: X_r = X_d'\n"
       << "  plot " << rows << " using 1:3 with lines ls 1 title 'desired X_d', \\\n"
       << "       " << rows << " using 1:6 with lines ls 2 title 'actual X'\n"
       << "  set title 'knowledge-based controller: X_r = X_d + c'\n"
       << "  plot " << rows << " using 1:3 with lines ls 1 title 'desired X_d', \\\n"
       << "       " << rows << " using 1:5 with lines ls 2 title 'actual X'\n"
       << "  set title 'reference input'\n"
       << "  set autoscale y\n"
       << "  set offsets 0, 0, graph 0.28, graph 0.06\n"
       << "  plot " << rows << " using 1:3 with lines ls 1 title 'desired X_d', \\\n"
       << "       " << rows << " using 1:4 with lines ls 3 title 'reference X_r'\n"
       << "  set title 'iterations of the search per sample'\n"
       << "  set ylabel 'iterations'\n"
       << "  set yrange [0:*]\n"
       << "  set offsets 0, 0, graph 0.05, 0\n"
       << "  unset key\n"
       << "  plot " << rows << " using 1:7 with impulses ls 4 notitle\n"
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
                        std::ostream& warnings) {
  PlotOutcome outcome;
  const std::string script = dir + "/plot.gp", data = dir + "/trace.csv";
  try {
    const WriteStatus written = write_file_atomically(script, gnuplot_script(report));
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
    for (const auto& stem : axis_stems(report))
      for (const char* ext : {".svg", ".png"})
        if (refused.empty()) refused = not_writable_image(dir + "/" + stem + ext);
    if (!refused.empty()) {
      warnings << "kbc: warning: " << refused << ": gnuplot not run; the data and the script are in " << dir << "\n";
      return outcome;
    }
    const int status = run_gnuplot(gnuplot, script);
    if (status != 0) {
      warnings << "kbc: warning: gnuplot " << script << " failed (" << (status < 0 ? "cannot run" : "status " + std::to_string(status))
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
