// What `kbc run` prints and writes: the summary table, summary.json and trace.csv.
#pragma once

#include <ostream>
#include <string>

#include "kbc/sim/runner.hpp"

namespace kbc::sim {

void print_summary_table(std::ostream& out, const RunReport& report);
std::string summary_json(const RunReport& report);  // the summary.json contract (README.md)
void write_trace_csv(std::ostream& out, const RunReport& report);

}  // namespace kbc::sim
