// Firing trace recording (see trace.hpp).
#include "kbc/rules/trace.hpp"

namespace kbc {

const char* to_string(ProofStep::Outcome outcome) {
  switch (outcome) {
    case ProofStep::Outcome::proved: return "proved";
    case ProofStep::Outcome::failed: return "failed";
    case ProofStep::Outcome::cycle: return "cycle";
    case ProofStep::Outcome::too_deep: return "too deep";
  }
  return "unknown";
}

void Trace::enable(int firing_capacity) {
  enabled_ = true;
  firings_.reserve(firing_capacity);
  proofs_.reserve(firing_capacity);
  values_.reserve(static_cast<std::size_t>(firing_capacity) * max_patterns_per_rule * max_slots_per_template * 2);
  clear();
}

void Trace::disable() {
  enabled_ = false;
  clear();
}

Firing* Trace::begin_firing(const WorkingMemory& memory, int rule, const FactId* facts, int count) {
  std::size_t needed = 0;
  for (int i = 0; i < count; ++i) needed += 2 * static_cast<std::size_t>(memory.slot_count(facts[i]));
  if (firings_.size() == firings_.capacity() || values_.size() + needed > values_.capacity()) {
    ++dropped_;
    return nullptr;
  }
  Firing f;
  f.rule = rule;
  f.fact_count = count;
  f.values = values_.size();
  for (int i = 0; i < count; ++i) {
    f.facts[i] = facts[i];
    const double* s = memory.slots(facts[i]);
    values_.insert(values_.end(), s, s + memory.slot_count(facts[i]));
    values_.insert(values_.end(), memory.slot_count(facts[i]), 0.0);  // "after", filled at the end
  }
  firings_.push_back(f);
  return &firings_.back();
}

void Trace::end_firing(const WorkingMemory& memory, Firing& firing) {
  std::size_t at = firing.values;
  for (int i = 0; i < firing.fact_count; ++i) {
    const int n = memory.slot_count(firing.facts[i]);
    const double* s = memory.slots(firing.facts[i]);  // a retracted fact keeps its last values
    for (int k = 0; k < n; ++k) values_[at + n + k] = s[k];
    at += 2 * static_cast<std::size_t>(n);
  }
}

}  // namespace kbc

namespace kbc {

void Trace::add_proof(const ProofStep& step) {
  if (proofs_.size() == proofs_.capacity()) {
    ++dropped_;
    return;
  }
  proofs_.push_back(step);
}

}  // namespace kbc
