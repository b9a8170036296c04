// Strict YAML reading with located diagnostics; see yaml_reader.hpp.
#include "yaml/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace kbc::yaml {

namespace {
std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string at_line_column(const YAML::Mark& mark) {
  return "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1);
}

// Length of the UTF-8 sequence starting at text[i], or 0 when it is not valid UTF-8.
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

// The closing quote of the quoted scalar whose opening quote is at `open`, or npos.
std::size_t closing_quote(const std::string& text, std::size_t open) {
  const char q = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') { ++i; continue; }
    if (text[i] != q) continue;
    if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') { ++i; continue; }
    return i;
  }
  return std::string::npos;
}

// The flow bracket ('[' or '{') still open at `upto`, skipping quoted text and comments; for the
// hint on "flow end" syntax errors, whose mark is where the parser noticed, not the bracket at fault.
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

// First structural pass over the event stream, before any node is built. It finds what yaml-cpp
// accepts silently or handles badly: duplicate keys (kept twice), quoted text never closed (ended
// at the end of the file), a second document (ignored), nesting and aliases that multiply the
// document or refer to themselves (unbounded work for every later walk).
class StructureCheck final : public YAML::EventHandler {
 public:
  struct Stop {};  // abandons the parse after a problem that makes the rest meaningless

  StructureCheck(const std::string& text, std::string file, Diagnostics& diagnostics)
      : text_(text), file_(std::move(file)), diagnostics_(diagnostics) {}
  bool fatal() const { return fatal_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ == 2) {
      error(mark, "file has more than one YAML document; kbc reads one per file");
      throw Stop{};
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    check_closed(mark);
    leaf(mark, anchor, &value);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const Anchor& a = anchor < anchors_.size() ? anchors_[anchor] : anchors_[0];
    if (a.open) fail(mark, "alias '*" + a.name + "' refers to itself (it is inside the node it names)");
    if (static_cast<int>(frames_.size()) + a.height - 1 > max_nesting_depth)
      fail(mark, "alias '*" + a.name + "' makes the nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
    begin(mark, nullptr);
    end(a.values, a.height);
    if (!frames_.empty() && frames_.back().values > max_document_values)
      fail(mark, "aliases expand the document to more than " + std::to_string(max_document_values) + " values");
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_name_ = name; }

 private:
  struct Frame {
    bool map = false;
    bool at_key = true;  // in a map: the next node is a key
    std::map<std::string, YAML::Mark> keys;  // a map, not a list: a file may have 10^5 keys
    YAML::anchor_t anchor = 0;
    long long values = 1;  // nodes in this subtree, aliases expanded
    int height = 1;
  };
  struct Anchor {
    std::string name;
    bool open = false;
    long long values = 1;
    int height = 1;
  };

  void error(const YAML::Mark& mark, const std::string& message) {
    diagnostics_.error({file_, mark.line + 1, mark.column + 1}, message);
  }
  void fail(const YAML::Mark& mark, const std::string& message) {
    error(mark, message);
    fatal_ = true;
    throw Stop{};
  }
  void check_closed(const YAML::Mark& mark) {
    std::size_t at = static_cast<std::size_t>(mark.pos);
    while (at < text_.size() && (text_[at] == '&' || text_[at] == '!')) {  // anchor or tag first
      while (at < text_.size() && !std::isspace(static_cast<unsigned char>(text_[at]))) ++at;
      while (at < text_.size() && std::isspace(static_cast<unsigned char>(text_[at]))) ++at;
    }
    if (at < text_.size() && (text_[at] == '"' || text_[at] == '\'') && closing_quote(text_, at) == std::string::npos) {
      const std::string q(1, text_[at]);
      fail(mark, "YAML syntax error: the text opened with " + q + " here is never closed (add the closing " + q + ")");
    }
  }
  // A node starts inside the current collection: a key or a value of a map, or a list item.
  void begin(const YAML::Mark& mark, const std::string* scalar) {
    if (frames_.empty() || !frames_.back().map) return;
    Frame& f = frames_.back();
    f.at_key = !f.at_key;
    if (f.at_key || !scalar) return;  // was a value, or a key that is not a plain string
    const auto [first, inserted] = f.keys.emplace(*scalar, mark);
    if (!inserted) error(mark, "duplicate key " + in_quotes(*scalar) + " (first at " + at_line_column(first->second) + ")");
  }
  // A node of `values` nodes and `height` levels has ended inside the current collection.
  void end(long long values, int height) {
    if (frames_.empty()) return;
    frames_.back().values += values;
    frames_.back().height = std::max(frames_.back().height, height + 1);
  }
  void name_anchor(YAML::anchor_t anchor, bool open) {
    if (anchor == 0) return;
    if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
    anchors_[anchor].name = anchor_name_;
    anchors_[anchor].open = open;
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* scalar) {
    begin(mark, scalar);
    name_anchor(anchor, false);
    end(1, 1);
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    begin(mark, nullptr);
    if (static_cast<int>(frames_.size()) > max_nesting_depth)  // levels below the top-level node
      fail(mark, "nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
    name_anchor(anchor, true);
    Frame f;
    f.map = map;
    f.anchor = anchor;
    frames_.push_back(std::move(f));
  }
  void close() {
    const Frame f = std::move(frames_.back());
    frames_.pop_back();
    if (f.anchor != 0) {
      anchors_[f.anchor].open = false;
      anchors_[f.anchor].values = f.values;
      anchors_[f.anchor].height = f.height;
    }
    end(f.values, f.height);
  }

  const std::string& text_;
  std::string file_;
  Diagnostics& diagnostics_;
  std::vector<Frame> frames_;
  std::vector<Anchor> anchors_ = std::vector<Anchor>(1);
  std::string anchor_name_;
  int documents_ = 0;
  bool fatal_ = false;
};
}  // namespace

std::optional<YAML::Node> Reader::parse(const std::string& text) {
  source_ = text;
  if (text.size() > max_document_bytes) {
    diagnostics_.error({file_, 1, 1}, "file is larger than " + std::to_string(max_document_bytes) + " bytes");
    return std::nullopt;
  }
  if (!check_text(text) || !check_structure(text)) return std::nullopt;
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsNull()) {
      diagnostics_.error({file_, 1, 1}, "file is empty; expected a YAML map");
      return std::nullopt;
    }
    return root;
  } catch (const YAML::Exception& e) {
    syntax_error(e, text);
    return std::nullopt;
  } catch (const std::exception& e) {
    diagnostics_.error({file_, 1, 1}, std::string("cannot parse YAML: ") + e.what());
    return std::nullopt;
  }
}

// YAML is Unicode text: reports the first byte that is not (binary data, another encoding).
bool Reader::check_text(const std::string& text) {
  if (text.rfind("\xFF\xFE", 0) == 0 || text.rfind("\xFE\xFF", 0) == 0) {
    diagnostics_.error({file_, 1, 1}, "file is UTF-16 text (it starts with a UTF-16 byte-order mark); save it as UTF-8");
    return false;
  }
  const auto report = [&](std::size_t at, const char* what, const char* advice) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[at]));
    diagnostics_.error(location_of(at), std::string(what) + " (byte " + byte + "); " + advice);
    return false;
  };
  // Control bytes first: in a binary file they say more than the first byte that is not UTF-8.
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) return report(i, "file contains binary data", "expected YAML text");
  }
  // yaml-cpp keeps a lone carriage return inside the text (it would end up inside names and
  // messages) while editors show a line break: refuse the ambiguity.
  for (std::size_t i = text.find('\r'); i != std::string::npos; i = text.find('\r', i + 1))
    if (i + 1 == text.size() || text[i + 1] != '\n')
      return report(i, "file has a carriage return without a line feed", "use LF or CRLF line endings");
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0) return report(i, "file is not valid UTF-8 text", "save it as UTF-8");
    i += n;
  }
  return true;
}

// Runs StructureCheck; false when the document cannot be read at all.
bool Reader::check_structure(const std::string& text) {
  StructureCheck check(text, file_, diagnostics_);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(check)) {}
  } catch (const StructureCheck::Stop&) {
    return !check.fatal();
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's own guard, at 2000 levels
    diagnostics_.error({file_, e.mark.line + 1, e.mark.column + 1},
                       "nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
    return false;
  } catch (const YAML::Exception& e) {
    syntax_error(e, text);
    return false;
  }
  return true;
}

void Reader::syntax_error(const YAML::Exception& e, const std::string& text) {
  if (e.mark.is_null() || e.mark.line < 0) {
    diagnostics_.error({file_, 1, 1}, "YAML syntax error: " + e.msg);
    return;
  }
  SourceLocation at{file_, e.mark.line + 1, e.mark.column + 1};
  std::string message = "YAML syntax error: " + e.msg;
  const std::size_t pos = std::min(static_cast<std::size_t>(std::max(e.mark.pos, 0)), text.size());
  const std::size_t newline = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
  const std::size_t line_start = newline == std::string::npos ? 0 : newline + 1;
  const std::size_t tab = text.find('\t', line_start);
  if (tab != std::string::npos && tab < text.find_first_not_of(" \t", line_start)) {
    at = location_of(tab);  // the tab is the fault, not where the parser noticed it
    message += " (YAML does not allow tabs for indentation; use spaces)";
  } else if (e.msg.find("flow") != std::string::npos) {
    if (auto open = open_flow_bracket(text, pos)) {
      const SourceLocation bracket = location_of(*open);
      message += " (the '" + std::string(1, text[*open]) + "' at line " + std::to_string(bracket.line) + ", column " +
                 std::to_string(bracket.column) + " is not closed)";
    }
  }
  diagnostics_.error(at, message);
}

std::optional<YAML::Node> Reader::parse_file() {
  // Only regular files: a directory cannot be read, and a device or pipe (/dev/zero) may never end.
  std::error_code ec;
  const auto status = std::filesystem::status(file_, ec);
  if (std::filesystem::is_directory(status)) {
    diagnostics_.missing_input({file_, 0, 0}, "cannot read file: it is a directory");
    return std::nullopt;
  }
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    diagnostics_.missing_input({file_, 0, 0}, "cannot read file: it is not a regular file");
    return std::nullopt;
  }
  if (std::filesystem::exists(status) && std::filesystem::file_size(file_, ec) > max_document_bytes) {
    diagnostics_.error({file_, 1, 1}, "file is larger than " + std::to_string(max_document_bytes) + " bytes");
    return std::nullopt;
  }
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
  if (!node.IsScalar()) {
    error(node, std::string(what) + " must be a number, got " + describe(node));
    return std::nullopt;
  }
  if (node.Tag() == "!") {  // quoted: text, even when it reads like a number
    const std::size_t start = scalar_start(node);
    const std::string q(1, start != std::string::npos && source_[start] == '\'' ? '\'' : '"');
    error(node, std::string(what) + " must be a number, got the quoted text " + q + node.Scalar() + q +
                    (parse_finite_number(node.Scalar()) ? " (remove the quotes)" : ""));
    return std::nullopt;
  }
  const std::string& s = node.Scalar();
  auto value = parse_finite_number(s);
  if (!value) {
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    const bool digits_only = !s.empty() && s.find_first_not_of("0123456789.+-eE") == std::string::npos;
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      error(node, std::string(what) + " must be a finite number, got " + in_quotes(s));
    else if (digits_only && std::isinf(std::strtod(s.c_str(), nullptr)))
      error(node, std::string(what) + " must be a finite number, got " + in_quotes(s) + ", which is too large");
    else
      error(node, std::string(what) + " must be a number, got " + in_quotes(s));
  }
  return value;
}

std::optional<long long> Reader::integer(const YAML::Node& node, std::string_view what) {
  auto value = number(node, what);
  if (!value) return std::nullopt;
  if (std::floor(*value) != *value || std::fabs(*value) > 9.0e15) {
    error(node, std::string(what) + " must be a whole number, got " + in_quotes(node.Scalar()));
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
  if (node.IsScalar() && node.Tag() != "!") {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  error(node, std::string(what) + " must be true or false, got " + describe(node));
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
