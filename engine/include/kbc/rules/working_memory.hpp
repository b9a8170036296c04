// Working memory: the facts, each an instance of a template with numeric slots. Storage for every
// fact is allocated when the memory is created; asserting and retracting never allocate.
#pragma once

#include <cstdint>
#include <vector>

#include "kbc/rules/rule_base.hpp"

namespace kbc {

using FactId = std::int32_t;
inline constexpr FactId no_fact = -1;

class WorkingMemory {
 public:
  WorkingMemory(const RuleBase& rules, int facts_per_template);

  // A fact with the template's default slot values; no_fact when the template's capacity is full.
  FactId assert_fact(int template_index);
  void retract(FactId fact);

  bool alive(FactId fact) const { return fact >= 0 && fact < capacity() && alive_[fact]; }
  int template_of(FactId fact) const { return template_of_[fact]; }
  double* slots(FactId fact) { return values_.data() + offset_[fact]; }
  const double* slots(FactId fact) const { return values_.data() + offset_[fact]; }
  int slot_count(FactId fact) const { return slot_count_[template_of_[fact]]; }
  // Live facts of a template, in assertion order of their slots (deterministic).
  const std::vector<FactId>& facts_of(int template_index) const { return live_[template_index]; }
  int capacity() const { return static_cast<int>(alive_.size()); }

  // Recency: every assertion and every real change gets a new, larger stamp (a rule's run of slot
  // writes one per fact it changed: Engine::date_writes).
  std::uint64_t stamp(FactId fact) const { return stamp_[fact]; }
  void touch(FactId fact) { stamp_[fact] = ++clock_; }
  // What changes (state_io.hpp): the facts' values, which are live, their stamps and the free lists.
  template <class Archive>
  void visit_state(Archive& archive) {
    archive.field(values_);
    archive.field(alive_);
    archive.field(stamp_);
    archive.field(live_);
    archive.field(free_);
    archive.field(clock_);
  }

 private:
  std::vector<double> values_;
  std::vector<std::size_t> offset_;
  std::vector<int> template_of_;
  std::vector<int> slot_count_;
  std::vector<std::vector<double>> defaults_;
  std::vector<char> alive_;
  std::vector<std::uint64_t> stamp_;
  std::vector<std::vector<FactId>> live_;
  std::vector<std::vector<FactId>> free_;
  std::uint64_t clock_ = 0;
};

}  // namespace kbc
