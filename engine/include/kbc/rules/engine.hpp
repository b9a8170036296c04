// The production-rule engine: working memory + agenda + forward chaining over a compiled rule base.
//
// Semantics (documented in rules/README.md):
// - A rule's instantiation is a tuple of distinct facts, one per pattern of `match`, for which
//   every condition holds. Instantiations are kept incrementally: when a fact changes (assert,
//   a slot write that changes a value, retract) only tuples containing it are re-matched.
// - Refraction: an instantiation fires once; it is eligible again only after one of its facts
//   changes (or, for a condition that reads parameters, after it stops and starts holding again).
// - run() takes the groups in the order the rule base declares; within a group it fires the best
//   activation (see agenda.hpp) until none is left, then moves on. `halt` ends the run.
// - At most max_firings_per_run firings per run, whatever the rules say.
// - Backward chaining: `prove: goal(args)` (or Engine::prove) tries the goal's rules in salience
//   order, then file order; the first instantiation whose conditions hold and whose required
//   sub-goals are proved runs its actions and proves the goal. A goal already being proved with the
//   same arguments fails (a cycle), and so does one deeper than max_proof_depth.
// Nothing in run() allocates, locks, logs or throws.
#pragma once

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/agenda.hpp"
#include "kbc/rules/compiled.hpp"
#include "kbc/rules/rule_base.hpp"
#include "kbc/rules/state_io.hpp"
#include "kbc/rules/trace.hpp"
#include "kbc/rules/working_memory.hpp"

namespace kbc {

struct EngineOptions {
  int facts_per_template = 64;
  int agenda_capacity = 1024;
  int max_firings_per_run = 1000;
  int trace_capacity = 1024;  // firings recorded per run when tracing
  int max_proof_depth = 16;   // nesting of sub-goals
  // Fire a group whose rules each match one fact and only set its slots or parameters (rules/paper.yaml's
  // search) without the agenda: the same firings in the same order, with the matching for other
  // groups done once when the group ends. false: every group through the agenda (what the tests
  // compare it with). They differ only when the agenda overflows (capacity_exceeded).
  bool direct_groups = true;
  // Compiled rule bases (kbc/rules/compiled.hpp) the program links: the engine runs the one whose
  // fingerprint is its rule base's, if any (Engine::compiled() says which); the others are ignored.
  std::vector<const CompiledRuleBase*> compiled;
};

enum class RunStatus {
  finished,           // every group ran until no activation was left
  halted,             // a rule's `halt` ended the run
  firing_cap,         // max_firings_per_run reached; the run stopped there
  capacity_exceeded,  // the agenda or a template's fact capacity was full; some work was lost
  deadline,           // the host's deadline check said the sample's time was up; the run stopped there
};
const char* to_string(RunStatus status);

struct RunResult {
  RunStatus status = RunStatus::finished;
  int firings = 0;
};

class Engine {
 public:
  explicit Engine(std::shared_ptr<const RuleBase> rules, EngineOptions options = {});
  // A copy is a second engine in the same state, to be run on its own: it shares the rule base and its plan
  // (both immutable) and copies all that changes (working memory, agenda, trace, counters, parameters, the
  // matching state). Functions bound as HostFunction are copied, and the copy calls its own; a HostCall
  // binding and the deadline check keep their context, so a host that binds its own object binds the copy
  // again (Controller::clone does). Copying allocates: never in a step.
  Engine(const Engine& other);  // engine_state.cpp
  Engine& operator=(const Engine& other);
  Engine(Engine&&) = default;
  Engine& operator=(Engine&&) = default;

  const RuleBase& rules() const { return *rules_; }
  const std::shared_ptr<const RuleBase>& rule_base() const { return rules_; }
  const EngineOptions& options() const { return options_; }
  void set_max_firings_per_run(int cap) { options_.max_firings_per_run = cap; }

  // Binds a function the rule base declares under `functions:`. Returns false (and says why) when
  // the name is not declared. Every declared function must be bound before run().
  bool bind_function(std::string_view name, HostFunction function, std::string* error = nullptr);
  // The same with a plain function of `call.context` (HostCall): one indirect call per use, no
  // std::function; `call.context` must outlive the engine's runs.
  bool bind_function(std::string_view name, HostCall call, std::string* error = nullptr);
  std::vector<std::string> unbound_functions() const;

  // Facts. Host-side changes are matched at the start of the next run().
  FactId assert_fact(int template_index);  // no_fact when the template's capacity is full
  void retract(FactId fact);
  void set_slot(FactId fact, int slot, double value);  // ignored for a fact that is not live
  double slot(FactId fact, int slot) const { return memory_.slots(fact)[slot]; }
  const WorkingMemory& memory() const { return memory_; }

  // Parameters: start at the rule base's defaults.
  void set_parameter(int index, double value);
  double parameter(int index) const { return parameters_[index]; }
  const std::vector<double>& parameters() const { return parameters_; }

  RunResult run() noexcept;
  // A check asked before each firing (not at all when null): true stops the run with status
  // `deadline`. The host reads its own clock there; it must not block or throw.
  void set_deadline_check(bool (*expired)(void* context), void* context) {
    deadline_expired_ = expired;
    deadline_context_ = context;
  }
  // Proves a goal from the host (its facts then matched); false when no rule proves it, or when count is
  // not 0 to max_patterns_per_rule.
  bool prove(int goal, const FactId* arguments, int count) noexcept;

  void set_tracing(bool on);
  const Trace& trace() const { return trace_; }  // the firings of the last run
  // The activations waiting to fire. Exact between runs; read by a host function during a run, it may
  // still hold those the running direct group has fired (engine_direct.cpp).
  const Agenda& agenda() const { return agenda_; }
  std::uint64_t firing_count(int rule) const { return rule_firings_[rule]; }
  std::uint64_t rejected_parameter_writes() const { return rejected_parameter_writes_; }
  // The compiled form of the rule base the engine runs, or null: it interprets every rule.
  const CompiledRuleBase* compiled() const { return compiled_; }

  // All that changes between two runs, as bytes (state_io.hpp), for a checkpoint: not the rule base, its plan,
  // the options but the firing cap, nor the bindings. load_state() reads it into an engine made from the same
  // rule base with the same options (between runs, like save_state); false (in.error() says why) when it does
  // not fit, and the engine must then be thrown away.
  void save_state(StateWriter& out) const;
  bool load_state(StateReader& in);

 private:
  // The rule base compiled for matching (engine_plan.hpp): conditions as native comparisons where they
  // are `x op y` over slots, parameters and constants (with abs), each template's distinct
  // one-pattern conditions. Immutable and shared by copies of the engine.
  struct Plan;
  friend class CompiledFiring;

  void mark_changed(FactId fact) {
    if (is_changed_[fact]) return;
    is_changed_[fact] = 1;
    changed_.push_back(fact);
  }
  // Only a real change counts as a write: not the same bits, not an equal value (-0 for 0).
  static bool same_value(const double& a, const double& b) { return std::memcmp(&a, &b, sizeof a) == 0 || a == b; }
  // An action's slot writes: the value in place at once (`current` is that slot of the fact), the
  // change dated later. The bit of the slot when it really changed, else 0; the caller gathers them
  // per fact and gives them to date_writes() when the run of writes ends.
  static std::uint32_t write_at(double& current, int slot, double value) {
    if (same_value(current, value)) return 0;
    current = value;
    return 1u << slot;
  }
  // The end of a run of an action's slot writes to `fact` (`written`: the slots that changed): the
  // fact gets one new stamp and waits for matching. Engine::interpret and the compiled actions end a
  // run before any action that is not a slot write, and after the last; the facts in pattern order.
  void date_writes(FactId fact, std::uint32_t written) {
    if (!written) return;
    changed_slots_[fact] |= written;
    memory_.touch(fact);
    mark_changed(fact);
  }
  void write_parameter(int parameter, double value);  // an action's: rejected (and counted) outside its range
  void use_compiled(const RuleBase& base);            // picks options_.compiled's match (engine_compiled_rules.cpp)
  std::optional<std::size_t> function_to_bind(std::string_view name, bool callable, std::string* error) const;
  void settle();
  void update_alpha(FactId fact);
  void refresh_alpha_for_parameter(int parameter);
  void refresh_alpha(int template_index, int ref);
  void set_pass(int template_index, int local, int ref, bool pass);
  void update_gates(int parameter);
  void close_direct_position(int rule, bool closed);
  void match_fact(FactId fact);
  void match_rule_for_parameters(int rule);
  void extend(int rule, int position, int fixed_position, FactId fixed_fact);
  void extend_pair(int rule, int fixed_position, FactId fixed_fact);
  template <class Visit>
  void for_each_candidate(int rule, int position, Visit&& visit);
  bool stage_holds(const Rule& r, int position, const double* const* slots, const double* parameters) const;
  bool alpha_holds(int template_index, int ref, const double* slots) const;
  void add_activation(int rule);
  void fire(int rule, const FactId* facts, int fact_count) {  // inline: every firing passes here
    ++rule_firings_[rule];
    if (trace_.enabled()) return fire_traced(rule, facts, fact_count);
    current_firing_ = -1;
    execute(rule, facts, fact_count);
  }
  void fire_traced(int rule, const FactId* facts, int fact_count);  // the same, recorded in the trace
  void run_groups(RunResult& result);  // run()'s groups in order; the status set where one stops it early
  void execute(int rule, const FactId* facts, int fact_count);
  void interpret(int rule, const FactId* facts, int fact_count);  // execute() for a rule without compiled actions
  void write_slot(FactId fact, int slot, double value) {          // an asserted fact's slot
    changed_slots_[fact] |= 1u << slot;
    memory_.slots(fact)[slot] = value;
  }
  int local_of(FactId fact) const { return fact - template_first_[memory_.template_of(fact)]; }
  // Direct groups (engine_direct.cpp): the group's activations as per-fact masks of its rules, the
  // facts in a heap by their best activation; the rest of the matching waits for direct_flush().
  bool run_direct(int group, RunResult& result);
  void direct_enter(int group);
  void direct_flush(int group);
  int direct_best(int group, FactId fact);
  bool direct_before(int group, FactId a, FactId b) const;
  void direct_sift(int group, FactId fact);
  void direct_pop(int group);
  // A fact's masks of positions: active (an activation the agenda would hold), excluded (known not
  // to be one), fired (since the fact last changed); each direct_words_ words, one after the other.
  enum DirectMask { active_mask = 0, excluded_mask = 1, fired_mask = 2 };
  std::uint64_t* direct_mask(FactId fact, DirectMask which) {
    return direct_masks_.data() + (static_cast<std::size_t>(fact) * 3 + which) * direct_words_;
  }
  // After a firing at `position` on a direct fact whose masks start at `active` (its active_mask):
  // a fact that changed may fire every rule again; one that did not has that activation refracted.
  void direct_refract(std::uint64_t* active, int position, bool changed) {
    if (changed) {
      if (direct_words_ == 1) active[0] = active[1] = active[2] = 0;  // and the excluded and fired masks after it
      else std::fill_n(active, 3 * direct_words_, std::uint64_t{0});
      return;
    }
    const std::uint64_t m = std::uint64_t{1} << (position % 64);
    const int w = position / 64;
    active[w] &= ~m;
    active[direct_words_ + w] |= m;      // excluded
    active[2 * direct_words_ + w] |= m;  // fired
  }
  // Backward chaining (backward.cpp).
  bool prove_goal(int goal, const FactId* arguments, int count, int depth);
  bool try_goal_rule(int rule, int position, FactId* binding, const double** slots, int depth);

  std::shared_ptr<const RuleBase> rules_;
  EngineOptions options_;
  bool (*deadline_expired_)(void*) = nullptr;
  void* deadline_context_ = nullptr;
  WorkingMemory memory_;
  Agenda agenda_;
  Trace trace_;
  std::shared_ptr<const Plan> plan_;
  const CompiledRuleBase* compiled_ = nullptr;
  const CompiledRule* compiled_rules_ = nullptr;  // compiled_->rules
  std::vector<CompiledAlpha> compiled_alpha_;     // per template: its pass bits computed by compiled code, or null
  std::vector<double> parameters_;
  std::vector<double> settled_parameters_;  // values at the last match
  std::vector<char> parameter_changed_;
  bool any_parameter_changed_ = false;
  // The host functions: calls[i] is what evaluation calls, HostCall::of(functions[i]) or a plain binding. A
  // copy re-points the calls of the first kind at its own functions; a move takes the storage along.
  struct HostBindings {
    std::vector<HostFunction> functions;  // the functions bound as HostFunction (their storage: never resized)
    std::vector<HostCall> calls;
    std::vector<char> bound;
    HostBindings() = default;
    HostBindings(const HostBindings& other) { *this = other; }
    HostBindings& operator=(const HostBindings& other);
    HostBindings(HostBindings&&) = default;
    HostBindings& operator=(HostBindings&&) = default;
  };
  HostBindings host_;
  template <class Archive>
  void visit_state(Archive& archive);  // engine_state.cpp: save_state() and load_state()
  std::vector<FactId> changed_;
  std::vector<char> is_changed_;
  std::vector<std::uint64_t> rule_firings_;
  std::vector<std::vector<int>> rules_by_goal_;  // in the order they are tried
  // `arguments`: the caller's, which outlive the frame (it is popped before prove_goal returns) and do
  // not change while it is proved (prove() passes a copy of the host's).
  struct ProofFrame {
    int goal;
    int count;
    const FactId* arguments;
  };
  std::vector<ProofFrame> proof_stack_;  // goals being proved, for cycle detection
  int current_firing_ = -1;
  std::uint64_t rejected_parameter_writes_ = 0;
  bool capacity_exceeded_ = false;
  bool halted_ = false;
  // Matching scratch: the tuple being built and its slot pointers.
  std::array<FactId, max_patterns_per_rule> binding_{};
  std::array<const double*, max_patterns_per_rule> bound_slots_{};

  // Matching state (see engine_memory.cpp, engine_match.cpp): per rule whether its parameter-only conditions hold;
  // per template and fact which patterns' one-pattern conditions it passes (a bit per pattern reference).
  std::vector<char> gate_;
  std::vector<int> template_first_;                 // first fact id of each template
  std::vector<std::vector<std::uint64_t>> pass_;    // [template][local fact * words + word]
  std::vector<std::vector<std::uint64_t>> frozen_;  // [template][word]: bits of gated-off rules, not kept up to date
  std::vector<std::uint32_t> changed_slots_;        // per fact: slots written since it was last matched
  // Per fact, the list of pass bits it has set (so that nothing scans every pattern), and per-update scratch.
  std::vector<std::vector<int>> passing_;       // [template][local * bits + i]
  std::vector<std::vector<int>> passing_size_;  // [template][local]
  std::vector<int> scratch_refs_;
  // Direct groups: per fact whether the running group has activations of it, its best position
  // (-1: none), its place in the heap and the outcomes of its own conditions (ids below 64) until a
  // slot they read changes; and its masks (direct_mask()).
  struct DirectFact {  // written whole into a checkpoint (state_io.hpp): no padding, which would carry stale bytes
    std::uint64_t valid = 0, value = 0;
    std::int32_t best = -1, heap_at = -1;
    std::int32_t member = 0;  // 0 or 1
    std::int32_t unused = 0;
  };
  static_assert(sizeof(DirectFact) == 2 * sizeof(std::uint64_t) + 4 * sizeof(std::int32_t));
  std::vector<DirectFact> direct_fact_;
  void direct_admit(FactId fact, int words);  // the fact joins the running group, nothing known active
  // The activation the fact fires at `rule` leaves the agenda, where it is there: not when the fact
  // changed since it was matched (the flush matches it again).
  void direct_take(FactId fact, int rule) {
    if (!is_changed_[fact]) agenda_.remove(rule, &fact, 1);
  }
  std::vector<std::uint64_t> direct_masks_;
  FactId direct_firing_ = no_fact;               // the fact a direct group is firing on, while its actions run
  bool direct_disturbed_ = false;                // a host function wrote another fact, asserted or retracted meanwhile
  int direct_words_ = 0;                         // the most words of a mask of any direct group
  std::uint64_t direct_closed_ = 0;              // one-word groups: the positions whose gate is shut in this run
  std::vector<std::uint64_t> direct_closed_of_;  // per one-word direct group: the same, kept by update_gates()
  std::vector<FactId> direct_facts_;             // the facts with activations of the running group
  std::vector<FactId> direct_heap_;              // those with one, best first (direct_before())
};

}  // namespace kbc
