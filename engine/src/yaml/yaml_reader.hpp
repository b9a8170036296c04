// Strict reading of YAML documents into kbc's own structures (internal; never in public headers).
// yaml-cpp 0.7 accepts duplicate keys, reports missing keys without a location and reads `yes` as
// true; this reader checks keys and types itself and reports every problem with FILE:LINE:COL.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/diagnostics.hpp"
#include "rules/number_text.hpp"

namespace kbc::yaml {

// Largest input accepted, deepest nesting, and most values once aliases are expanded (a few
// aliases of aliases can otherwise stand for 10^9 values): bound the parser's and loaders' work.
inline constexpr std::size_t max_document_bytes = 4u << 20;
inline constexpr int max_nesting_depth = 64;
inline constexpr long long max_document_values = 4LL << 20;
inline constexpr double max_whole_number = 9.0e15;

class Reader {
 public:
  Reader(std::string file, Diagnostics& diagnostics) : file_(std::move(file)), diagnostics_(diagnostics) {}

  // Parses a whole document; on failure reports the problem and returns nullopt. Problems that
  // leave the document readable (a duplicate key, a second document) are reported and the
  // document is returned, so that the loader can report the rest of the file's problems too.
  std::optional<YAML::Node> parse(const std::string& text);
  // Reads the file first; a missing or unreadable file is reported as missing input.
  std::optional<YAML::Node> parse_file();

  const std::string& file() const { return file_; }
  Diagnostics& diagnostics() { return diagnostics_; }
  SourceLocation where(const YAML::Node& node) const;
  // Location of character `offset` inside a scalar's value (for errors inside expressions): follows
  // quotes, escapes, folded lines and block scalars back to the character in the file.
  SourceLocation where_in_scalar(const YAML::Node& scalar, int offset) const;
  // True when `scalar` is plain and the file has a ',' right after it: inside [...] or {...} that
  // comma ended the value, so an expression such as `clamp(x, 0, 1)` was cut short.
  bool cut_at_flow_comma(const YAML::Node& scalar) const;
  void error(const YAML::Node& node, const std::string& message);
  void warning(const YAML::Node& node, const std::string& message);

  // A node put into the document from the command line (a --set, --grid or --steps value, or a key
  // such an option created): its problems are reported at `option`, e.g. "--set controller.parameters.K=abc",
  // with no line, rather than at a place in the file. `text` is what the node was parsed from (its
  // marks are positions in it); empty for a node that was not parsed.
  void add_command_line_node(const YAML::Node& node, std::string option, std::string text = "");

  // Checks that `node` is a map whose keys are strings among `required` and `optional` (unknown
  // keys get a "did you mean" hint); reports missing required keys at the map itself. Duplicate
  // keys are reported once for the whole document by parse().
  bool check_map(const YAML::Node& node, std::string_view what, std::initializer_list<std::string_view> required,
                 std::initializer_list<std::string_view> optional);
  // Checks that `node` is a map with scalar keys; any key accepted.
  bool check_open_map(const YAML::Node& node, std::string_view what);

  // Looks a key up without yaml-cpp's inserting operator[]; nullopt when absent.
  static std::optional<YAML::Node> get(const YAML::Node& map, std::string_view key);

  std::optional<double> number(const YAML::Node& node, std::string_view what);
  // A whole number from -max_whole_number to max_whole_number (every one exact as a double).
  std::optional<long long> integer(const YAML::Node& node, std::string_view what);
  std::optional<std::string> text(const YAML::Node& node, std::string_view what);
  std::optional<bool> boolean(const YAML::Node& node, std::string_view what);
  // A sequence of numbers (a single number is accepted as a one-element list when `allow_scalar`).
  std::optional<std::vector<double>> numbers(const YAML::Node& node, std::string_view what, bool allow_scalar = false);

 private:
  bool check_text(const std::string& text);
  bool check_structure(const std::string& text);
  void syntax_error(const YAML::Exception& e, const std::string& text);
  // Where a scalar's text starts in the file (after any &anchor and !tag), or npos; in the text of
  // source_of(scalar).
  std::size_t scalar_start(const YAML::Node& scalar) const;
  // The text a node was parsed from: the file, or the command-line value it came from.
  const std::string& source_of(const YAML::Node& node) const;
  // Written in quotes (yaml-cpp gives quoted scalars the tag "!", as it does `! text`).
  bool quoted(const YAML::Node& scalar) const;
  std::size_t source_position(const YAML::Node& scalar, int offset, bool& exact) const;
  SourceLocation location_of(std::size_t position) const;
  struct CommandLineNode {
    YAML::Node node;
    std::string option, text;
  };
  // The command-line node that `node` is or is inside, or nullptr.
  const CommandLineNode* command_line_node(const YAML::Node& node) const;

  std::string file_;
  Diagnostics& diagnostics_;
  std::string source_;
  std::vector<CommandLineNode> command_line_;
  std::size_t command_line_text_size_ = 0;  // the longest command-line text: nodes past it are the file's
};

// Parses a YAML scalar's text as a finite double, strictly (read_number, rules/number_text.hpp, gives
// NumberText::number: decimal, no NaN or Inf, not too small to represent).
std::optional<double> parse_finite_number(const std::string& text);

// "a list", "a map", "nothing", or the scalar's text in quotes: for "must be X, got Y" messages.
std::string describe(const YAML::Node& node);

// Edit distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);
// The `name` of each item (templates, parameters, rules, functions, axes ...), as did_you_mean's candidates.
template <class Named>
std::vector<std::string> names_of(const std::vector<Named>& items) {
  std::vector<std::string> names;
  names.reserve(items.size());
  for (const auto& item : items) names.push_back(item.name);
  return names;
}

}  // namespace kbc::yaml
