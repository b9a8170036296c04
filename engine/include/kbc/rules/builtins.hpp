// The rule language's built-in functions (rules/README.md), as the expression machines compute them and
// as compiled rule bases (kbc/rules/compiled.hpp) call them: one definition for both.
#pragma once

#include <algorithm>
#include <cmath>

#include "kbc/rules/expression.hpp"

namespace kbc {

inline double call_builtin(Builtin id, const double* a, int n) noexcept {
  switch (id) {
    case Builtin::abs: return std::fabs(a[0]);
    case Builtin::min: return *std::min_element(a, a + n);
    case Builtin::max: return *std::max_element(a, a + n);
    case Builtin::sign: return a[0] > 0 ? 1.0 : a[0] < 0 ? -1.0 : 0.0;
    case Builtin::sqrt: return std::sqrt(a[0]);
    case Builtin::exp: return std::exp(a[0]);
    case Builtin::log: return std::log(a[0]);
    case Builtin::clamp: return std::min(std::max(a[0], a[1]), a[2]);
    case Builtin::pow: return std::pow(a[0], a[1]);
    case Builtin::floor: return std::floor(a[0]);
    case Builtin::ceil: return std::ceil(a[0]);
  }
  return 0.0;
}

}  // namespace kbc
