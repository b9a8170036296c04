// The loop's delay and the stability of its d-step inverse (see loop_check.hpp).
#include "kbc/sim/loop_check.hpp"

#include <algorithm>
#include <cmath>

namespace kbc::sim {

namespace {

int delay_of(const Subsystem& subsystem, int axis, int probe) {
  const int axes = subsystem.axes();
  auto still = subsystem.make_state(), moved = subsystem.make_state();
  std::vector<double> zero(axes, 0.0), step(axes, 0.0), y0(axes), y1(axes);
  step[axis] = 1.0;
  for (int k = 1; k <= probe; ++k) {
    subsystem.step(*still, zero.data());
    subsystem.step(*moved, step.data());
    subsystem.output(*still, y0.data());
    subsystem.output(*moved, y1.data());
    if (std::fabs(y1[axis] - y0[axis]) > 1e-12) return k;
  }
  return 0;
}

// X(k+d) with the reference of `axis` held at `reference` from the state `from` (the others at 0).
double ahead(const Subsystem& subsystem, const SubsystemState& from, SubsystemState& scratch, int axis,
             double reference, int horizon, std::vector<double>& r, std::vector<double>& y) {
  scratch.assign(from);
  std::fill(r.begin(), r.end(), 0.0);
  r[axis] = reference;
  for (int i = 0; i < horizon; ++i) subsystem.step(scratch, r.data());
  subsystem.output(scratch, y.data());
  return y[axis];
}

}  // namespace

std::vector<LoopCheck> check_loop(const Subsystem& subsystem, int horizon, int probe) {
  std::vector<LoopCheck> out;
  const int axes = subsystem.axes();
  std::vector<double> r(axes), y(axes);
  for (int axis = 0; axis < axes; ++axis) {
    LoopCheck c;
    c.axis = axis;
    c.delay = delay_of(subsystem, axis, probe);
    auto state = subsystem.make_state(), scratch = subsystem.make_state();
    double early = 0, late = 0;
    for (int k = 0; k < probe; ++k) {
      double reference = 1e6;  // the impulse that starts the probe: large beside any process noise
      if (k > 0) {             // the exact inverse: the reference whose prediction is Xd = 0
        const double at0 = ahead(subsystem, *state, *scratch, axis, 0.0, horizon, r, y);
        const double at1 = ahead(subsystem, *state, *scratch, axis, 1.0, horizon, r, y);
        const double gain = at1 - at0;
        reference = std::fabs(gain) > 1e-12 ? -at0 / gain : 0.0;
      }
      if (!std::isfinite(reference) || std::fabs(reference) > 1e150) {
        c.inverse_stable = false;
        c.inverse_growth = INFINITY;
        break;
      }
      if (k < probe / 4) early = std::max(early, std::fabs(reference));
      if (k >= probe - probe / 4) late = std::max(late, std::fabs(reference));
      std::fill(r.begin(), r.end(), 0.0);
      r[axis] = reference;
      subsystem.step(*state, r.data());
    }
    if (c.inverse_stable) {
      c.inverse_growth = early > 0 ? late / early : 0;
      c.inverse_stable = c.inverse_growth < 1.0;  // a stable inverse decays; one on the circle does not
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace kbc::sim
