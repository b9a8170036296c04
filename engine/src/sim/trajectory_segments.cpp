// Trajectories from pieces (see trajectory_segments.hpp).
#include "trajectory_segments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kbc::sim {

using yaml::Reader;

double SegmentPiece::value(double since, double duration) const {
  switch (shape) {
    case Shape::hold: return to;
    case Shape::ramp: return from + (to - from) * since / duration;
    case Shape::move: {
      if (since >= move_time) return to;
      // Trapezoidal velocity from rest to rest: accelerate for ramp_time, cruise, decelerate for ramp_time.
      const double cruise = 1.0 / (move_time - ramp_time);  // the fraction of the distance per unit time
      const double acceleration = cruise / ramp_time;
      double fraction;
      if (since < ramp_time) fraction = 0.5 * acceleration * since * since;
      else if (since < move_time - ramp_time)
        fraction = 0.5 * acceleration * ramp_time * ramp_time + cruise * (since - ramp_time);
      else fraction = 1.0 - 0.5 * acceleration * (move_time - since) * (move_time - since);
      return from + (to - from) * fraction;
    }
    case Shape::sine: return offset + amplitude * std::sin(2.0 * M_PI * since / period + phase);
    case Shape::chirp:  // linear in frequency: f0 at the start, f1 at the end of the piece
      return offset + amplitude * std::sin(2.0 * M_PI * (f0 * since + 0.5 * (f1 - f0) * since * since / duration));
  }
  return to;
}

SegmentTrajectory::SegmentTrajectory(std::vector<SegmentPiece> pieces, double sample_time)
    : pieces_(std::move(pieces)), dt_(sample_time) {
  long start = 0;
  for (const auto& p : pieces_) {
    starts_.push_back(start);
    start += p.samples;
  }
  if (!pieces_.empty()) {
    const SegmentPiece& last = pieces_.back();
    const double duration = static_cast<double>(last.samples) * dt_;
    end_ = last.shape == SegmentPiece::Shape::hold || last.shape == SegmentPiece::Shape::ramp ||
                   last.shape == SegmentPiece::Shape::move
               ? last.to
               : last.value(duration, duration);
  }
}

double SegmentTrajectory::value(int, long k) const {
  const auto after = std::upper_bound(starts_.begin(), starts_.end(), k);  // the first piece starting after k
  if (after == starts_.begin()) return pieces_.empty() ? 0.0 : pieces_.front().from;
  const std::size_t i = static_cast<std::size_t>(after - starts_.begin()) - 1;
  const SegmentPiece& p = pieces_[i];
  const long since = k - starts_[i];
  if (since >= p.samples) return end_;  // past the last piece
  return p.value(static_cast<double>(since) * dt_, static_cast<double>(p.samples) * dt_);
}

namespace {

class SegmentReader {
 public:
  SegmentReader(Reader& in, double sample_time) : in_(in), dt_(sample_time) {}

  std::optional<double> number(const YAML::Node& map, const char* key, const std::string& what) {
    auto v = Reader::get(map, key);
    if (!v) return std::nullopt;
    auto x = in_.number(*v, what + "." + key);
    if (!x) ok_ = false;
    return x;
  }

  // A number that must be greater than 0 (reported where it is not).
  std::optional<double> positive(const YAML::Node& map, const char* key, const std::string& what) {
    auto x = number(map, key, what);
    if (x && !(*x > 0)) {
      in_.error(*Reader::get(map, key), what + "." + key + " must be greater than 0");
      ok_ = false;
      return std::nullopt;
    }
    return x;
  }

  // A frequency in cycles per unit time: 0 or more, at most the Nyquist frequency 1 / (2 sample_time).
  std::optional<double> frequency(const YAML::Node& map, const char* key, const std::string& what) {
    auto x = number(map, key, what);
    if (x && (*x < 0 || *x > 0.5 / dt_ * (1 + 1e-12))) {
      char nyquist[32];
      std::snprintf(nyquist, sizeof nyquist, "%g", 0.5 / dt_);
      in_.error(*Reader::get(map, key), what + "." + key +
                                            " is a frequency in cycles per unit time, between 0 and the Nyquist " +
                                            "frequency 1/(2 sample_time) = " + nyquist);
      ok_ = false;
      return std::nullopt;
    }
    return x;
  }

  std::optional<long> samples(const YAML::Node& map, const std::string& what) {
    auto v = Reader::get(map, "samples");
    if (!v) return std::nullopt;
    const auto n = in_.integer(*v, what + ".samples");
    if (!n) {
      ok_ = false;
      return std::nullopt;
    }
    const auto count = *n;  // read once: GCC's profile-guided build saw the reset optional as maybe uninitialised
    if (count < 1 || count > 100000000) {
      in_.error(*v, what + ".samples must be between 1 and 100000000");
      ok_ = false;
      return std::nullopt;
    }
    return static_cast<long>(count);
  }

  // One piece, starting at `previous` (the end of the piece before it).
  std::optional<SegmentPiece> piece(const YAML::Node& node, const std::string& what, double previous) {
    static const std::vector<std::string> shapes = {"hold", "ramp", "move", "sine", "chirp"};
    ok_ = true;
    auto t = node.IsMap() ? Reader::get(node, "type") : std::nullopt;
    if (!t) {
      in_.error(node, what + " must be a map with a 'type' (hold, ramp, move, sine or chirp) and its 'samples'");
      return std::nullopt;
    }
    auto type = in_.text(*t, what + ".type");
    if (!type) return std::nullopt;
    const auto it = std::find(shapes.begin(), shapes.end(), *type);
    if (it == shapes.end()) {
      in_.error(*t, what + ": unknown piece type '" + *type + "'" + yaml::did_you_mean(*type, shapes) +
                        " (known: hold, ramp, move, sine, chirp)");
      return std::nullopt;
    }
    SegmentPiece p;
    p.shape = static_cast<SegmentPiece::Shape>(it - shapes.begin());
    p.from = previous;
    p.to = previous;
    p.offset = previous;
    using Shape = SegmentPiece::Shape;
    bool keys = true;
    switch (p.shape) {
      case Shape::hold: keys = in_.check_map(node, what, {"type", "samples"}, {"value"}); break;
      case Shape::ramp: keys = in_.check_map(node, what, {"type", "samples", "to"}, {}); break;
      case Shape::move:
        keys = in_.check_map(node, what, {"type", "to"}, {"samples", "velocity", "acceleration"});
        break;
      case Shape::sine:
        keys = in_.check_map(node, what, {"type", "samples", "amplitude", "period"}, {"offset", "phase"});
        break;
      case Shape::chirp:
        keys = in_.check_map(node, what, {"type", "samples", "amplitude", "f0", "f1"}, {"offset"});
        break;
    }
    if (!keys) return std::nullopt;
    auto n = samples(node, what);
    if (n) p.samples = *n;
    if (auto v = number(node, "value", what)) p.to = *v;
    if (auto v = number(node, "to", what)) p.to = *v;
    if (auto v = number(node, "amplitude", what)) p.amplitude = *v;
    if (auto v = number(node, "offset", what)) p.offset = *v;
    if (auto v = number(node, "phase", what)) p.phase = *v;
    if (auto v = positive(node, "period", what)) p.period = *v;
    if (auto v = frequency(node, "f0", what)) p.f0 = *v;
    if (auto v = frequency(node, "f1", what)) p.f1 = *v;
    if (p.shape == Shape::move && ok_) move(node, what, p, n.has_value());
    if (!ok_) return std::nullopt;
    return p;
  }

 private:
  // A move's profile: within `samples` (a quarter of the time accelerating, a quarter decelerating), or
  // as fast as the velocity and acceleration limits allow (its samples then follow from them).
  void move(const YAML::Node& node, const std::string& what, SegmentPiece& p, bool has_samples) {
    const auto velocity = positive(node, "velocity", what), acceleration = positive(node, "acceleration", what);
    if (!ok_) return;
    if (has_samples == (velocity || acceleration)) {
      in_.error(node, what + ": a move takes either its 'samples' or its 'velocity' and 'acceleration' limits");
      ok_ = false;
      return;
    }
    if (has_samples) {
      p.move_time = static_cast<double>(p.samples) * dt_;
      p.ramp_time = p.move_time / 4;
      return;
    }
    if (!velocity || !acceleration) {
      in_.error(node, what + ": a move by its limits needs both 'velocity' and 'acceleration'");
      ok_ = false;
      return;
    }
    const double distance = std::fabs(p.to - p.from);
    if (distance <= *velocity * *velocity / *acceleration) {  // never reaches the velocity limit: a triangle
      p.ramp_time = std::sqrt(distance / *acceleration);
      p.move_time = 2 * p.ramp_time;
    } else {
      p.ramp_time = *velocity / *acceleration;
      p.move_time = p.ramp_time + distance / *velocity;
    }
    const double n = std::ceil(p.move_time / dt_ - 1e-9);
    if (n > 1e8) {
      in_.error(node, what + ": this move would last more than 100000000 samples");
      ok_ = false;
      return;
    }
    p.samples = std::max(1L, static_cast<long>(n));
    if (distance == 0) p.move_time = p.ramp_time = 0;  // nothing to move: the piece holds
  }

  Reader& in_;
  double dt_;
  bool ok_ = true;
};

}  // namespace

std::shared_ptr<const Trajectory> read_segments(Reader& in, const YAML::Node& node, const std::string& what,
                                                double sample_time) {
  if (!in.check_map(node, what, {"type", "pieces"}, {"initial"})) return nullptr;
  double previous = 0;
  bool ok = true;
  if (auto v = Reader::get(node, "initial")) {
    if (auto x = in.number(*v, what + ".initial")) previous = *x;
    else ok = false;
  }
  const YAML::Node pieces = *Reader::get(node, "pieces");
  if (!pieces.IsSequence() || pieces.size() == 0) {
    in.error(pieces, what + ".pieces must be a list of at least one piece {type, samples, ...}");
    return nullptr;
  }
  SegmentReader reader(in, sample_time);
  std::vector<SegmentPiece> out;
  long total = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    auto p = reader.piece(pieces[i], what + ".pieces[" + std::to_string(i) + "]", previous);
    if (!p) {
      ok = false;
      continue;
    }
    const double duration = static_cast<double>(p->samples) * sample_time;
    using Shape = SegmentPiece::Shape;
    previous = p->shape == Shape::sine || p->shape == Shape::chirp ? p->value(duration, duration) : p->to;
    total += p->samples;
    out.push_back(*p);
  }
  if (ok && total > 100000000) {
    in.error(pieces, what + ": the pieces last " + std::to_string(total) + " samples; at most 100000000");
    ok = false;
  }
  if (!ok) return nullptr;
  return std::make_shared<SegmentTrajectory>(std::move(out), sample_time);
}

}  // namespace kbc::sim
