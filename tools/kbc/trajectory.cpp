// Formula trajectories (see trajectory.hpp); CSV tables are read by the scenario loader.
#include "trajectory.hpp"

#include <cmath>

namespace kbc {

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

}  // namespace kbc
