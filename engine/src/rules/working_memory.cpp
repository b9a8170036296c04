// Fact storage with fixed capacity per template (see working_memory.hpp).
#include "kbc/rules/working_memory.hpp"

#include <algorithm>

namespace kbc {

WorkingMemory::WorkingMemory(const RuleBase& rules, int facts_per_template) {
  const int templates = static_cast<int>(rules.templates.size());
  live_.resize(templates);
  free_.resize(templates);
  std::size_t values = 0;
  for (int t = 0; t < templates; ++t) {
    const int slots = static_cast<int>(rules.templates[t].slots.size());
    slot_count_.push_back(slots);
    defaults_.push_back(rules.templates[t].defaults);
    live_[t].reserve(facts_per_template);
    free_[t].reserve(facts_per_template);
    for (int i = 0; i < facts_per_template; ++i) {
      const FactId id = static_cast<FactId>(template_of_.size());
      template_of_.push_back(t);
      offset_.push_back(values);
      values += slots;
      free_[t].push_back(id);
    }
    std::reverse(free_[t].begin(), free_[t].end());  // hand out the lowest ids first
  }
  values_.assign(values, 0.0);
  alive_.assign(template_of_.size(), 0);
  stamp_.assign(template_of_.size(), 0);
}

FactId WorkingMemory::assert_fact(int template_index) {
  auto& free = free_[template_index];
  if (free.empty()) return no_fact;
  const FactId fact = free.back();
  free.pop_back();
  alive_[fact] = 1;
  std::copy(defaults_[template_index].begin(), defaults_[template_index].end(), slots(fact));
  live_[template_index].push_back(fact);
  touch(fact);
  return fact;
}

void WorkingMemory::retract(FactId fact) {
  if (!alive(fact)) return;
  alive_[fact] = 0;
  auto& live = live_[template_of_[fact]];
  live.erase(std::find(live.begin(), live.end(), fact));  // keeps the order of the others
  free_[template_of_[fact]].push_back(fact);
}

}  // namespace kbc
