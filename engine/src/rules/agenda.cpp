// Conflict resolution and activation storage (see agenda.hpp).
#include "kbc/rules/agenda.hpp"

#include <algorithm>

namespace kbc {

bool fires_before(const Activation& a, const Activation& b) {
  if (a.salience != b.salience) return a.salience > b.salience;
  const int n = std::min(a.fact_count, b.fact_count);
  for (int i = 0; i < n; ++i)
    if (a.recency[i] != b.recency[i]) return a.recency[i] > b.recency[i];
  if (a.fact_count != b.fact_count) return a.fact_count > b.fact_count;
  if (a.rule != b.rule) return a.rule < b.rule;
  for (int i = 0; i < a.fact_count; ++i)
    if (a.facts[i] != b.facts[i]) return a.facts[i] < b.facts[i];
  return false;
}

bool Agenda::add(const Activation& activation) {
  if (items_.size() == items_.capacity()) return false;
  items_.push_back(activation);
  return true;
}

void Agenda::remove_with_fact(FactId fact) {
  items_.erase(std::remove_if(items_.begin(), items_.end(),
                              [fact](const Activation& a) {
                                for (int i = 0; i < a.fact_count; ++i)
                                  if (a.facts[i] == fact) return true;
                                return false;
                              }),
               items_.end());
}

namespace {
bool same(const Activation& a, int rule, const FactId* facts, int count) {
  if (a.rule != rule || a.fact_count != count) return false;
  for (int i = 0; i < count; ++i)
    if (a.facts[i] != facts[i]) return false;
  return true;
}
}  // namespace

bool Agenda::remove(int rule, const FactId* facts, int count) {
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (!same(items_[i], rule, facts, count)) continue;
    items_[i] = items_.back();
    items_.pop_back();
    return true;
  }
  return false;
}

bool Agenda::contains(int rule, const FactId* facts, int count) const {
  return std::any_of(items_.begin(), items_.end(), [&](const Activation& a) { return same(a, rule, facts, count); });
}

int Agenda::next(int group) const {
  int best = -1;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (items_[i].group != group) continue;
    if (best < 0 || fires_before(items_[i], items_[best])) best = static_cast<int>(i);
  }
  return best;
}

Activation Agenda::take(int index) {
  Activation a = items_[index];
  items_[index] = items_.back();
  items_.pop_back();
  return a;
}

}  // namespace kbc
