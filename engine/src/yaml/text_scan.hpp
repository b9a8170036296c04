// Scans of a YAML file's raw text, beside yaml-cpp's parse: UTF-8 sequences, quoted scalars and flow
// brackets (internal to the YAML reader).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace kbc::yaml::detail {

inline std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

// Length of the UTF-8 sequence starting at text[i], or 0 when it is not valid UTF-8.
std::size_t utf8_length(const std::string& text, std::size_t i);
// Bytes that a code point takes in UTF-8.
std::size_t utf8_length_of(unsigned long code_point);

// The closing quote of the quoted scalar whose opening quote is at `open`, or npos.
std::size_t closing_quote(const std::string& text, std::size_t open);

// The flow bracket ('[' or '{') still open at `upto`, skipping quoted text and comments; for the
// hint on "flow end" syntax errors, whose mark is where the parser noticed, not the bracket at fault.
std::optional<std::size_t> open_flow_bracket(const std::string& text, std::size_t upto);

}  // namespace kbc::yaml::detail
