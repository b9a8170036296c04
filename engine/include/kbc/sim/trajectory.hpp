// Desired trajectories Xd(k), t = k · sample_time: step (square wave), ramp, parabola, sine, csv.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kbc/rules/diagnostics.hpp"

namespace kbc::sim {

// The largest |Xd(k)| and |X(k)| a scenario may give: a run squares and sums their differences over up to
// 10^8 samples, and (2e100)^2 * 10^8 is far from overflowing.
inline constexpr double max_signal_magnitude = 1e100;

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double value(int axis, long k) const = 0;
  // Samples available (CSV); a formula trajectory has no end.
  virtual long length() const { return -1; }
  // An upper bound of |Xd(k)| over k = 0..last on `axis`: NaN or infinite when some value is not finite.
  virtual double magnitude_bound(int axis, long last) const;
};

struct FormulaSpec {
  enum class Shape { step, ramp, parabola, sine };
  Shape type = Shape::step;  // chosen once when the scenario is read: value() runs every sample
  double amplitude = 0, period = 0, offset = 0, slope = 0, coefficient = 0, start = 0, phase = 0;
};

class FormulaTrajectory final : public Trajectory {
 public:
  FormulaTrajectory(std::vector<FormulaSpec> axes, double sample_time) : axes_(std::move(axes)), dt_(sample_time) {}
  double value(int axis, long k) const override;
  double magnitude_bound(int axis, long last) const override;  // from the shape, without visiting every k

 private:
  std::vector<FormulaSpec> axes_;
  double dt_;
};

class TableTrajectory final : public Trajectory {
 public:
  explicit TableTrajectory(std::vector<std::vector<double>> columns) : columns_(std::move(columns)) {}
  double value(int axis, long k) const override { return columns_[axis][static_cast<std::size_t>(k)]; }
  long length() const override { return columns_.empty() ? 0 : static_cast<long>(columns_[0].size()); }

 private:
  std::vector<std::vector<double>> columns_;
};

// Reads a CSV trajectory: a header row that names each axis of `axis_names` once, in any order, and
// optionally a `k` column (the sample index: 0, 1, 2, ...) and a `t` column (k · sample_time, to a
// thousandth of sample_time); then one row per sample from k = 0, finite numbers only (axis values within
// +-max_signal_magnitude). Every problem is
// reported at FILE:LINE:COL (the first 20 in the rows); nullptr then.
std::shared_ptr<const TableTrajectory> read_csv_trajectory(const std::string& path,
                                                           const std::vector<std::string>& axis_names,
                                                           double sample_time, Diagnostics& diagnostics);

}  // namespace kbc::sim
