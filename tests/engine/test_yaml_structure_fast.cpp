// The YAML reader's fast structural pass (engine/src/yaml/structure_check_fast.hpp): it must pass the
// shipped rule bases and scenarios (or loading gains nothing) and refuse every document that the check
// on yaml-cpp's events would report, so that those are still reported by it.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "yaml/structure_check_fast.hpp"

namespace {

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("the fast structural pass passes every shipped rule base and scenario", "[yaml]") {
  int files = 0;
  for (const char* dir : {"rules", "scenarios"}) {
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(KBC_SOURCE_DIR) / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      INFO(entry.path());
      CHECK(kbc::yaml::detail::structure_is_clean(read(entry.path())));
      ++files;
    }
  }
  CHECK(files >= 10);
}

TEST_CASE("the fast structural pass refuses what the check reports, and syntax errors", "[yaml]") {
  using kbc::yaml::detail::structure_is_clean;
  CHECK(structure_is_clean("a: 1\nb: [1, 2]\nc: {d: x, e: ~}\n"));
  CHECK(structure_is_clean("a: &x [1, 2]\nb: *x\n"));            // an alias is fine
  CHECK(structure_is_clean("a:\nb: null\n"));                    // nulls are values, not keys
  CHECK_FALSE(structure_is_clean("a: 1\na: 2\n"));               // duplicate key
  CHECK_FALSE(structure_is_clean("a: {b: 1, 'b': 2}\n"));        // duplicate key, quoted the second time
  CHECK_FALSE(structure_is_clean("a: 1\n---\nb: 2\n"));          // a second document
  CHECK_FALSE(structure_is_clean("a: &x [1, *x]\n"));            // an alias inside the node it names
  CHECK_FALSE(structure_is_clean("a: *nowhere\n"));              // an alias without its anchor
  CHECK_FALSE(structure_is_clean("a: \"never closed\nb: 1\n"));  // quoted text never closed
  CHECK_FALSE(structure_is_clean("a: [1, 2\n"));                 // a syntax error
  std::string deep = "a: ";
  for (int i = 0; i < 100; ++i) deep += "[";
  for (int i = 0; i < 100; ++i) deep += "]";
  CHECK_FALSE(structure_is_clean(deep + "\n"));  // deeper than max_nesting_depth
  // aliases of aliases that expand to more than max_document_values values
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'h'; ++c) {
    const char p = static_cast<char>(c - 1);
    bomb += std::string(1, c) + ": &" + c + " [*" + p + ", *" + p + ", *" + p + ", *" + p + ", *" + p + ", *" + p +
            ", *" + p + ", *" + p + ", *" + p + ", *" + p + "]\n";
  }
  CHECK_FALSE(structure_is_clean(bomb));
}
