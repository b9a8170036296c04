// A trajectory built from pieces, so that a held-out case needs no CSV (scenario `trajectory: {type:
// segments, initial, pieces: [...]}`). Each piece lasts `samples` samples and starts where the one
// before ended (at `initial` for the first): hold, ramp (linear to a value), move (a trapezoidal
// velocity profile from rest to rest), sine and chirp. Rates (period, f0, f1, velocity, acceleration)
// are per unit of time, t = k · sample_time, as in the other trajectory types. After the last piece the
// trajectory holds its end value. One such trajectory serves every axis, or one per axis by name.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kbc/sim/trajectory.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::sim {

struct SegmentPiece {
  enum class Shape { hold, ramp, move, sine, chirp };
  Shape shape = Shape::hold;
  long samples = 1;
  double from = 0, to = 0;  // the value at the piece's start, and hold/ramp/move's end value
  double amplitude = 0, period = 1, phase = 0, offset = 0, f0 = 0, f1 = 0;  // sine, chirp
  double move_time = 0, ramp_time = 0;                // move: the profile's length and its acceleration phase (time)
  double value(double since, double duration) const;  // `since` the piece's start, 0 <= since < duration
};

class SegmentTrajectory final : public Trajectory {
 public:
  SegmentTrajectory(std::vector<SegmentPiece> pieces, double sample_time);
  double value(int axis, long k) const override;  // the same for every axis

 private:
  std::vector<SegmentPiece> pieces_;
  std::vector<long> starts_;  // the first sample of each piece
  double dt_, end_ = 0;
};

// One single-axis trajectory per axis (axis a reads axis 0 of parts[a]).
class AxesTrajectory final : public Trajectory {
 public:
  explicit AxesTrajectory(std::vector<std::shared_ptr<const Trajectory>> parts) : parts_(std::move(parts)) {}
  double value(int axis, long k) const override { return parts_[static_cast<std::size_t>(axis)]->value(0, k); }

 private:
  std::vector<std::shared_ptr<const Trajectory>> parts_;
};

// Reads {type: segments, initial, pieces}; nullptr with located errors.
std::shared_ptr<const Trajectory> read_segments(yaml::Reader& in, const YAML::Node& node, const std::string& what,
                                                double sample_time);

}  // namespace kbc::sim
