// Strict YAML reading with located diagnostics; see yaml_reader.hpp. This file reads a whole
// document: the file itself, its text (encoding), its structure and yaml-cpp's syntax errors.
// Locations are in yaml_locations.cpp, typed values and key checks in yaml_values.cpp.
#include "yaml/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "yaml/structure_check.hpp"
#include "yaml/structure_check_fast.hpp"
#include "yaml/text_scan.hpp"

namespace kbc::yaml {

using detail::open_flow_bracket;
using detail::StructureCheck;
using detail::utf8_length;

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
    diagnostics_.error({file_, 1, 1},
                       "file is UTF-16 text (it starts with a UTF-16 byte-order mark); save it as UTF-8");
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
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F)
      return report(i, "file contains binary data", "expected YAML text");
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

// Runs StructureCheck; false when the document cannot be read at all. On libyaml's events first (a
// tenth of the time); only a document that does not pass there is checked on yaml-cpp's, which says why.
bool Reader::check_structure(const std::string& text) {
  if (detail::structure_is_clean(text)) return true;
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

}  // namespace kbc::yaml
