// Fault injection (see faults.hpp).
#include "kbc/sim/faults.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

namespace kbc::sim {

const std::vector<std::string>& fault_kind_names() {
  static const std::vector<std::string> names = {"measurement_nan", "measurement_spike", "predictor_nan",  "host_throw",
                                                 "sensor_stuck",    "sensor_bias",       "sensor_saturate"};
  return names;
}

const char* to_string(FaultKind kind) { return fault_kind_names()[static_cast<std::size_t>(kind)].c_str(); }

std::optional<FaultKind> parse_fault_kind(const std::string& name) {
  const auto& names = fault_kind_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<FaultKind>(it - names.begin());
}

std::ostream& operator<<(std::ostream& out, FaultKind kind) { return out << to_string(kind); }

double FaultSpec::apply(double reading, double held) const {
  switch (kind) {
    case FaultKind::measurement_nan: return std::nan("");
    case FaultKind::measurement_spike: return value;
    case FaultKind::sensor_stuck: return has_value ? value : held;
    case FaultKind::sensor_bias: return reading + value;
    case FaultKind::sensor_saturate: return std::clamp(reading, low, high);
    case FaultKind::predictor_nan:
    case FaultKind::host_throw: break;
  }
  return reading;
}

double FaultyPredictor::predict(PredictorState& s, int axis, double reference) const noexcept {
  for (const auto& f : faults_)
    if (f.kind == FaultKind::predictor_nan && f.active(*sample_, axis)) return std::nan("");
  return inner_->predict(s, axis, reference);
}

}  // namespace kbc::sim
