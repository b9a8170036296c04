// ConfigNode (config_node.hpp): the scenario reader's checks on one node.
#include "kbc/sim/config_node.hpp"

#include "registry_internal.hpp"

namespace kbc::sim {

using yaml::Reader;

bool ConfigNode::is_map() const { return impl_->node.IsMap(); }
bool ConfigNode::is_list() const { return impl_->node.IsSequence(); }
bool ConfigNode::is_scalar() const { return impl_->node.IsScalar(); }
std::size_t ConfigNode::size() const {
  return impl_->node.IsMap() || impl_->node.IsSequence() ? impl_->node.size() : 0;
}

std::optional<ConfigNode> ConfigNode::get(std::string_view key) const {
  if (!impl_->node.IsMap()) return std::nullopt;
  auto value = Reader::get(impl_->node, key);
  if (!value) return std::nullopt;
  return view(*impl_->reader, *value);
}

std::optional<ConfigNode> ConfigNode::at(std::size_t index) const {
  if (!impl_->node.IsSequence() || index >= impl_->node.size()) return std::nullopt;
  return view(*impl_->reader, impl_->node[index]);
}

bool ConfigNode::check_keys(std::string_view what, std::initializer_list<std::string_view> required,
                            std::initializer_list<std::string_view> optional) const {
  return impl_->reader->check_map(impl_->node, what, required, optional);
}

std::optional<double> ConfigNode::number(std::string_view what) const {
  return impl_->reader->number(impl_->node, what);
}
std::optional<long long> ConfigNode::integer(std::string_view what) const {
  return impl_->reader->integer(impl_->node, what);
}
std::optional<std::string> ConfigNode::text(std::string_view what) const {
  return impl_->reader->text(impl_->node, what);
}
std::optional<bool> ConfigNode::boolean(std::string_view what) const {
  return impl_->reader->boolean(impl_->node, what);
}
std::optional<std::vector<double>> ConfigNode::numbers(std::string_view what, bool allow_scalar) const {
  return impl_->reader->numbers(impl_->node, what, allow_scalar);
}

double ConfigNode::number_or(std::string_view key, double fallback, std::string_view what) const {
  auto value = get(key);
  if (!value) return fallback;
  return value->number(std::string(what) + "." + std::string(key)).value_or(fallback);
}

void ConfigNode::error(const std::string& message) const { impl_->reader->error(impl_->node, message); }
void ConfigNode::warning(const std::string& message) const { impl_->reader->warning(impl_->node, message); }
SourceLocation ConfigNode::where() const { return impl_->reader->where(impl_->node); }
const std::string& ConfigNode::file() const { return impl_->reader->file(); }
Diagnostics& ConfigNode::diagnostics() const { return impl_->reader->diagnostics(); }

}  // namespace kbc::sim
