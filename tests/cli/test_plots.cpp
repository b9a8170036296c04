// Text from a scenario or a plant (names) reaches the gnuplot script of `kbc run --out` only as an inert
// single-quoted literal: it can neither end the line nor leave the literal. (tests/cli/plot_injection.sh
// runs the same payloads through kbc and the real gnuplot.)
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <optional>
#include <sstream>

#include "kbc/sim/report.hpp"
#include "kbc/sim/scenario.hpp"
#include "plots.hpp"

namespace {

const std::vector<std::string> payloads = {
    "x\nsystem \"touch /tmp/kbc_pwned\"\n",
    "x\rsystem \"touch /tmp/kbc_pwned\"\r",
    "`touch /tmp/kbc_pwned`",
    "x' . system('touch /tmp/kbc_pwned') . '",
    "x\" . system(\"touch /tmp/kbc_pwned\") . \"",
    "x'; system 'touch /tmp/kbc_pwned'; print '",
    "system(\"touch /tmp/kbc_pwned\")",
    "x\\",
    "x\\\nsystem \"touch /tmp/kbc_pwned\"",
    "x\\'; system 'touch /tmp/kbc_pwned' #",
    "$(touch /tmp/kbc_pwned) @x",
    std::string("nul\0system 'touch /tmp/kbc_pwned'", 33),
    "del\x7f tab\t vt\v ff\f esc\x1b[0m",
};

bool control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }

// Reads the gnuplot single-quoted literal that starts at line[at] == '\'' ('' is a quote inside it): its
// value, and `at` moved past it; nullopt when the line ends inside it.
std::optional<std::string> read_literal(const std::string& line, std::size_t& at) {
  std::string value;
  for (++at; at < line.size(); ++at) {
    if (line[at] != '\'') value += line[at];
    else if (at + 1 < line.size() && line[at + 1] == '\'') value += line[++at];
    else return ++at, value;
  }
  return std::nullopt;
}

// The script's text outside single-quoted literals (double-quoted strings dropped too), line by line.
std::string outside_literals(const std::string& script) {
  std::istringstream lines(script);
  std::string line, out;
  while (std::getline(lines, line)) {
    for (std::size_t at = 0; at < line.size();) {
      if (line[at] == '\'') {
        REQUIRE(read_literal(line, at));
      } else if (line[at] == '"') {
        const auto close = line.find('"', at + 1);
        REQUIRE(close != std::string::npos);
        at = close + 1;
      } else {
        out += line[at++];
      }
    }
    out += '\n';
  }
  return out;
}

kbc::sim::RunReport report_named(const std::string& scenario, const std::vector<std::string>& axes) {
  kbc::sim::RunReport report;
  report.scenario = scenario;
  report.steps = 2;
  for (const auto& name : axes) {
    kbc::sim::AxisSeries s;
    s.name = name;
    for (double v : {0.0, 1.0, 2.0}) {
      s.desired.push_back(v);
      s.output.push_back(v);
      s.baseline_output.push_back(v);
      s.reference.push_back(v);
      s.augment.push_back(0);
      s.predicted_error.push_back(0);
      s.iterations.push_back(1);
      s.passed_through.push_back(0);
      s.measured.push_back(v);
      s.gain.push_back(1);
      s.trusted.push_back(1);
      s.supervision.push_back(0);
      s.servo_alone.push_back(v);
      s.reading_offset.push_back(0);
    }
    s.ms_baseline = 1;
    s.ms_kbc = 0.5;
    report.axes.push_back(s);
  }
  report.firings = {1, 1, 1};
  return report;
}

}  // namespace

TEST_CASE("gnuplot_string makes any text one single-quoted literal of the same text, controls as spaces", "[plots]") {
  for (const auto& text : payloads) {
    INFO(text);
    const std::string literal = kbc::gnuplot_string(text);
    std::size_t at = 0;
    REQUIRE(literal.front() == '\'');
    const auto value = read_literal(literal, at);
    REQUIRE(value);
    CHECK(at == literal.size());  // the whole string is the one literal: nothing after it
    std::string expected = text;
    for (char& c : expected) c = control(c) ? ' ' : c;
    CHECK(*value == expected);
    CHECK(std::none_of(literal.begin(), literal.end(), control));
  }
  CHECK(kbc::gnuplot_string("it's") == "'it''s'");
  CHECK(kbc::gnuplot_string("a\\b`c`\"d\"") == "'a\\b`c`\"d\"'");  // literal inside single quotes
  CHECK(kbc::gnuplot_string("") == "''");
}

TEST_CASE("the names in a gnuplot script stay inside literals: no payload adds a line or a command", "[plots]") {
  const std::string plain = kbc::gnuplot_script(report_named("scenario", {"axis", "other"}));
  const auto lines = std::count(plain.begin(), plain.end(), '\n');
  for (const auto& payload : payloads) {
    INFO(payload);
    const std::string script = kbc::gnuplot_script(report_named(payload, {payload, "q2" + payload}));
    CHECK(std::count(script.begin(), script.end(), '\n') == lines);
    CHECK(std::none_of(script.begin(), script.end(), [](char c) { return c != '\n' && control(c); }));
    const std::string outside = outside_literals(script);
    CHECK(outside.find("touch") == std::string::npos);
    CHECK(outside.find("system") == std::string::npos);
    // Every place a name appears: the comments, the multiplot title, the y label.
    CHECK(script.find("# Figures of scenario " + kbc::gnuplot_string(payload) + ", written") != std::string::npos);
    CHECK(script.find("\n# axis " + kbc::gnuplot_string(payload) + "\n") != std::string::npos);
    CHECK(script.find("set ylabel " + kbc::gnuplot_string("q2" + payload) + " noenhanced\n") != std::string::npos);
    const std::string title = kbc::gnuplot_string(payload + ", axis " + payload + ": MS baseline 1, MS kbc 0.5");
    CHECK(script.find("title " + title.substr(0, title.size() - 1)) != std::string::npos);  // open: the text goes on
  }
}

TEST_CASE("an axis name is one field of trace.csv, whatever it holds: the rows gnuplot counts stay rows", "[plots]") {
  for (const auto& payload : payloads) {
    INFO(payload);
    std::ostringstream csv;
    kbc::sim::write_trace_csv(csv, report_named("s", {payload, "plain"}));
    const std::string text = csv.str();
    CHECK(std::count(text.begin(), text.end(), '\n') == 1 + 3 * 2);  // header, then steps + 1 rows per axis
    CHECK(std::none_of(text.begin(), text.end(), [](char c) { return c != '\n' && control(c); }));
    std::istringstream rows(text);
    std::string row;
    std::getline(rows, row);
    const auto columns = std::count(row.begin(), row.end(), ',');
    while (std::getline(rows, row)) {  // commas outside quoted fields: the same number of columns in every row
      long commas = 0;
      bool quoted = false;
      for (char c : row) {
        if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) ++commas;
      }
      CHECK_FALSE(quoted);
      CHECK(commas == columns);
    }
  }
  std::ostringstream csv;
  kbc::sim::write_trace_csv(csv, report_named("s", {"a,b \"c\""}));
  CHECK(csv.str().find("\n0,\"a,b \"\"c\"\"\",0,") != std::string::npos);  // RFC 4180: quoted, quotes doubled
}

TEST_CASE("gnuplot is run only on the trace.csv kbc wrote: a file swapped in after the write is refused", "[plots]") {
  if (kbc::find_on_path("gnuplot").empty()) return;  // without gnuplot nothing is run anyway
  const std::string dir = "/tmp/kbc_test_plots_swapped";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const kbc::sim::RunReport report = report_named("s", {"y"});
  std::ostringstream csv;
  kbc::sim::write_trace_csv(csv, report);
  const kbc::sim::WriteStatus trace = kbc::sim::write_file_atomically(dir + "/trace.csv", csv.str());
  REQUIRE(trace);
  std::filesystem::remove(dir + "/trace.csv");
  std::filesystem::create_symlink("/dev/zero", dir + "/trace.csv");  // gnuplot would read it for ever
  std::ostringstream warnings;
  const kbc::PlotOutcome outcome = kbc::write_plots(dir, report, trace.file, warnings);
  CHECK_FALSE(outcome.rendered);
  CHECK(outcome.error.code == 0);
  CHECK(outcome.script == dir + "/plot.gp");
  CHECK(warnings.str() == "kbc: warning: " + dir + "/trace.csv is no longer the file kbc wrote: gnuplot not run; " +
                              "the data and the script are in " + dir + "\n");
}

TEST_CASE("kbc validate warns about a scenario name with a control character, which the plots show as a space",
          "[plots]") {
  const std::string sine = std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml";
  for (const char* name : {"\"x\\nsystem 'touch /tmp/kbc_pwned'\"", "\"tab\\there\"", "\"cr\\r\""}) {
    INFO(name);
    kbc::Diagnostics d;
    REQUIRE(kbc::sim::load_scenario(sine, {{"name", name}}, d));
    CHECK(d.format().find("warning: name contains a control character") != std::string::npos);
  }
  kbc::Diagnostics plain;
  REQUIRE(kbc::sim::load_scenario(sine, {{"name", "\"quotes ' \\\" ` and ; are fine\""}}, plain));
  CHECK(plain.format().find("control character") == std::string::npos);
}

namespace {
// A run of `steps` samples of one axis: Xd = sin, X = Xd + an error that peaks once, at k = peak.
kbc::sim::RunReport long_report(long steps, long peak) {
  kbc::sim::RunReport report = report_named("long", {"y"});
  report.steps = steps;
  kbc::sim::AxisSeries& s = report.axes[0];
  s = kbc::sim::AxisSeries{};
  s.name = "y";
  for (long k = 0; k <= steps; ++k) {
    const double xd = std::sin(0.1 * static_cast<double>(k));
    s.desired.push_back(xd);
    s.output.push_back(xd + (k == peak ? 5.0 : 1e-3));
    s.baseline_output.push_back(0.9 * xd);
    s.reference.push_back(xd);
    s.augment.push_back(k == peak ? -7.0 : 0.1);
    s.iterations.push_back(k == peak ? 60 : 3);
  }
  return report;
}

long data_rows(const std::string& csv) {
  std::istringstream lines(csv);
  std::string line;
  long rows = 0;
  while (std::getline(lines, line)) rows += !line.empty() && line[0] != '#';
  return rows;
}
}  // namespace

TEST_CASE("plot.csv of a long run has at most max_plot_rows rows per axis and keeps every excursion", "[plots]") {
  const kbc::sim::RunReport report = long_report(20000, 12345);
  const std::string csv = kbc::plot_data_csv(report);
  CHECK(data_rows(csv) <= kbc::max_plot_rows);
  CHECK(data_rows(csv) >= kbc::max_plot_rows / 2);
  // The one sample whose error is 5, whose augment is -7 and whose search took 60 iterations is in it.
  CHECK(csv.find(",60,-7,5,") == std::string::npos);   // minimum row and maximum row, not one row with all
  CHECK(csv.find(",60,0.1,5,") != std::string::npos);  // the maximum of its bucket: iterations, augment, error
  CHECK(csv.find(",3,-7,") != std::string::npos);      // the minimum of its bucket: the augment's -7
  // A short run, or a window of one: every sample, exactly.
  CHECK(data_rows(kbc::plot_data_csv(long_report(500, 7))) == 500);
  CHECK(data_rows(kbc::plot_data_csv(report, {12000, 12999})) == 1000);
  const std::string script = kbc::gnuplot_script(report, {12000, 12999});
  CHECK(script.find("set xrange [12000:12999]\n") != std::string::npos);
  CHECK(script.find("set title 'tracking error |X - X_d| (log scale)'") != std::string::npos);
  CHECK(script.find("set title 'augment c = X_r - X_d'") != std::string::npos);
  CHECK(script.size() < 16384);
}
