// Where a YAML node, or a character inside a scalar's value, is in the file; see yaml_reader.hpp.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

#include "yaml/text_scan.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::yaml {

using detail::utf8_length_of;

namespace {

// Whether `node` is `root` or inside it (aliases included: they are the same nodes).
bool contains(const YAML::Node& root, const YAML::Node& node, int depth = 0) {
  if (root.is(node)) return true;
  if (depth > max_nesting_depth || !(root.IsMap() || root.IsSequence())) return false;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (root.IsSequence() ? contains(*it, node, depth + 1)
                          : contains(it->first, node, depth + 1) || contains(it->second, node, depth + 1))
      return true;
  }
  return false;
}

}  // namespace

void Reader::add_command_line_node(const YAML::Node& node, std::string option, std::string text) {
  command_line_text_size_ = std::max(command_line_text_size_, text.size());
  command_line_.push_back({node, std::move(option), std::move(text)});
}

const Reader::CommandLineNode* Reader::command_line_node(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  // A node of the file past the longest command-line text cannot be one (the walk is not needed).
  if (command_line_.empty() || (!mark.is_null() && static_cast<std::size_t>(mark.pos) > command_line_text_size_))
    return nullptr;
  for (auto c = command_line_.rbegin(); c != command_line_.rend(); ++c)  // the latest option wins
    if (contains(c->node, node)) return &*c;
  return nullptr;
}

SourceLocation Reader::where(const YAML::Node& node) const {
  if (const CommandLineNode* c = command_line_node(node)) return {c->option, 0, 0};
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {"--set", 0, 0};  // made by an option, not read from the file
  return {file_, mark.line + 1, mark.column + 1};
}

const std::string& Reader::source_of(const YAML::Node& node) const {
  const CommandLineNode* c = command_line_node(node);
  return c ? c->text : source_;
}

std::size_t Reader::scalar_start(const YAML::Node& scalar) const {
  const YAML::Mark mark = scalar.Mark();
  if (mark.line < 0 || mark.pos < 0) return std::string::npos;
  const std::string& source = source_of(scalar);
  std::size_t at = static_cast<std::size_t>(mark.pos);
  while (at < source.size() && (source[at] == '&' || source[at] == '!')) {
    while (at < source.size() && !std::isspace(static_cast<unsigned char>(source[at]))) ++at;
    while (at < source.size() && std::isspace(static_cast<unsigned char>(source[at]))) ++at;
  }
  return at < source.size() ? at : std::string::npos;
}

bool Reader::quoted(const YAML::Node& scalar) const {
  if (scalar.Tag() != "!") return false;
  const std::size_t start = scalar_start(scalar);
  return start == std::string::npos || source_of(scalar)[start] == '"' || source_of(scalar)[start] == '\'';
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
  if (command_line_node(scalar)) return false;
  const std::size_t start = scalar_start(scalar);
  if (start == std::string::npos || !scalar.IsScalar() || std::strchr("\"'|>", source_[start])) return false;
  bool exact = false;
  std::size_t p = source_position(scalar, static_cast<int>(scalar.Scalar().size()), exact);
  if (!exact) return false;
  while (p < source_.size() && (source_[p] == ' ' || source_[p] == '\t')) ++p;
  return p < source_.size() && source_[p] == ',';
}

}  // namespace kbc::yaml
