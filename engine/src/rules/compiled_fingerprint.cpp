// rule_base_fingerprint(): everything a compiled rule base's code depends on, hashed.
#include <cstring>

#include "kbc/rules/compiled.hpp"
#include "kbc/rules/rule_base.hpp"

namespace kbc {

namespace {
// 64-bit FNV-1a over the values fed to it.
class Fingerprint {
 public:
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      hash_ ^= (v >> (8 * i)) & 0xffu;
      hash_ *= 0x100000001b3ull;
    }
  }
  void add(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  }
  void add(int v) { add(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  void add(const Expression& e) {
    add(static_cast<int>(e.code.size()));
    for (const Instruction& in : e.code) {
      add(static_cast<int>(in.op));
      add(static_cast<int>(in.count));
      add(in.index);
      add(in.value);
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

constexpr int generator_version = 9;  // bump when generate_compiled_rules() changes what it emits
}  // namespace

std::uint64_t rule_base_fingerprint(const RuleBase& base) {
  Fingerprint f;
  f.add(generator_version);
  f.add(static_cast<int>(base.templates.size()));
  for (const Template& t : base.templates) f.add(static_cast<int>(t.slots.size()));
  f.add(static_cast<int>(base.parameters.size()));
  f.add(static_cast<int>(base.functions.size()));
  for (const FunctionSpec& fn : base.functions) f.add(fn.arity);
  f.add(static_cast<int>(base.goals.size()));
  f.add(static_cast<int>(base.groups.size()));
  f.add(static_cast<int>(base.rules.size()));
  for (const Rule& r : base.rules) {
    f.add(r.group);
    f.add(r.salience);
    f.add(r.concludes);
    f.add(static_cast<int>(r.patterns.size()));
    for (const Pattern& p : r.patterns) f.add(p.template_index);
    f.add(static_cast<int>(r.conditions.size()));
    for (const Condition& c : r.conditions) f.add(c.test);
    f.add(static_cast<int>(r.actions.size()));
    for (const Action& a : r.actions) {
      f.add(static_cast<int>(a.kind));
      f.add(a.pattern);
      f.add(a.slot);
      f.add(a.parameter);
      f.add(a.template_index);
      f.add(a.value);
      f.add(static_cast<int>(a.slot_values.size()));
      for (const auto& sv : a.slot_values) {
        f.add(sv.first);
        f.add(sv.second);
      }
      f.add(a.goal.goal);
      f.add(static_cast<int>(a.goal.argument_patterns.size()));
      for (int p : a.goal.argument_patterns) f.add(p);
    }
  }
  return f.value();
}

}  // namespace kbc
