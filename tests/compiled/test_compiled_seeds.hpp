// What tests/compiled/make_compiled_tests.cpp compiles and tests/sim/test_compiled.cpp draws again.
#pragma once

#include <cstdint>

namespace kbc_test {
inline constexpr std::uint32_t expression_seed = 20261215u;
inline constexpr int expression_count = 4000;
inline constexpr int random_seeds = 60;  // rule bases 1..60, six of them with more than 64 rules
inline constexpr int shared_seeds = 30;  // then 61..90: shared_conditions_rule_base()
}  // namespace kbc_test
