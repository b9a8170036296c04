// What compiled actions (kbc/rules/compiled.hpp) run through: the slots of the firing's facts, the
// parameters and host functions, and the engine's own writes, inline where the interpreter's are, so
// that a compiled firing changes working memory exactly as Engine::execute would. Included by the code
// `kbc compile` generates; not meant for hand-written code.
#pragma once

#include "kbc/rules/engine.hpp"

namespace kbc {

class CompiledFiring {
 public:
  CompiledFiring(Engine& engine, const FactId* facts, const double* const* fact_slots)
      : slots(fact_slots), parameters(engine.parameters_.data()), host(engine.host_.data()), engine_(engine), facts_(facts) {}

  const double* const* slots;  // per pattern: the fact's slots, as they are now
  const double* parameters;
  const HostFunction* host;

  // `pattern.slot: value`, as Engine::execute writes it: a slot no index keeps is written in place.
  void set_slot(int template_index, int pattern, int slot, double value) {
    const FactId fact = facts_[pattern];
    if (engine_.indexed_slots_[template_index] >> slot & 1u) engine_.set_slot(fact, slot, value);
    else engine_.write_in_place(fact, slot, value);
  }
  void set_parameter(int parameter, double value) { engine_.write_parameter(parameter, value); }
  void halt() { engine_.halted_ = true; }

 private:
  Engine& engine_;
  const FactId* facts_;
};

}  // namespace kbc
