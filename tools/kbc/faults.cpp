// Fault injection (see faults.hpp).
#include "faults.hpp"

#include <cmath>

namespace kbc {

double FaultyPredictor::predict(PredictorState& s, int axis, double reference) const noexcept {
  for (const auto& f : faults_)
    if (f.kind == "predictor_nan" && f.active(*sample_, axis)) return std::nan("");
  return inner_->predict(s, axis, reference);
}

}  // namespace kbc
