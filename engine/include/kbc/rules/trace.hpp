// The firing trace of one run: which rule fired on which facts, with the facts' slot values before
// and after its actions. Recording is switched on by the host; its buffers are allocated then.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "kbc/rules/working_memory.hpp"

namespace kbc {

struct Firing {
  int rule = 0;
  int fact_count = 0;
  std::array<FactId, max_patterns_per_rule> facts{};
  std::size_t values = 0;  // offset in Trace::values(): per fact, its slots before, then after
};

class Trace {
 public:
  void enable(int firing_capacity);
  void disable();
  bool enabled() const { return enabled_; }
  void clear() { firings_.clear(); values_.clear(); dropped_ = 0; }

  const std::vector<Firing>& firings() const { return firings_; }
  const std::vector<double>& values() const { return values_; }
  int dropped() const { return dropped_; }  // firings not recorded because the buffer was full

  // Used by the engine.
  Firing* begin_firing(const WorkingMemory& memory, int rule, const FactId* facts, int count);
  void end_firing(const WorkingMemory& memory, Firing& firing);

 private:
  bool enabled_ = false;
  std::vector<Firing> firings_;
  std::vector<double> values_;
  int dropped_ = 0;
};

}  // namespace kbc
