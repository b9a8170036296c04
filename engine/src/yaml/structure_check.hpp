// First structural pass over a YAML document's event stream, before any node is built (internal to
// the YAML reader; Reader::check_structure runs it).
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "kbc/rules/diagnostics.hpp"

namespace kbc::yaml::detail {

// It finds what yaml-cpp accepts silently or handles badly: duplicate keys (kept twice; also a key
// written as an alias, `*k : 1`, of a key already there), quoted text
// never closed (ended at the end of the file), a second document (ignored), nesting and aliases that
// multiply the document or refer to themselves (unbounded work for every later walk).
class StructureCheck final : public YAML::EventHandler {
 public:
  struct Stop {};  // abandons the parse after a problem that makes the rest meaningless

  StructureCheck(const std::string& text, std::string file, Diagnostics& diagnostics)
      : text_(text), file_(std::move(file)), diagnostics_(diagnostics) {}
  bool fatal() const { return fatal_; }

  void OnDocumentStart(const YAML::Mark& mark) override;
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override;
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override;
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_name_ = name; }

 private:
  struct Frame {
    bool map = false;
    bool at_key = true;                      // in a map: the next node is a key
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
    bool scalar = false;  // names a scalar, whose text is `text`: an alias of it may be a key
    std::string text;
  };

  void error(const YAML::Mark& mark, const std::string& message);
  void fail(const YAML::Mark& mark, const std::string& message);
  void check_closed(const YAML::Mark& mark);
  // `alias`: the anchor's name when the node is an alias (of the scalar `scalar`).
  void begin(const YAML::Mark& mark, const std::string* scalar, const std::string* alias = nullptr);
  void end(long long values, int height);
  void name_anchor(YAML::anchor_t anchor, bool open, const std::string* scalar = nullptr);
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* scalar);
  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map);
  void close();

  const std::string& text_;
  std::string file_;
  Diagnostics& diagnostics_;
  std::vector<Frame> frames_;
  std::vector<Anchor> anchors_ = std::vector<Anchor>(1);
  std::string anchor_name_;
  int documents_ = 0;
  bool fatal_ = false;
};

}  // namespace kbc::yaml::detail
