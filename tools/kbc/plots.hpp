// The figures of `kbc run --out DIR`, in the style of the paper's: per axis, the desired trajectory dashed
// and the actual output solid, the baseline (Xr = Xd) and the controlled loop side by side, then the
// tracking error |X - Xd| of both (log scale), the augment c, the reference input and the iterations per
// sample. They are drawn by gnuplot from DIR/plot.csv (the trace's columns the figures need, at most
// max_plot_rows rows per axis) through a generated script, DIR/plot.gp, which a knowledge engineer can edit
// and rerun (`gnuplot DIR/plot.gp`, from any directory: it finds plot.csv next to itself).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "kbc/sim/atomic_write.hpp"
#include "kbc/sim/runner.hpp"

namespace kbc {

// `text` as a gnuplot single-quoted string literal, the one way any text reaches a script kbc writes (titles,
// labels, comments, file names): control characters become spaces, so the text cannot end the line and
// start a command; a quote is doubled; backslashes, backquotes and `@` stay literal, since gnuplot
// interprets none of them inside single quotes (no escapes, no command substitution, no macros).
std::string gnuplot_string(const std::string& text);

// The samples the figures show, k = first .. last (`kbc run --out DIR --window K0:K1`); last < 0: to the
// last sample that has a reference (steps - 1).
struct PlotWindow {
  long first = 0, last = -1;
};
// The window as the samples of `report` bound it: 0 <= first <= last <= steps - 1.
PlotWindow clamp_window(const sim::RunReport& report, PlotWindow window);

// The most rows per axis in plot.csv. A window of more samples is cut into at most max_plot_rows / 2
// buckets of equal length, each given as two rows, the minimum and the maximum of every column over the
// bucket (at its first and last k): a line through them covers every excursion of the full trace, and the
// figures of a 20,000-sample run stay as small as those of a 1,000-sample one.
inline constexpr long max_plot_rows = 2000;
// Samples per bucket for a window of `samples` samples (1: every sample is a row).
long plot_bucket(long samples);

// DIR/plot.csv: a comment line naming the columns (k, desired, reference, output, baseline_output,
// iterations, augment, error = |X - Xd|, baseline_error = |X - Xd| of the servo alone), then one block per
// axis, blocks separated by two empty lines (gnuplot's `index`). Numbers only: no name reaches it.
std::string plot_data_csv(const sim::RunReport& report, PlotWindow window = {});

// The gnuplot script for a run whose plot.csv lies next to the script: one figure per axis, written as
// <axis>.svg and <axis>.png (file_stem(axis name)) beside it.
std::string gnuplot_script(const sim::RunReport& report, PlotWindow window = {});

// An axis name made safe as a file name: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string file_stem(const std::string& axis_name);

// The full path of `program` found on $PATH, or "" when it is not there.
std::string find_on_path(const std::string& program);

struct PlotOutcome {
  bool rendered = false;            // gnuplot ran and succeeded
  std::string script;               // DIR/plot.gp, or "" if it could not be written
  std::vector<std::string> images;  // the SVG and PNG files, when rendered
  sim::WriteStatus error;           // when DIR/plot.gp could not be written (73 or 74, with its message)
};

// Writes DIR/plot.csv and DIR/plot.gp (write_file_atomically; a failure is outcome.error) and, when gnuplot is
// on $PATH, runs it (its output goes to stderr) to render the figures. `trace` is DIR/trace.csv as written from
// `report`: gnuplot runs only if DIR/trace.csv, DIR/plot.csv and DIR/plot.gp are still the regular files just written
// and no figure's path is a link, FIFO or device. Rendering never fails the run: without gnuplot, or when it is refused
// or fails, a warning goes to `warnings` and the data and the script stay for later.
PlotOutcome write_plots(const std::string& dir, const sim::RunReport& report, const sim::WrittenFile& trace,
                        std::ostream& warnings, PlotWindow window = {});

}  // namespace kbc
