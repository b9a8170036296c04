// Numbers as text, both ways (internal to the engine): how kbc reads the numbers of its files and
// expressions, and how messages print numbers so that they read back as the same values.
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace kbc {

// How a number's text reads. Numbers are decimal (no hex, NaN or Inf) and must be representable as a
// normal double: a value whose magnitude is below the smallest normal double (2.2250738585072014e-308),
// such as 1e-400 or the subnormal 1e-310, is refused as too small rather than read as 0 or with reduced
// precision; 0 itself, written any way (0, 0.0, -0e5), is accepted.
enum class NumberText { number, not_a_number, not_finite, too_large, too_small };

inline NumberText read_number(const std::string& text, double& value) {
  // strtod also reads "nan", "inf" and hex floats; a knowledge engineer means none of them.
  if (text.empty() || text.find_first_not_of("0123456789.+-eE") != std::string::npos) {
    std::string lower = text;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool named = lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos;
    return named ? NumberText::not_finite : NumberText::not_a_number;
  }
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end != begin + text.size()) return NumberText::not_a_number;
  if (std::isinf(value)) return NumberText::too_large;
  // Below the normal range strtod rounds to a subnormal or to 0 (glibc also sets ERANGE, not every
  // library does): refused unless the text is a zero, all its digits before the exponent zeros.
  const bool zero_text = text.substr(0, text.find_first_of("eE")).find_first_of("123456789") == std::string::npos;
  if (value != 0 ? std::fabs(value) < std::numeric_limits<double>::min() : !zero_text) return NumberText::too_small;
  return NumberText::number;
}

// The shortest text that reads back as `value` ("0.1", "1e+300", "0.6000000000000001"); "inf",
// "-inf" and "nan" only for those values, never for a finite one.
inline std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

}  // namespace kbc
