// What compiled actions (kbc/rules/compiled.hpp) run through: the slots of the firing's facts, the
// parameters and host functions, and the engine's own writes, inline where the interpreter's are, so
// that a compiled firing changes working memory exactly as Engine::execute would. Included by the code
// `kbc compile` generates; not meant for hand-written code.
#pragma once

#include "kbc/rules/engine.hpp"

namespace kbc {

class CompiledFiring {
 public:
  // `fact_slots`: per pattern, the fact's slots in working memory (written here, read by the actions).
  CompiledFiring(Engine& engine, const FactId* facts, double* const* fact_slots)
      : slots(fact_slots),
        parameters(engine.parameters_.data()),
        host(engine.host_.calls.data()),
        engine_(engine),
        facts_(facts),
        at_(fact_slots) {}

  const double* const* slots;  // per pattern: the fact's slots, as they are now
  const double* parameters;
  const HostCall* host;

  // `pattern.slot: value`, as Engine::interpret writes it: in place; `written` (the pattern's, in this run of
  // writes) gains the slot when it changed.
  void set_slot(int pattern, int slot, double value, std::uint32_t& written) {
    written |= Engine::write_at(at_[pattern][slot], slot, value);
  }
  // The end of a run of writes (before any other action, and after the last; the patterns in order),
  // as Engine::interpret ends it: the fact's changes dated, `written` cleared for the next run.
  void date(int pattern, std::uint32_t& written) {
    engine_.date_writes(facts_[pattern], written);
    written = 0;
  }
  void set_parameter(int parameter, double value) { engine_.write_parameter(parameter, value); }
  void halt() { engine_.halted_ = true; }
  // `prove: goal(...)`, its arguments the facts of these patterns, as Engine::interpret proves it.
  void prove(int goal, const int* patterns, int count) {
    std::array<FactId, max_patterns_per_rule> arguments{};
    for (int i = 0; i < count; ++i) arguments[i] = facts_[patterns[i]];
    (void)engine_.prove_goal(goal, arguments.data(), count, 0);
  }

 private:
  Engine& engine_;
  const FactId* facts_;
  double* const* at_;  // `slots`, writable
};

}  // namespace kbc
