// The firing trace of one run: which rule fired on which facts, with the facts' slot values before
// and after its actions. Recording is switched on by the host; its buffers are allocated then.
// A host reads it after Controller::step(), with controller.engine().set_tracing(true) called once
// before its loop: for each Firing f of engine.trace().firings(), engine.rules().rules[f.rule] is the
// rule, f.facts[0 .. f.fact_count) the facts its patterns matched, and from values()[f.values] on, per
// fact, that fact's slots before the actions, then after. Recording never allocates once enabled.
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

// One step of a backward-chaining proof: a goal tried with a rule, and how it ended.
struct ProofStep {
  enum class Outcome { proved, failed, cycle, too_deep };
  int goal = 0;
  int rule = -1;  // the rule that proved it; -1 when no rule did
  int depth = 0;  // 0 for the goal a rule or the host asked for; sub-goals deeper
  Outcome outcome = Outcome::failed;
  int firing = -1;  // index in firings() of the forward firing that asked; -1 from the host API
  int argument_count = 0;
  std::array<FactId, max_patterns_per_rule> arguments{};
};
const char* to_string(ProofStep::Outcome outcome);

class Trace {
 public:
  void enable(int firing_capacity);
  void disable();
  bool enabled() const { return enabled_; }
  void clear() {
    firings_.clear();
    values_.clear();
    proofs_.clear();
    dropped_ = 0;
  }

  const std::vector<Firing>& firings() const { return firings_; }
  const std::vector<double>& values() const { return values_; }
  int dropped() const { return dropped_; }  // firings not recorded because the buffer was full
  // Proof steps in the order they ended (a sub-goal before the goal that required it).
  const std::vector<ProofStep>& proofs() const { return proofs_; }

  // Used by the engine.
  Firing* begin_firing(const WorkingMemory& memory, int rule, const FactId* facts, int count);
  void end_firing(const WorkingMemory& memory, Firing& firing);
  void add_proof(const ProofStep& step);
  template <class Archive>
  void visit_state(Archive& archive) {  // state_io.hpp
    archive.field(enabled_);
    archive.field(firings_);
    archive.field(values_);
    archive.field(proofs_);
    archive.field(dropped_);
  }

 private:
  bool enabled_ = false;
  std::vector<Firing> firings_;
  std::vector<double> values_;
  std::vector<ProofStep> proofs_;
  int dropped_ = 0;
};

}  // namespace kbc
