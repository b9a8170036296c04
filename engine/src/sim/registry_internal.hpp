// The registry's and ConfigNode's insides, for the scenario loader (internal to kbc::sim).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kbc/sim/registry.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::sim {

struct ConfigNode::Impl {
  yaml::Reader* reader;
  YAML::Node node;
};

inline ConfigNode view(yaml::Reader& reader, const YAML::Node& node) {
  return ConfigNode(std::make_shared<const ConfigNode::Impl>(ConfigNode::Impl{&reader, node}));
}

struct PlantType {
  std::string type;
  std::vector<std::string> servos;
  PlantFactory make;
};
std::optional<PlantType> find_plant(const std::string& type);
// A host's predictor (the built-in self_tuning and oracle are the loader's own: nullopt).
std::optional<PredictorFactory> find_predictor(const std::string& type);

}  // namespace kbc::sim
