// The rule language's built-in functions (rules/README.md), as the expression machines compute them and
// as compiled rule bases (kbc/rules/compiled.hpp) call them: one definition for both.
#pragma once

#include <algorithm>
#include <cmath>

#include "kbc/rules/expression.hpp"

namespace kbc {

// pow, exp and log as the C library computes them at run time, out of line (builtins.cpp). The
// compiler may not see their arguments: with a constant one it would fold the call, or turn pow(x, 2)
// into x * x, results that differ in the last bit from the library's for some arguments. The
// expression machines call the library with run-time values, so compiled code calls it through these.
double runtime_pow(double x, double y) noexcept;
double runtime_exp(double x) noexcept;
double runtime_log(double x) noexcept;

// x ^ y and pow(x, y): the square exactly as x * x (correctly rounded, as GCC computes std::pow(x, 2)
// in C++, where the library's pow may differ in the last bit), any other power by the library. Inline,
// so that compiled code with a constant 2 is one multiplication.
inline double power(double x, double y) noexcept { return y == 2.0 ? x * x : runtime_pow(x, y); }

inline double call_builtin(Builtin id, const double* a, int n) noexcept {
  switch (id) {
    case Builtin::abs: return std::fabs(a[0]);
    case Builtin::min: return *std::min_element(a, a + n);
    case Builtin::max: return *std::max_element(a, a + n);
    case Builtin::sign: return a[0] > 0 ? 1.0 : a[0] < 0 ? -1.0 : 0.0;
    case Builtin::sqrt: return std::sqrt(a[0]);
    case Builtin::exp: return runtime_exp(a[0]);
    case Builtin::log: return runtime_log(a[0]);
    case Builtin::clamp: return std::min(std::max(a[0], a[1]), a[2]);
    case Builtin::pow: return power(a[0], a[1]);
    case Builtin::floor: return std::floor(a[0]);
    case Builtin::ceil: return std::ceil(a[0]);
  }
  return 0.0;
}

}  // namespace kbc
