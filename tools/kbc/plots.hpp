// The figures of `kbc run --out DIR`, in the style of the paper's: per axis, the desired trajectory dashed
// and the actual output solid, the baseline (Xr = Xd) and the controlled loop side by side, then the
// reference input and the iterations per sample. They are drawn by gnuplot from DIR/trace.csv through a
// generated script, DIR/plot.gp, which a knowledge engineer can edit and rerun (`gnuplot DIR/plot.gp`,
// from any directory: it finds trace.csv next to itself).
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

// The gnuplot script for a run whose trace.csv lies next to the script: one figure per axis, written as
// <axis>.svg and <axis>.png (file_stem(axis name)) beside it.
std::string gnuplot_script(const sim::RunReport& report);

// An axis name made safe as a file name: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string file_stem(const std::string& axis_name);

// The full path of `program` found on $PATH, or "" when it is not there.
std::string find_on_path(const std::string& program);

struct PlotOutcome {
  bool rendered = false;            // gnuplot ran and succeeded
  std::string script;               // DIR/plot.gp, or "" if it could not be written
  std::vector<std::string> images;  // the SVG and PNG files, when rendered
  sim::WriteStatus error;               // when DIR/plot.gp could not be written (73 or 74, with its message)
};

// Writes DIR/plot.gp (write_file_atomically; a failure is outcome.error) and, when gnuplot is on $PATH,
// runs it (its output goes to stderr) to render the figures. `trace` is DIR/trace.csv as written from
// `report`: gnuplot runs only if DIR/trace.csv and DIR/plot.gp are still the regular files just written and
// no figure's path is a link, FIFO or device. Rendering never fails the run: without gnuplot, or when it
// is refused or fails, a warning goes to `warnings` and the data and the script stay for later.
PlotOutcome write_plots(const std::string& dir, const sim::RunReport& report, const sim::WrittenFile& trace,
                        std::ostream& warnings);

}  // namespace kbc
