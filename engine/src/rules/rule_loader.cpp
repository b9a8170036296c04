// Loads a rule file: strict YAML reading, then compilation of every expression against the
// declared templates, parameters and functions. All problems are reported; nothing half-loaded.
// This file holds the entry points, the order of the sections, and what every section shares:
// names and expressions. The sections themselves are in rule_loader_*.cpp.
#include "rules/rule_loader.hpp"

#include <algorithm>
#include <cctype>

namespace kbc {

namespace rule_loading {

namespace {

const char* reserved_words[] = {"and", "or", "not", "true", "false"};
bool is_reserved(const std::string& s) {
  return std::find(std::begin(reserved_words), std::end(reserved_words), s) != std::end(reserved_words);
}

int paren_balance(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '(') - std::count(s.begin(), s.end(), ')'));
}

}  // namespace

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

void Loader::load(const YAML::Node& root) {
  if (!in_.check_map(root, "rule file", {"rules"},
                     {"kbc", "name", "description", "templates", "parameters", "functions", "groups", "require",
                      "controller", "goals"}))
    if (!root.IsMap()) return;
  if (auto v = yaml::Reader::get(root, "kbc")) {
    auto version = in_.integer(*v, "kbc (the rule-file format version)");
    if (version && *version != 1)
      in_.error(*v, "unsupported rule-file format version " + std::to_string(*version) + "; this kbc reads version 1");
  }
  if (auto v = yaml::Reader::get(root, "name"))
    if (auto s = in_.text(*v, "name")) out_.name = *s;
  if (auto v = yaml::Reader::get(root, "templates")) templates(*v);
  if (auto v = yaml::Reader::get(root, "parameters")) parameters(*v);
  if (auto v = yaml::Reader::get(root, "functions")) functions(*v);
  if (auto v = yaml::Reader::get(root, "goals")) goals(*v);
  groups(yaml::Reader::get(root, "groups"));
  if (auto v = yaml::Reader::get(root, "require")) requirements(*v);
  if (auto v = yaml::Reader::get(root, "controller")) bindings(*v);
  if (auto v = yaml::Reader::get(root, "rules")) rules(*v);
  check_controller_facts();
  check_goals(root);
}

bool Loader::too_many(const YAML::Node& node, std::size_t limit, const std::string& what) {
  if (node.size() <= limit) return false;
  in_.error(node, what + " has " + std::to_string(node.size()) + " entries; at most " + std::to_string(limit) +
                      " are supported");
  return true;
}

bool Loader::name_ok(const YAML::Node& key, const std::string& what) {
  const std::string& s = key.Scalar();
  if (!is_identifier(s)) {
    in_.error(key, what + " '" + s + "' is not a valid name (letters, digits and '_', not starting with a digit)");
    return false;
  }
  if (is_reserved(s)) {
    in_.error(key, what + " '" + s + "' is a reserved word");
    return false;
  }
  return true;
}

std::optional<Expression> Loader::expression(const YAML::Node& node, const NameResolver& scope,
                                             const std::string& what) {
  if (!node.IsScalar()) {
    in_.error(node, what + " must be an expression (text)");
    return std::nullopt;
  }
  CompileError error;
  const std::string& text = node.Scalar();
  auto compiled = compile_expression(text, scope, error);
  if (compiled || error.message.empty()) return compiled;  // an empty message: already reported
  if (calls_unknown_arity(text, error.offset)) return compiled;
  // "Ends too early" errors are at the end of the text; point at its last character instead.
  const auto last = text.find_last_not_of(" \t\r\n");
  const bool at_end = last == std::string::npos || error.offset > static_cast<int>(last);
  const int offset = at_end && last != std::string::npos ? static_cast<int>(last) : error.offset;
  std::string message = what + ": " + error.message;
  // Commas belong to an expression only between parentheses: one left open means YAML took it.
  if (at_end && paren_balance(text) > 0 && in_.cut_at_flow_comma(node)) {
    message +=
        " (inside [...] or {...} a ',' ends an unquoted YAML value, which cut this expression short:"
        " quote the expression)";
    cut_open_ = paren_balance(text);
  }
  in_.diagnostics().error(in_.where_in_scalar(node, offset), message);
  return compiled;
}

// True when the error is at a call of a function whose declaration is broken (already reported).
bool Loader::calls_unknown_arity(const std::string& text, int offset) const {
  if (offset < 0 || static_cast<std::size_t>(offset) >= text.size()) return false;
  std::size_t end = static_cast<std::size_t>(offset);
  while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) ++end;
  const std::size_t paren = text.find_first_not_of(" \t", end);
  return paren != std::string::npos && text[paren] == '(' &&
         unknown_arity_.count(text.substr(static_cast<std::size_t>(offset), end - static_cast<std::size_t>(offset))) >
             0;
}

// The rest of an expression cut at a flow comma follows as sibling items or keys ("0", "1)"):
// they are skipped, not reported again, until its parentheses balance.
bool Loader::fragment(const YAML::Node& node) {
  if (cut_open_ <= 0 || !node.IsScalar()) {
    cut_open_ = 0;
    return false;
  }
  cut_open_ += paren_balance(node.Scalar());
  return true;
}

}  // namespace rule_loading

namespace {

std::shared_ptr<const RuleBase> finish(yaml::Reader& reader, std::optional<YAML::Node> root, const std::string& name) {
  Diagnostics& diagnostics = reader.diagnostics();
  if (!root) return nullptr;
  auto base = std::make_shared<RuleBase>();
  base->source_file = name;
  rule_loading::Loader(reader, *base).load(*root);
  if (diagnostics.has_errors()) return nullptr;
  if (!base->check_parameters(base->default_parameters(), diagnostics)) return nullptr;
  return base;
}

}  // namespace

std::shared_ptr<const RuleBase> RuleBase::load_file(const std::string& path, Diagnostics& diagnostics) {
  Diagnostics local;
  yaml::Reader reader(path, local);
  auto root = reader.parse_file();
  auto base = finish(reader, std::move(root), path);
  diagnostics.append(local);
  return local.has_errors() ? nullptr : base;
}

std::shared_ptr<const RuleBase> RuleBase::load_string(const std::string& text, const std::string& name,
                                                      Diagnostics& diagnostics) {
  Diagnostics local;
  yaml::Reader reader(name, local);
  auto root = reader.parse(text);
  auto base = finish(reader, std::move(root), name);
  diagnostics.append(local);
  return local.has_errors() ? nullptr : base;
}

}  // namespace kbc
