// The out-of-line library calls of kbc/rules/builtins.hpp. noinline (and, with GCC, noipa: not even
// link-time optimisation looks inside) so that no caller's constant reaches the library call.
#include <cmath>

#include "kbc/rules/builtins.hpp"

#if defined(__GNUC__) && !defined(__clang__)
#define KBC_OPAQUE __attribute__((noinline, noipa))
#elif defined(__GNUC__)
#define KBC_OPAQUE __attribute__((noinline))
#else
#define KBC_OPAQUE
#endif

namespace kbc {

KBC_OPAQUE double runtime_pow(double x, double y) noexcept { return std::pow(x, y); }
KBC_OPAQUE double runtime_exp(double x) noexcept { return std::exp(x); }
KBC_OPAQUE double runtime_log(double x) noexcept { return std::log(x); }

}  // namespace kbc
