// StructureCheck on libyaml's events (structure_check_fast.hpp).
#include "yaml/structure_check_fast.hpp"

#include <yaml.h>

#include <map>
#include <memory>

#include "yaml/structure_check.hpp"

namespace kbc::yaml::detail {

namespace {

YAML::Mark mark_of(const yaml_mark_t& m) {
  YAML::Mark mark;
  mark.pos = static_cast<int>(m.index);
  mark.line = static_cast<int>(m.line);
  mark.column = static_cast<int>(m.column);
  return mark;
}

std::string text_of(const yaml_char_t* s) { return s ? std::string(reinterpret_cast<const char*>(s)) : std::string(); }

// yaml-cpp reports a plain scalar that spells null (or is empty) as a null, not as a scalar.
bool is_null(const yaml_event_t& e, const std::string& value) {
  return e.data.scalar.style == YAML_PLAIN_SCALAR_STYLE &&
         (value.empty() || value == "~" || value == "null" || value == "Null" || value == "NULL");
}

// yaml-cpp numbers anchors in the order they are defined; an alias names the latest of its name.
class Anchors {
 public:
  YAML::anchor_t define(StructureCheck& check, const yaml_mark_t& mark, const yaml_char_t* name) {
    if (!name) return 0;
    const std::string text = text_of(name);
    ids_[text] = ++last_;
    check.OnAnchor(mark_of(mark), text);
    return last_;
  }
  YAML::anchor_t find(const yaml_char_t* name) const {
    const auto it = ids_.find(text_of(name));
    return it == ids_.end() ? 0 : it->second;
  }

 private:
  std::map<std::string, YAML::anchor_t> ids_;
  YAML::anchor_t last_ = 0;
};

// Feeds one event to the check; false when the fast path cannot decide (an unknown alias).
bool feed(StructureCheck& check, Anchors& anchors, const yaml_event_t& e) {
  const YAML::Mark mark = mark_of(e.start_mark);
  switch (e.type) {
    case YAML_DOCUMENT_START_EVENT: check.OnDocumentStart(mark); break;
    case YAML_DOCUMENT_END_EVENT: check.OnDocumentEnd(); break;
    case YAML_ALIAS_EVENT: {
      const YAML::anchor_t id = anchors.find(e.data.alias.anchor);
      if (id == 0) return false;
      check.OnAlias(mark, id);
      break;
    }
    case YAML_SCALAR_EVENT: {
      const YAML::anchor_t id = anchors.define(check, e.start_mark, e.data.scalar.anchor);
      const std::string value(reinterpret_cast<const char*>(e.data.scalar.value), e.data.scalar.length);
      if (is_null(e, value)) check.OnNull(mark, id);
      else check.OnScalar(mark, text_of(e.data.scalar.tag), id, value);
      break;
    }
    case YAML_SEQUENCE_START_EVENT: {
      const YAML::anchor_t id = anchors.define(check, e.start_mark, e.data.sequence_start.anchor);
      check.OnSequenceStart(mark, text_of(e.data.sequence_start.tag), id, YAML::EmitterStyle::Default);
      break;
    }
    case YAML_SEQUENCE_END_EVENT: check.OnSequenceEnd(); break;
    case YAML_MAPPING_START_EVENT: {
      const YAML::anchor_t id = anchors.define(check, e.start_mark, e.data.mapping_start.anchor);
      check.OnMapStart(mark, text_of(e.data.mapping_start.tag), id, YAML::EmitterStyle::Default);
      break;
    }
    case YAML_MAPPING_END_EVENT: check.OnMapEnd(); break;
    default: break;  // stream start and end, no event
  }
  return true;
}

}  // namespace

bool structure_is_clean(const std::string& text) {
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) return false;
  const std::unique_ptr<yaml_parser_t, void (*)(yaml_parser_t*)> owner(&parser, yaml_parser_delete);
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  Diagnostics found;
  StructureCheck check(text, "", found);
  Anchors anchors;
  try {
    for (;;) {
      yaml_event_t event;
      if (!yaml_parser_parse(&parser, &event)) return false;
      const std::unique_ptr<yaml_event_t, void (*)(yaml_event_t*)> event_owner(&event, yaml_event_delete);
      if (event.type == YAML_STREAM_END_EVENT) break;
      if (!feed(check, anchors, event)) return false;
    }
  } catch (const StructureCheck::Stop&) {
    return false;
  }
  return found.items().empty() && !check.fatal();
}

}  // namespace kbc::yaml::detail
