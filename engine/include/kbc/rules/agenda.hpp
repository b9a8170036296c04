// The agenda: rule instantiations whose conditions hold, and the conflict-resolution order that
// picks the next one to fire. The order is total: salience (higher first), then recency (the
// instantiation whose facts changed most recently, compared newest stamp first), then the rule's
// position in the file, then fact ids. Capacity is fixed when the engine is built.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "kbc/rules/working_memory.hpp"

namespace kbc {

struct Activation {
  int rule = 0;
  int salience = 0;
  int group = 0;
  int fact_count = 0;
  std::array<FactId, max_patterns_per_rule> facts{};
  std::array<std::uint64_t, max_patterns_per_rule> recency{};  // the facts' stamps, newest first
};

// True when `a` fires before `b`.
bool fires_before(const Activation& a, const Activation& b);

class Agenda {
 public:
  explicit Agenda(int capacity) { items_.reserve(capacity); }
  bool add(const Activation& activation);  // false when full
  void remove_with_fact(FactId fact);
  bool remove(int rule, const FactId* facts, int count);
  // Index of the next activation of `group` to fire, or -1.
  int next(int group) const;
  Activation take(int index);
  const std::vector<Activation>& items() const { return items_; }
  bool contains(int rule, const FactId* facts, int count) const;

 private:
  std::vector<Activation> items_;
};

}  // namespace kbc
