// The structural pass over a YAML document's events; see structure_check.hpp.
#include "yaml/structure_check.hpp"

#include <algorithm>
#include <cctype>

#include "yaml/text_scan.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::yaml::detail {

namespace {

std::string at_line_column(const YAML::Mark& mark) {
  return "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1);
}

}  // namespace

void StructureCheck::OnDocumentStart(const YAML::Mark& mark) {
  if (++documents_ == 2) {
    error(mark, "file has more than one YAML document; kbc reads one per file");
    throw Stop{};
  }
}

void StructureCheck::OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                              const std::string& value) {
  check_closed(mark);
  leaf(mark, anchor, &value);
}

void StructureCheck::OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) {
  const Anchor& a = anchor < anchors_.size() ? anchors_[anchor] : anchors_[0];
  if (a.open) fail(mark, "alias '*" + a.name + "' refers to itself (it is inside the node it names)");
  if (static_cast<int>(frames_.size()) + a.height - 1 > max_nesting_depth)
    fail(mark,
         "alias '*" + a.name + "' makes the nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
  begin(mark, a.scalar ? &a.text : nullptr, a.scalar ? &a.name : nullptr);
  end(a.values, a.height);
  if (!frames_.empty() && frames_.back().values > max_document_values)
    fail(mark, "aliases expand the document to more than " + std::to_string(max_document_values) + " values");
}

void StructureCheck::error(const YAML::Mark& mark, const std::string& message) {
  diagnostics_.error({file_, mark.line + 1, mark.column + 1}, message);
}

void StructureCheck::fail(const YAML::Mark& mark, const std::string& message) {
  error(mark, message);
  fatal_ = true;
  throw Stop{};
}

void StructureCheck::check_closed(const YAML::Mark& mark) {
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
void StructureCheck::begin(const YAML::Mark& mark, const std::string* scalar, const std::string* alias) {
  if (frames_.empty() || !frames_.back().map) return;
  Frame& f = frames_.back();
  f.at_key = !f.at_key;
  if (f.at_key || !scalar) return;  // was a value, or a key that is not a plain string
  const auto [first, inserted] = f.keys.emplace(*scalar, mark);
  if (!inserted)
    error(mark, "duplicate key " + in_quotes(*scalar) + (alias ? ", written as the alias '*" + *alias + "'," : "") +
                    " (first at " + at_line_column(first->second) + ")");
}

// A node of `values` nodes and `height` levels has ended inside the current collection.
void StructureCheck::end(long long values, int height) {
  if (frames_.empty()) return;
  frames_.back().values += values;
  frames_.back().height = std::max(frames_.back().height, height + 1);
}

void StructureCheck::name_anchor(YAML::anchor_t anchor, bool open, const std::string* scalar) {
  if (anchor == 0) return;
  if (anchors_.size() <= anchor) anchors_.resize(anchor + 1);
  anchors_[anchor].name = anchor_name_;
  anchors_[anchor].open = open;
  anchors_[anchor].scalar = scalar != nullptr;
  anchors_[anchor].text = scalar ? *scalar : std::string();
}

void StructureCheck::leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* scalar) {
  begin(mark, scalar);
  name_anchor(anchor, false, scalar);
  end(1, 1);
}

void StructureCheck::open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
  begin(mark, nullptr);
  if (static_cast<int>(frames_.size()) > max_nesting_depth)  // levels below the top-level node
    fail(mark, "nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
  name_anchor(anchor, true);
  Frame f;
  f.map = map;
  f.anchor = anchor;
  frames_.push_back(std::move(f));
}

void StructureCheck::close() {
  const Frame f = std::move(frames_.back());
  frames_.pop_back();
  if (f.anchor != 0) {
    anchors_[f.anchor].open = false;
    anchors_[f.anchor].values = f.values;
    anchors_[f.anchor].height = f.height;
  }
  end(f.values, f.height);
}

}  // namespace kbc::yaml::detail
