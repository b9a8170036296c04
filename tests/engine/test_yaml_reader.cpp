// The strict YAML reader (engine/src/yaml/yaml_reader.hpp): typed values refuse what only looks like
// them (tags, numbers too small to represent), duplicate keys are found however written, and numbers in
// messages read back as the values they stand for.
#include <catch2/catch.hpp>
#include <limits>

#include "kbc/rules/rule_base.hpp"
#include "rules/number_text.hpp"
#include "yaml/structure_check_fast.hpp"
#include "yaml/yaml_reader.hpp"

namespace {

// Reads `text`, then the value under `key` (at the top level) with `read`; the diagnostics, one a line.
template <class Read>
std::string read_value(const std::string& text, const char* key, Read read) {
  kbc::Diagnostics d;
  kbc::yaml::Reader reader("in.yaml", d);
  const auto root = reader.parse(text);
  REQUIRE(root);
  const auto node = kbc::yaml::Reader::get(*root, key);
  REQUIRE(node);
  read(reader, *node);
  return d.format();
}

std::string number_errors(const std::string& text, std::optional<double>* out = nullptr) {
  return read_value(text, "x", [&](kbc::yaml::Reader& r, const YAML::Node& n) {
    const auto v = r.number(n, "x");
    if (out) *out = v;
  });
}

std::string parse_errors(const std::string& text) {
  kbc::Diagnostics d;
  kbc::yaml::Reader reader("in.yaml", d);
  reader.parse(text);
  return d.format();
}

}  // namespace

TEST_CASE("a tagged scalar is not a number, an integer or a boolean", "[yaml]") {
  CHECK(number_errors("x: !!str 300\n") ==
        "in.yaml:1:4: error: x must be a number, got '300' tagged '!!str' (remove the tag)\n");
  CHECK(number_errors("x: !weird 0.6\n") ==
        "in.yaml:1:4: error: x must be a number, got '0.6' tagged '!weird' (remove the tag)\n");
  CHECK(number_errors("x: !!float 0.6\n").find("tagged '!!float'") != std::string::npos);
  CHECK(number_errors("x: ! 0.6\n").find("tagged '!'") != std::string::npos);  // the non-specific tag, not quotes
  CHECK(number_errors("x: \"0.6\"\n").find("got the quoted text \"0.6\" (remove the quotes)") != std::string::npos);
  const auto integer = [](kbc::yaml::Reader& r, const YAML::Node& n) { CHECK_FALSE(r.integer(n, "x")); };
  const auto boolean = [](kbc::yaml::Reader& r, const YAML::Node& n) { CHECK_FALSE(r.boolean(n, "x")); };
  CHECK(read_value("x: !!int 300\n", "x", integer).find("tagged '!!int'") != std::string::npos);
  CHECK(read_value("x: !!bool true\n", "x", boolean) ==
        "in.yaml:1:4: error: x must be true or false, got 'true' tagged '!!bool' (remove the tag)\n");
  // Untagged, and through an alias of an untagged value, numbers are numbers.
  std::optional<double> v;
  CHECK(number_errors("x: 0.6\n", &v).empty());
  CHECK(v == 0.6);
  CHECK(number_errors("a: &n 0.25\nx: *n\n", &v).empty());
  CHECK(v == 0.25);
}

TEST_CASE("a duplicate key written as an alias is refused like any duplicate key", "[yaml]") {
  CHECK(parse_errors("{&k K: 0.6, *k : 0.5}\n") ==
        "in.yaml:1:13: error: duplicate key 'K', written as the alias '*k', (first at line 1, column 2)\n");
  CHECK(parse_errors("&k K: 0.6\nJ: 1\n*k : 0.5\n") ==
        "in.yaml:3:1: error: duplicate key 'K', written as the alias '*k', (first at line 1, column 1)\n");
  // An alias of a value used as a key elsewhere, and an alias in another map, are not duplicates.
  CHECK(parse_errors("a: &k K\nb: {*k : 1, J: 2}\n").empty());
  CHECK(parse_errors("a: {&k K: 1}\nb: {*k : 2}\n").empty());
  // The fast pass refuses it too, so that the check that reports it runs.
  CHECK_FALSE(kbc::yaml::detail::structure_is_clean("{&k K: 0.6, *k : 0.5}\n"));
  CHECK(kbc::yaml::detail::structure_is_clean("a: {&k K: 1}\nb: {*k : 2}\n"));
}

TEST_CASE("a number too small to represent is refused, not read as 0 or a subnormal", "[yaml]") {
  const std::string why =
      ", which is too small to represent (write 0, or a magnitude of at least 2.2250738585072014e-308)";
  CHECK(number_errors("x: 1e-400\n") == "in.yaml:1:4: error: x must be a number, got '1e-400'" + why + "\n");
  CHECK(number_errors("x: -1e-310\n") == "in.yaml:1:4: error: x must be a number, got '-1e-310'" + why + "\n");
  CHECK(number_errors("x: 4.9e-324\n").find("too small") != std::string::npos);
  std::optional<double> v;
  CHECK(number_errors("x: 2.2250738585072014e-308\n", &v).empty());  // the smallest normal double
  CHECK(v == std::numeric_limits<double>::min());
  for (const char* zero : {"0", "0.0", "-0", "0e-400", "0.000e5"}) {
    INFO(zero);
    CHECK(number_errors(std::string("x: ") + zero + "\n", &v).empty());
    CHECK(v == 0.0);
  }
  CHECK(number_errors("x: 1e400\n").find("must be a finite number, got '1e400', which is too large") !=
        std::string::npos);
  // The same in expressions: 1e-400 there is not 0 either.
  kbc::Diagnostics d;
  const char* rules =
      "templates:\n  s: {a: 0}\ngroups: [main]\nrules:\n  - name: r\n    match: {n: s}\n"
      "    if: n.a < 1e-400\n    then: [set: {n.a: 1e-310}]\n";
  CHECK_FALSE(kbc::RuleBase::load_string(rules, "r.yaml", d));
  CHECK(d.format().find("r.yaml:7:15: error: rule 'r' condition: number '1e-400' is too small") != std::string::npos);
  CHECK(d.format().find("number '1e-310' is too small to represent") != std::string::npos);
  double value = 1;
  CHECK(kbc::read_number("1e-400", value) == kbc::NumberText::too_small);
  CHECK(kbc::read_number("1e-307", value) == kbc::NumberText::number);
  CHECK(kbc::read_number(".nan", value) == kbc::NumberText::not_finite);
  CHECK(kbc::read_number("0x10", value) == kbc::NumberText::not_a_number);
  CHECK_FALSE(kbc::yaml::parse_finite_number("1e-400"));
}

TEST_CASE("a whole number too large says so", "[yaml]") {
  const auto integer = [](kbc::yaml::Reader& r, const YAML::Node& n) { CHECK_FALSE(r.integer(n, "x")); };
  CHECK(read_value("x: 99999999999999999999\n", "x", integer) ==
        "in.yaml:1:4: error: x must be a whole number from -9e+15 to 9e+15, got '99999999999999999999', which is too "
        "large\n");
  CHECK(read_value("x: 2.5\n", "x", integer) == "in.yaml:1:4: error: x must be a whole number, got '2.5'\n");
}

TEST_CASE("numbers in messages read back as the same value, and only infinity is inf", "[yaml]") {
  using kbc::number_text;
  CHECK(number_text(1e300) == "1e+300");
  CHECK(number_text(-1e300) == "-1e+300");
  CHECK(number_text(0.1) == "0.1");
  CHECK(number_text(0.6000000000000001) == "0.6000000000000001");
  CHECK(number_text(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(number_text(-std::numeric_limits<double>::infinity()) == "-inf");
  for (double x : {1e300, 0.1, 1.0 / 3, 123456789.125, 5e-324, -2.5e-308})
    CHECK(std::strtod(number_text(x).c_str(), nullptr) == x);

  const auto range_error = [](const std::string& range, const std::string& value) {
    kbc::Diagnostics d;
    const std::string text = "templates:\n  s: {a: 0}\nparameters:\n  P: {default: " + value + ", range: \"" + range +
                             "\"}\ngroups: [main]\nrules:\n  - name: r\n    match: {n: s}\n    then: [set: {n.a: 1}]\n";
    CHECK_FALSE(kbc::RuleBase::load_string(text, "r.yaml", d));
    CHECK(d.items().size() == 1);
    return d.format();
  };
  CHECK(range_error("[-1e300, 1]", "2").find("default 2 is outside its range [-1e+300, 1]") != std::string::npos);
  CHECK(range_error("[0, 1e300]", "-1").find("outside its range [0, 1e+300]") != std::string::npos);
  CHECK(range_error("(0, inf)", "-1").find("outside its range (0, inf)") != std::string::npos);
  CHECK(range_error("(0, 0.30000000000000004)", "0.5").find("(0, 0.30000000000000004)") != std::string::npos);

  // A bound of 1e300 is that number, not infinity: 1e301 is outside [0, 1e300], inside [0, inf).
  kbc::ParameterSpec p;
  p.low = 0;
  p.high = 1e300;
  CHECK_FALSE(p.admits(1e301));
  CHECK(p.range_text() == "[0, 1e+300]");
  kbc::ParameterSpec unbounded;
  CHECK(unbounded.admits(1e301));
  CHECK(unbounded.range_text() == "[-inf, inf]");
}

TEST_CASE("did_you_mean: a near spelling, or a name spelt out or cut short, as rules/README.md promises", "[yaml]") {
  using kbc::yaml::did_you_mean;
  const std::vector<std::string> parameters = {"K", "eps", "a0", "b0", "N", "K_low", "K_high", "learn_start"};
  CHECK(did_you_mean("epsilon", parameters) == " (did you mean 'eps'?)");  // spelt out: eps is its start
  CHECK(did_you_mean("Kx", parameters) == " (did you mean 'K'?)");
  CHECK(did_you_mean("learn", parameters) == " (did you mean 'learn_start'?)");  // cut short
  CHECK(did_you_mean("nod", {"sample", "node", "experience"}) == " (did you mean 'node'?)");
  CHECK(did_you_mean("increse", {"new_sample", "increase", "decrease"}) == " (did you mean 'increase'?)");
  CHECK(did_you_mean("ex", {"experience"}).empty());  // too short to be its start
  CHECK(did_you_mean("velocity", parameters).empty());
}
