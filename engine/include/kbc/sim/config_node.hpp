// A read-only view of one node of a scenario file, for a host's own plant or predictor factory
// (registry.hpp): typed values, and every problem reported at its place in the file
// (FILE:LINE:COL: error: MESSAGE) into the diagnostics the scenario is loaded with. The YAML library
// stays behind it: a host needs no yaml-cpp.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/diagnostics.hpp"

namespace kbc::sim {

class ConfigNode {
 public:
  struct Impl;  // the node and the scenario's reader (internal)
  explicit ConfigNode(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

  bool is_map() const;
  bool is_list() const;
  bool is_scalar() const;
  std::size_t size() const;  // entries of a map or a list; 0 otherwise
  // The value under `key` of a map; nullopt when absent (or this is not a map).
  std::optional<ConfigNode> get(std::string_view key) const;
  // Element `index` of a list; nullopt when out of range (or this is not a list).
  std::optional<ConfigNode> at(std::size_t index) const;

  // Checks that this is a map whose keys are among `required` and `optional`: unknown keys are reported
  // with a "did you mean", missing required ones at the map. `what` names the node in messages ("plant").
  bool check_keys(std::string_view what, std::initializer_list<std::string_view> required,
                  std::initializer_list<std::string_view> optional) const;

  // The scalar as a value; nullopt after reporting why not ("WHAT must be a number, got ...").
  std::optional<double> number(std::string_view what) const;
  std::optional<long long> integer(std::string_view what) const;  // whole, |x| <= 9e15
  std::optional<std::string> text(std::string_view what) const;
  std::optional<bool> boolean(std::string_view what) const;
  std::optional<std::vector<double>> numbers(std::string_view what, bool allow_scalar = false) const;
  // The number under `key`, or `fallback` when the key is absent (or its value is wrong, then reported).
  double number_or(std::string_view key, double fallback, std::string_view what) const;

  void error(const std::string& message) const;
  void warning(const std::string& message) const;
  SourceLocation where() const;
  const std::string& file() const;  // the scenario file (relative paths in it are relative to its directory)
  Diagnostics& diagnostics() const;

  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

}  // namespace kbc::sim
