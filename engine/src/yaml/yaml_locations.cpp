// Where a YAML node, or a character inside a scalar's value, is in the file; see yaml_reader.hpp.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

#include "yaml/text_scan.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::yaml {

using detail::utf8_length_of;

SourceLocation Reader::where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {"--set", 0, 0};  // only values given on the command line have no mark
  return {file_, mark.line + 1, mark.column + 1};
}

std::size_t Reader::scalar_start(const YAML::Node& scalar) const {
  const YAML::Mark mark = scalar.Mark();
  if (mark.line < 0 || mark.pos < 0) return std::string::npos;
  std::size_t at = static_cast<std::size_t>(mark.pos);
  while (at < source_.size() && (source_[at] == '&' || source_[at] == '!')) {
    while (at < source_.size() && !std::isspace(static_cast<unsigned char>(source_[at]))) ++at;
    while (at < source_.size() && std::isspace(static_cast<unsigned char>(source_[at]))) ++at;
  }
  return at < source_.size() ? at : std::string::npos;
}

// Walks the file from the scalar's start alongside its value: characters YAML drops or rewrites
// (quotes, escapes, line breaks and indentation of folded lines and block scalars) are skipped.
// `exact` is false when the two stop agreeing; the caller then falls back to an estimate.
std::size_t Reader::source_position(const YAML::Node& scalar, int offset, bool& exact) const {
  exact = false;
  std::size_t p = scalar_start(scalar);
  if (p == std::string::npos || !scalar.IsScalar()) return p;
  const std::string& value = scalar.Scalar();
  const char style = source_[p];
  if (style == '"' || style == '\'') {
    ++p;
  } else if (style == '|' || style == '>') {
    p = source_.find('\n', p);
    if (p == std::string::npos) return p;
    ++p;
  }
  const std::size_t target = std::min(static_cast<std::size_t>(std::max(offset, 0)), value.size());
  std::size_t i = 0;
  while (i < target && p < source_.size()) {
    const char s = source_[p];
    if (style == '"' && s == '\\' && p + 1 < source_.size()) {
      const char e = source_[p + 1];
      if (e == '\n' || e == '\r') {  // escaped line break: joins the lines, adds nothing
        p += 2;
        while (p < source_.size() && std::isspace(static_cast<unsigned char>(source_[p]))) ++p;
        continue;
      }
      const std::size_t digits = e == 'x' ? 2 : e == 'u' ? 4 : e == 'U' ? 8 : 0;
      unsigned long code = 0;
      if (digits) code = std::strtoul(source_.substr(p + 2, digits).c_str(), nullptr, 16);
      i += digits ? utf8_length_of(code) : e == 'N' || e == '_' ? 2 : e == 'L' || e == 'P' ? 3 : 1;
      p += 2 + digits;
    } else if (style == '\'' && s == '\'' && p + 1 < source_.size() && source_[p + 1] == '\'') {
      p += 2;
      ++i;
    } else if (s == value[i]) {
      ++p;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(s))) {
      ++p;  // indentation, or a line break folded into a space
    } else if (std::isspace(static_cast<unsigned char>(value[i]))) {
      ++i;
    } else {
      return p;
    }
  }
  // At the target: step over indentation to the character itself.
  while (i == target && i < value.size() && p < source_.size() && source_[p] != value[i] &&
         std::isspace(static_cast<unsigned char>(source_[p])))
    ++p;
  exact = i == target;
  return p;
}

SourceLocation Reader::location_of(std::size_t position) const {
  position = std::min(position, source_.size());
  const std::size_t newline = position == 0 ? std::string::npos : source_.rfind('\n', position - 1);
  const std::size_t line_start = newline == std::string::npos ? 0 : newline + 1;
  const auto end = source_.begin() + static_cast<std::ptrdiff_t>(position);
  const int line = static_cast<int>(std::count(source_.begin(), end, '\n')) + 1;
  return {file_, line, static_cast<int>(position - line_start) + 1};
}

SourceLocation Reader::where_in_scalar(const YAML::Node& scalar, int offset) const {
  SourceLocation at = where(scalar);
  if (at.line == 0) return at;
  bool exact = false;
  const std::size_t p = source_position(scalar, offset, exact);
  if (exact && p < source_.size()) return location_of(p);
  const std::size_t start = scalar_start(scalar);
  const bool quoted = start != std::string::npos && (source_[start] == '"' || source_[start] == '\'');
  at.column += (quoted ? 1 : 0) + offset;  // an estimate on the scalar's first line
  return at;
}

bool Reader::cut_at_flow_comma(const YAML::Node& scalar) const {
  const std::size_t start = scalar_start(scalar);
  if (start == std::string::npos || !scalar.IsScalar() || std::strchr("\"'|>", source_[start])) return false;
  bool exact = false;
  std::size_t p = source_position(scalar, static_cast<int>(scalar.Scalar().size()), exact);
  if (!exact) return false;
  while (p < source_.size() && (source_[p] == ' ' || source_[p] == '\t')) ++p;
  return p < source_.size() && source_[p] == ',';
}

}  // namespace kbc::yaml
