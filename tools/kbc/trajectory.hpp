// Desired trajectories Xd(k), t = k · sample_time: step (square wave), ramp, parabola, sine, csv.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace kbc {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual double value(int axis, long k) const = 0;
  // Samples available (CSV); a formula trajectory has no end.
  virtual long length() const { return -1; }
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

}  // namespace kbc
