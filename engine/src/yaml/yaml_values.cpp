// Typed values and checked maps from YAML nodes, each problem reported at its node; see yaml_reader.hpp.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "yaml/text_scan.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::yaml {

using detail::in_quotes;

namespace {

// A tag as it is written: yaml-cpp expands `!!str` to `tag:yaml.org,2002:str`.
std::string tag_text(const std::string& tag) {
  const std::string standard = "tag:yaml.org,2002:";
  return in_quotes(tag.rfind(standard, 0) == 0 ? "!!" + tag.substr(standard.size()) : tag);
}

}  // namespace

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
    error(node, std::string(what) + " must be a map, got " + describe(node));
    return false;
  }
  bool ok = true;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) {
      error(it->first, std::string(what) + ": keys must be plain names, got " + describe(it->first));
      ok = false;
    }
  }
  return ok;
}

bool Reader::check_map(const YAML::Node& node, std::string_view what, std::initializer_list<std::string_view> required,
                       std::initializer_list<std::string_view> optional) {
  if (!node.IsMap()) return check_open_map(node, what);
  bool ok = check_open_map(node, what);
  std::vector<std::string> known;
  for (auto k : required) known.emplace_back(k);
  for (auto k : optional) known.emplace_back(k);
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string& key = it->first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      error(it->first, std::string(what) + ": unknown key " + in_quotes(key) + did_you_mean(key, known));
      ok = false;
    }
  }
  for (auto k : required) {
    if (!get(node, k)) {
      error(node, std::string(what) + ": missing required key " + in_quotes(k));
      ok = false;
    }
  }
  return ok;
}

std::string describe(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return in_quotes(text);
}

std::optional<double> parse_finite_number(const std::string& text) {
  double value = 0;
  if (read_number(text, value) != NumberText::number) return std::nullopt;
  return value;
}

std::optional<double> Reader::number(const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) {
    error(node, std::string(what) + " must be a number, got " + describe(node));
    return std::nullopt;
  }
  const std::string& s = node.Scalar();
  if (quoted(node)) {  // text, even when it reads like a number
    const std::size_t start = scalar_start(node);
    const std::string q(1, start == std::string::npos ? '"' : source_of(node)[start]);
    error(node, std::string(what) + " must be a number, got the quoted text " + q + s + q +
                    (parse_finite_number(s) ? " (remove the quotes)" : ""));
    return std::nullopt;
  }
  if (node.Tag() != "?") {  // `!!str 300`, `!weird 0.6`: a tag says the value is something else
    error(node, std::string(what) + " must be a number, got " + in_quotes(s) + " tagged " + tag_text(node.Tag()) +
                    (parse_finite_number(s) ? " (remove the tag)" : ""));
    return std::nullopt;
  }
  double value = 0;
  switch (read_number(s, value)) {
    case NumberText::number: return value;
    case NumberText::not_finite:
      error(node, std::string(what) + " must be a finite number, got " + in_quotes(s));
      break;
    case NumberText::too_large:
      error(node, std::string(what) + " must be a finite number, got " + in_quotes(s) + ", which is too large");
      break;
    case NumberText::too_small:
      error(node, std::string(what) + " must be a number, got " + in_quotes(s) +
                      ", which is too small to represent (write 0, or a magnitude of at least " +
                      number_text(std::numeric_limits<double>::min()) + ")");
      break;
    case NumberText::not_a_number: error(node, std::string(what) + " must be a number, got " + in_quotes(s)); break;
  }
  return std::nullopt;
}

std::optional<long long> Reader::integer(const YAML::Node& node, std::string_view what) {
  auto value = number(node, what);
  if (!value) return std::nullopt;
  if (std::floor(*value) != *value) {
    error(node, std::string(what) + " must be a whole number, got " + in_quotes(node.Scalar()));
    return std::nullopt;
  }
  if (std::fabs(*value) > max_whole_number) {
    error(node, std::string(what) + " must be a whole number from -" + number_text(max_whole_number) + " to " +
                    number_text(max_whole_number) + ", got " + in_quotes(node.Scalar()) + ", which is too large");
    return std::nullopt;
  }
  return static_cast<long long>(*value);
}

std::optional<std::string> Reader::text(const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) {
    error(node, std::string(what) + " must be a text value, got " + describe(node));
    return std::nullopt;
  }
  return node.Scalar();
}

std::optional<bool> Reader::boolean(const YAML::Node& node, std::string_view what) {
  if (node.IsScalar() && node.Tag() == "?") {  // plain: neither quoted nor tagged
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  const bool tagged = node.IsScalar() && node.Tag() != "?" && !quoted(node);
  error(node, std::string(what) + " must be true or false, got " + describe(node) +
                  (tagged ? " tagged " + tag_text(node.Tag()) + " (remove the tag)" : ""));
  return std::nullopt;
}

std::optional<std::vector<double>> Reader::numbers(const YAML::Node& node, std::string_view what, bool allow_scalar) {
  if (allow_scalar && node.IsScalar()) {
    auto v = number(node, what);
    if (!v) return std::nullopt;
    return std::vector<double>{*v};
  }
  if (!node.IsSequence()) {
    error(node, std::string(what) + " must be a list of numbers, got " + describe(node));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (auto it = node.begin(); it != node.end(); ++it) {
    auto v = number(*it, what);
    if (v) out.push_back(*v);
    else ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace kbc::yaml
