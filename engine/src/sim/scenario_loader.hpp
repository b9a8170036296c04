// The scenario loader shared by scenario.cpp (the file, the plant, the controller, faults and checks),
// scenario_predictor.cpp (the predictor and its prior) and scenario_trajectory.cpp (trajectories). Internal.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kbc/predictors/self_tuning.hpp"
#include "kbc/sim/registry.hpp"
#include "kbc/sim/scenario.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::sim::detail {

using yaml::Reader;

// A path written in the scenario file is relative to that file; one given on the command line (--set, --grid)
// is relative to the current directory, as a path typed in a shell is.
std::string resolve(const Reader& in, const YAML::Node& written, const std::string& scenario_file,
                    const std::string& relative);

class ScenarioLoader {
 public:
  ScenarioLoader(Reader& in, Scenario& out) : in_(in), out_(out) {}

  void load(const YAML::Node& root);

  void faults(const YAML::Node& node);

  // The keys each sensor fault needs: sensor_bias a value, sensor_saturate low < high, no other kind
  // low or high.
  bool fault_bounds(const YAML::Node& node, FaultSpec& f);

 private:
  // `kbc validate` reads a file as a rule base only when a line starts with `rules:`; a rule file
  // without one would otherwise get a list of every scenario key as missing.
  bool looks_like_rule_file(const YAML::Node& root);

  // A file the scenario refers to must exist and be readable. It is reported at the reference, as
  // missing input (exit 66): the scenario names it, but the fault may be elsewhere.
  bool readable(const std::string& path, const YAML::Node& reference, const std::string& what);
  // A file named at `node` (key `what`): its path, resolved as resolve() says, when it is named (not empty:
  // "name the `noun`") and readable (as a `kind`); nullopt, reported, otherwise.
  std::optional<std::string> named_file(const YAML::Node& node, const std::string& what, const std::string& noun,
                                        const std::string& kind);
  // Whether `node` (the plant or the servo, `what`) is a map with a `type`; reported where not.
  bool has_type(const YAML::Node& node, const std::string& what);

  std::optional<std::string> type_of(const YAML::Node& node, const std::string& what,
                                     const std::vector<std::string>& known);

  double number_or(const YAML::Node& map, const char* key, double fallback, const std::string& what);

  void subsystem(const YAML::Node& plant, const YAML::Node& servo, const YAML::Node* sensor);

  void predictor(const YAML::Node& node);

  // predictor.prior: `nominal`; a list of numbers (every axis's θ(0)); a list of such lists, one per axis;
  // or a map from axis names to lists or `nominal`. Every problem is reported at its node.
  void coupling(const YAML::Node& node, SelfTuningOptions& st);  // predictor.coupling
  void prior(const YAML::Node& node, SelfTuningOptions& st);

  // A host's predictor (registry.hpp): its factory reads the map; its horizon() is the scenario's.
  void registered_predictor(const YAML::Node& node, const std::string& type, const PredictorFactory& factory);

  // One trajectory for every axis ({type: ...}), or one per axis by name ({q1: {type: ...}, q2: {...}}).
  void trajectory(const YAML::Node& node);

  std::optional<FormulaSpec> formula(const YAML::Node& node, const std::string& what);

  int axes() const { return out_.subsystem ? out_.subsystem->axes() : 1; }
  static bool is_segments(const YAML::Node& node);

  // CSV: a header naming the axes (and optionally k and t), one row per sample from k = 0 (trajectory.hpp).
  void csv(const YAML::Node& node);

  void controller(const YAML::Node& node);

 public:
  void check_length();

  // Values a run would square and sum must stay finite: every Xd(k) it reads (k = 0 .. steps + horizon - 1,
  // with steps and horizon as --steps and --set left them) within max_signal_magnitude, reported at the
  // axis's trajectory; and the servo alone (Xr = Xd) over its first baseline_check_samples samples, reported
  // at the plant. A run checks the rest of the servo alone before it starts (runner.cpp).
  void check_finite();

 private:
  Reader& in_;
  Scenario& out_;
  SourceLocation csv_where_;
  std::string csv_path_;
  std::vector<SourceLocation> trajectory_where_;  // per axis: its trajectory's map
  std::string plant_type_, servo_type_;           // the subsystem's, for predictor.prior's messages
};

}  // namespace kbc::sim::detail
