// Scans of a YAML file's raw text; see text_scan.hpp.
#include "yaml/text_scan.hpp"

#include <cctype>
#include <cstring>
#include <vector>

namespace kbc::yaml::detail {

std::size_t utf8_length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  // Overlong forms, UTF-16 surrogates and code points above U+10FFFF.
  const unsigned char d = byte(i + 1);
  if ((c == 0xE0 && d < 0xA0) || (c == 0xED && d >= 0xA0) || (c == 0xF0 && d < 0x90) || (c == 0xF4 && d >= 0x90))
    return 0;
  return n;
}

std::size_t utf8_length_of(unsigned long code_point) {
  return code_point < 0x80 ? 1 : code_point < 0x800 ? 2 : code_point < 0x10000 ? 3 : 4;
}

std::size_t closing_quote(const std::string& text, std::size_t open) {
  const char q = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') {
      ++i;
      continue;
    }
    if (text[i] != q) continue;
    if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
      ++i;
      continue;
    }
    return i;
  }
  return std::string::npos;
}

std::optional<std::size_t> open_flow_bracket(const std::string& text, std::size_t upto) {
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < upto && i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '"' || c == '\'') && (i == 0 || std::strchr(" \t\n[{,:", text[i - 1]))) {
      const std::size_t close = closing_quote(text, i);
      if (close == std::string::npos) break;
      i = close;
    } else if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])))) {
      while (i < upto && text[i] != '\n') ++i;
    } else if (c == '[' || c == '{') {
      open.push_back(i);
    } else if ((c == ']' || c == '}') && !open.empty()) {
      if ((c == ']') != (text[open.back()] == '[')) return open.back();  // this closer does not match
      open.pop_back();
    }
  }
  if (open.empty()) return std::nullopt;
  return open.back();
}

}  // namespace kbc::yaml::detail
