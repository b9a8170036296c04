// Strict YAML reading with located diagnostics; see yaml_reader.hpp.
#include "yaml/yaml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace kbc::yaml {

namespace {
std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }
}  // namespace

std::optional<YAML::Node> Reader::parse(const std::string& text) {
  source_ = text;
  if (text.size() > max_document_bytes) {
    diagnostics_.error({file_, 1, 1}, "file is larger than " + std::to_string(max_document_bytes) + " bytes");
    return std::nullopt;
  }
  if (text.find('\0') != std::string::npos) {
    diagnostics_.error({file_, 1, 1}, "file contains a NUL byte; expected YAML text");
    return std::nullopt;
  }
  try {
    YAML::Node root = YAML::Load(text);
    if (!check_depth(root, 0)) return std::nullopt;
    if (root.IsNull()) {
      diagnostics_.error({file_, 1, 1}, "file is empty; expected a YAML map");
      return std::nullopt;
    }
    return root;
  } catch (const YAML::Exception& e) {
    SourceLocation at{file_, e.mark.line >= 0 ? e.mark.line + 1 : 1, e.mark.column >= 0 ? e.mark.column + 1 : 1};
    std::string message = e.msg;
    if (message == "illegal map value" || message.find("tab") != std::string::npos) {
      const auto line_start = [&] {
        std::size_t pos = 0;
        for (int l = 0; l < e.mark.line && pos != std::string::npos; ++l) pos = text.find('\n', pos) + 1;
        return pos;
      }();
      const auto line_end = text.find('\n', line_start);
      if (text.substr(line_start, line_end - line_start).find('\t') != std::string::npos)
        message += " (YAML does not allow tabs for indentation)";
    }
    diagnostics_.error(at, "YAML syntax error: " + message);
    return std::nullopt;
  } catch (const std::exception& e) {
    diagnostics_.error({file_, 1, 1}, std::string("cannot parse YAML: ") + e.what());
    return std::nullopt;
  }
}

std::optional<YAML::Node> Reader::parse_file() {
  std::ifstream in(file_, std::ios::binary);
  if (!in) {
    diagnostics_.missing_input({file_, 0, 0}, "cannot open file: " + std::string(std::strerror(errno)));
    return std::nullopt;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    diagnostics_.missing_input({file_, 0, 0}, "cannot read file");
    return std::nullopt;
  }
  return parse(buffer.str());
}

bool Reader::check_depth(const YAML::Node& node, int depth) {
  if (depth > max_nesting_depth) {
    error(node, "nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
    return false;
  }
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      if (!check_depth(it->first, depth + 1) || !check_depth(it->second, depth + 1)) return false;
  } else if (node.IsSequence()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      if (!check_depth(*it, depth + 1)) return false;
  }
  return true;
}

SourceLocation Reader::where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {"--set", 0, 0};  // only values given on the command line have no mark
  return {file_, mark.line + 1, mark.column + 1};
}

SourceLocation Reader::where_in_scalar(const YAML::Node& scalar, int offset) const {
  SourceLocation at = where(scalar);
  if (at.line == 0) return at;
  const YAML::Mark mark = scalar.Mark();
  const char first = mark.pos >= 0 && static_cast<std::size_t>(mark.pos) < source_.size() ? source_[mark.pos] : ' ';
  if (first == '"' || first == '\'') {
    at.column += 1 + offset;
  } else if (first == '|' || first == '>') {
    at.line += 1;  // block scalar: the text starts on the next line; column unknown
    at.column = 0;
  } else {
    at.column += offset;
  }
  return at;
}

void Reader::error(const YAML::Node& node, const std::string& message) { diagnostics_.error(where(node), message); }
void Reader::warning(const YAML::Node& node, const std::string& message) { diagnostics_.warning(where(node), message); }

std::optional<YAML::Node> Reader::get(const YAML::Node& map, std::string_view key) {
  if (!map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return std::nullopt;
}

bool Reader::check_open_map(const YAML::Node& node, std::string_view what) {
  if (!node.IsMap()) {
    error(node, std::string(what) + " must be a map");
    return false;
  }
  std::set<std::string> seen;
  bool ok = true;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) {
      error(it->first, std::string(what) + ": keys must be plain names");
      ok = false;
      continue;
    }
    if (!seen.insert(it->first.Scalar()).second) {
      error(it->first, std::string(what) + ": duplicate key " + quoted(it->first.Scalar()));
      ok = false;
    }
  }
  return ok;
}

bool Reader::check_map(const YAML::Node& node, std::string_view what, std::initializer_list<std::string_view> required,
                       std::initializer_list<std::string_view> optional) {
  if (!check_open_map(node, what)) return false;
  bool ok = true;
  std::vector<std::string> known;
  for (auto k : required) known.emplace_back(k);
  for (auto k : optional) known.emplace_back(k);
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string& key = it->first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      error(it->first, std::string(what) + ": unknown key " + quoted(key) + did_you_mean(key, known));
      ok = false;
    }
  }
  for (auto k : required) {
    if (!get(node, k)) {
      error(node, std::string(what) + ": missing required key " + quoted(k));
      ok = false;
    }
  }
  return ok;
}

std::optional<double> parse_finite_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end != begin + text.size() || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  // strtod accepts "nan", "inf", hex floats; a knowledge engineer means none of them.
  for (char ch : text)
    if (!(std::isdigit(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '+' || ch == 'e' || ch == 'E'))
      return std::nullopt;
  return value;
}

std::optional<double> Reader::number(const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar() || node.Tag() == "!") {
    error(node, std::string(what) + " must be a number");
    return std::nullopt;
  }
  const std::string& s = node.Scalar();
  auto value = parse_finite_number(s);
  if (!value) {
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      error(node, std::string(what) + " must be a finite number, got " + quoted(s));
    else
      error(node, std::string(what) + " must be a number, got " + quoted(s));
  }
  return value;
}

std::optional<long long> Reader::integer(const YAML::Node& node, std::string_view what) {
  auto value = number(node, what);
  if (!value) return std::nullopt;
  if (std::floor(*value) != *value || std::fabs(*value) > 9.0e15) {
    error(node, std::string(what) + " must be a whole number, got " + quoted(node.Scalar()));
    return std::nullopt;
  }
  return static_cast<long long>(*value);
}

std::optional<std::string> Reader::text(const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) {
    error(node, std::string(what) + " must be a text value");
    return std::nullopt;
  }
  return node.Scalar();
}

std::optional<bool> Reader::boolean(const YAML::Node& node, std::string_view what) {
  if (node.IsScalar() && node.Tag() != "!") {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  error(node, std::string(what) + " must be true or false");
  return std::nullopt;
}

std::optional<std::vector<double>> Reader::numbers(const YAML::Node& node, std::string_view what, bool allow_scalar) {
  if (allow_scalar && node.IsScalar()) {
    auto v = number(node, what);
    if (!v) return std::nullopt;
    return std::vector<double>{*v};
  }
  if (!node.IsSequence()) {
    error(node, std::string(what) + " must be a list of numbers");
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (auto it = node.begin(); it != node.end(); ++it) {
    auto v = number(*it, what);
    if (v) out.push_back(*v); else ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) { best_distance = d; best = c; }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

}  // namespace kbc::yaml
