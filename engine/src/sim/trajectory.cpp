// Formula trajectories and CSV tables (see trajectory.hpp).
#include "kbc/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

#include "yaml/yaml_reader.hpp"

namespace kbc::sim {

double FormulaTrajectory::value(int axis, long k) const {
  const FormulaSpec& s = axes_[axis];
  const double t = static_cast<double>(k) * dt_;
  using Shape = FormulaSpec::Shape;
  if (s.type == Shape::sine) return s.offset + s.amplitude * std::sin(2.0 * M_PI * t / s.period + s.phase);
  if (t < s.start) return s.offset;
  const double since = t - s.start;
  if (s.type == Shape::step) {
    if (s.period <= 0) return s.offset + s.amplitude;
    // Square wave about the offset: +amplitude for the first half of each period, -amplitude after.
    return std::fmod(since, s.period) < s.period / 2 ? s.offset + s.amplitude : s.offset - s.amplitude;
  }
  if (s.type == Shape::ramp) return s.offset + s.slope * since;
  if (s.type == Shape::parabola) return s.offset + s.coefficient * since * since;
  return s.offset;
}

double Trajectory::magnitude_bound(int axis, long last) const {
  double bound = 0;
  for (long k = 0; k <= last; ++k) {
    const double v = std::fabs(value(axis, k));
    if (!(v <= bound)) bound = v;  // NaN stays
    if (std::isnan(bound)) break;
  }
  return bound;
}

// A ramp or a parabola moves away from its offset monotonically, so its largest values are at the ends;
// a step (square wave) takes offset and offset +- amplitude; a sine stays within |offset| + |amplitude|
// once its argument 2 pi t / period + phase is finite at the ends (then it is in between).
double FormulaTrajectory::magnitude_bound(int axis, long last) const {
  const FormulaSpec& s = axes_[axis];
  const double first_value = value(axis, 0), last_value = value(axis, last);
  if (!std::isfinite(first_value) || !std::isfinite(last_value)) return std::nan("");
  using Shape = FormulaSpec::Shape;
  if (s.type == Shape::sine) return std::fabs(s.offset) + std::fabs(s.amplitude);
  if (s.type == Shape::step)
    return std::max({std::fabs(s.offset), std::fabs(s.offset + s.amplitude), std::fabs(s.offset - s.amplitude)});
  return std::max({std::fabs(s.offset), std::fabs(first_value), std::fabs(last_value)});
}

namespace {

struct Cell {
  std::string text;  // without surrounding blanks
  int column;        // 1-based, of the text's first character
};

std::vector<Cell> split_csv(const std::string& line) {
  std::vector<Cell> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::string raw = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = raw.find_first_not_of(" \t\r"), e = raw.find_last_not_of(" \t\r");
    if (b == std::string::npos) cells.push_back({std::string(), static_cast<int>(start) + 1});
    else cells.push_back({raw.substr(b, e - b + 1), static_cast<int>(start + b) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (line.find_first_not_of(" \t\r") == std::string::npos) cells.clear();
  return cells;
}

// A cell as it can go into a message: binary bytes shown as '?'.
std::string printable(std::string text) {
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
  return text;
}

// What a header column holds: the sample index k, the time t, or axis `axis`.
struct Column {
  enum class Kind { k, t, axis } kind = Kind::axis;
  int axis = -1;
};

// The header's columns, or nullopt after reporting what is wrong with it.
std::optional<std::vector<Column>> read_header(const std::vector<Cell>& header, const std::string& path,
                                               const std::vector<std::string>& axis_names, Diagnostics& d) {
  std::string axes_text;
  for (const auto& n : axis_names) axes_text += (axes_text.empty() ? "" : ", ") + n;
  for (const auto& cell : header)
    if (yaml::parse_finite_number(cell.text)) {
      d.error({path, 1, cell.column}, "trajectory file has no header row: '" + printable(cell.text) +
                                          "' is a number; the first line names the columns (the axes " + axes_text +
                                          ", and optionally k and t)");
      return std::nullopt;
    }
  bool ok = true;
  std::vector<Column> columns;
  std::size_t axis_columns = 0;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const Cell& cell = header[c];
    Column column;
    if (cell.text == "k") column.kind = Column::Kind::k;
    else if (cell.text == "t") column.kind = Column::Kind::t;
    else ++axis_columns;
    for (std::size_t before = 0; before < c; ++before)
      if (!cell.text.empty() && header[before].text == cell.text) {
        d.error({path, 1, cell.column}, "trajectory header: column '" + printable(cell.text) +
                                            "' appears twice (first as column " + std::to_string(before + 1) + ")");
        ok = false;
        break;
      }
    if (column.kind == Column::Kind::axis) {
      const auto named = std::find(axis_names.begin(), axis_names.end(), cell.text);
      if (cell.text.empty()) {
        d.error({path, 1, cell.column}, "trajectory header: column " + std::to_string(c + 1) + " has no axis name");
        ok = false;
      } else if (named == axis_names.end()) {
        d.error({path, 1, cell.column},
                "trajectory header: column '" + printable(cell.text) + "' names no axis of the subsystem" +
                    yaml::did_you_mean(cell.text, axis_names) + " (its axes: " + axes_text + "; k and t may come too)");
        ok = false;
      } else {
        column.axis = static_cast<int>(named - axis_names.begin());
      }
    }
    columns.push_back(column);
  }
  if (axis_columns != axis_names.size()) {
    d.error({path, 1, 1}, "trajectory header names " + std::to_string(axis_columns) + " axes; the subsystem has " +
                              std::to_string(axis_names.size()) + " (" + axes_text + ")");
    ok = false;
  }
  for (std::size_t a = 0; a < axis_names.size(); ++a)
    if (std::none_of(header.begin(), header.end(), [&](const Cell& cell) { return cell.text == axis_names[a]; })) {
      d.error({path, 1, 1}, "trajectory header has no column for axis '" + axis_names[a] + "'");
      ok = false;
    }
  if (!ok) return std::nullopt;
  return columns;
}

}  // namespace

std::shared_ptr<const TableTrajectory> read_csv_trajectory(const std::string& path,
                                                           const std::vector<std::string>& axis_names,
                                                           double sample_time, Diagnostics& d) {
  std::ifstream file(path);
  std::string line;
  if (!std::getline(file, line)) {
    d.error({path, 1, 1}, "trajectory file is empty; expected a header row");
    return nullptr;
  }
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark, as spreadsheets write
  const std::vector<Cell> header = split_csv(line);
  const auto roles = read_header(header, path, axis_names, d);
  if (!roles) return nullptr;
  std::vector<std::vector<double>> columns(axis_names.size());
  int line_number = 1, errors = 0;
  long sample = 0;
  constexpr int max_errors = 20;  // a wrong file has many bad rows; the first ones say enough
  while (std::getline(file, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (errors >= max_errors) {
      d.error({path, line_number, 1},
              "stopped checking the trajectory file after " + std::to_string(max_errors) + " problems");
      break;
    }
    const std::vector<Cell> cells = split_csv(line);
    if (cells.size() != header.size()) {
      d.error({path, line_number, 1},
              "row has " + std::to_string(cells.size()) + " columns; the header has " + std::to_string(header.size()));
      ++errors;
      ++sample;
      continue;
    }
    long resync = sample;  // after a wrong k, count on from it: one report per gap, not one per row after it
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const Column& role = (*roles)[c];
      auto v = yaml::parse_finite_number(cells[c].text);
      if (!v) {
        d.error({path, line_number, cells[c].column}, "'" + printable(cells[c].text) + "' is not a finite number");
        ++errors;
      } else if (role.kind == Column::Kind::axis && !(std::fabs(*v) <= max_signal_magnitude)) {
        d.error({path, line_number, cells[c].column}, "'" + printable(cells[c].text) +
                                                          "' is too large: trajectory values must be "
                                                          "within +-1e100 (the run squares them)");
        ++errors;
      } else if (role.kind == Column::Kind::axis) {
        columns[static_cast<std::size_t>(role.axis)].push_back(*v);
      } else if (role.kind == Column::Kind::k && *v != static_cast<double>(sample)) {
        d.error({path, line_number, cells[c].column}, "k = " + printable(cells[c].text) + " where " +
                                                          std::to_string(sample) +
                                                          " was expected: one row per sample, from k = 0");
        ++errors;
        if (*v >= 0 && *v <= 1e15 && std::floor(*v) == *v) resync = static_cast<long>(*v);
      } else if (role.kind == Column::Kind::t) {
        const double expected = static_cast<double>(sample) * sample_time;
        if (!(std::fabs(*v - expected) <= 1e-3 * sample_time)) {
          d.error({path, line_number, cells[c].column},
                  "t = " + printable(cells[c].text) + " where " + number_text(expected) +
                      " was expected: t is k · sample_time (k = " + std::to_string(sample) + ", sample_time " +
                      number_text(sample_time) + ")");
          ++errors;
        }
      }
    }
    sample = resync + 1;
  }
  if (errors) return nullptr;
  return std::make_shared<TableTrajectory>(std::move(columns));
}

}  // namespace kbc::sim
