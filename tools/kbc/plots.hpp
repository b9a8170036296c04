// The figures of `kbc run --out DIR`, in the style of the paper's: per axis, the desired trajectory dashed
// and the actual output solid, the baseline (Xr = Xd) and the controlled loop side by side, then the
// reference input and the iterations per sample. They are drawn by gnuplot from DIR/trace.csv through a
// generated script, DIR/plot.gp, which a knowledge engineer can edit and rerun (`gnuplot DIR/plot.gp`,
// from any directory: it finds trace.csv next to itself).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "runner.hpp"

namespace kbc {

// `text` as a gnuplot single-quoted string literal, the one way any text reaches a script kbc writes (titles,
// labels, comments, file names): control characters become spaces, so the text cannot end the line and
// start a command; a quote is doubled; backslashes, backquotes and `@` stay literal, since gnuplot
// interprets none of them inside single quotes (no escapes, no command substitution, no macros).
std::string gnuplot_string(const std::string& text);

// The gnuplot script for a run whose trace.csv lies next to the script: one figure per axis, written as
// <axis>.svg and <axis>.png (file_stem(axis name)) beside it.
std::string gnuplot_script(const RunReport& report);

// An axis name made safe as a file name: letters, digits, '-', '_' and '.' kept, the rest '_'.
std::string file_stem(const std::string& axis_name);

// The full path of `program` found on $PATH, or "" when it is not there.
std::string find_on_path(const std::string& program);

struct PlotOutcome {
  bool rendered = false;            // gnuplot ran and succeeded
  std::string script;               // DIR/plot.gp, or "" if it could not be written
  std::vector<std::string> images;  // the SVG and PNG files, when rendered
};

// Writes DIR/plot.gp and, when gnuplot is on $PATH, runs it (its output goes to stderr) to render the
// figures. Never fails the run: without gnuplot, or when it fails, a warning goes to `warnings` and the
// data and the script stay for later. Expects DIR/trace.csv to have been written from `report`.
PlotOutcome write_plots(const std::string& dir, const RunReport& report, std::ostream& warnings);

}  // namespace kbc
