// The structural pass (structure_check.hpp) driven by libyaml's parser instead of yaml-cpp's: about a
// tenth of yaml-cpp's time on rules/paper.yaml, and yaml-cpp's parse is otherwise done twice per file
// (this check, then YAML::Load). Internal to the YAML reader.
#pragma once

#include <string>

namespace kbc::yaml::detail {

// True when libyaml reads `text` as exactly one well-formed document and StructureCheck, fed its
// events, finds nothing. Anything else - a syntax error, a problem the check reports, an alias to an
// anchor libyaml has not seen - is false, and the reader runs the check on yaml-cpp's events as before,
// so every diagnostic still comes from yaml-cpp's parser, at yaml-cpp's locations.
bool structure_is_clean(const std::string& text);

}  // namespace kbc::yaml::detail
