// The Plan's direct groups: the groups Engine::run() can fire without the agenda (engine_direct.cpp).
#include <algorithm>

#include "rules/engine_plan.hpp"

namespace kbc {

namespace {

// Whether a rule's firing can change nothing but its one fact and parameters.
bool stays_on_its_fact(const Rule& r) {
  if (r.patterns.size() != 1) return false;
  for (const Action& a : r.actions)
    if (a.kind != ActionKind::set_slot && a.kind != ActionKind::set_parameter && a.kind != ActionKind::call &&
        a.kind != ActionKind::halt)
      return false;
  return true;
}

constexpr std::size_t max_needed_by_words = std::size_t{1} << 22;  // memory guard: 32 MB per template

}  // namespace

void Engine::Plan::plan_direct_groups(const RuleBase& base) {
  direct_groups.assign(base.groups.size(), {});
  direct_position.assign(base.rules.size(), -1);
  for (std::size_t g = 0; g < base.groups.size(); ++g) {
    std::vector<int> order;
    bool direct = true;
    for (std::size_t r = 0; r < base.rules.size(); ++r) {
      const Rule& rule = base.rules[r];
      if (rule.is_goal_rule() || rule.group != static_cast<int>(g)) continue;
      direct = direct && stays_on_its_fact(rule);
      order.push_back(static_cast<int>(r));
    }
    if (!direct || order.empty()) continue;
    // The agenda's order among the activations of one fact: salience, then position in the file.
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return base.rules[a].salience > base.rules[b].salience; });
    DirectGroup& dg = direct_groups[g];
    const int words = static_cast<int>((order.size() + 63) / 64);
    dg.words = words;
    dg.of_template.assign(templates.size() * static_cast<std::size_t>(words), 0);
    dg.needed_by.resize(templates.size());
    bool fits = true;
    for (std::size_t pos = 0; pos < order.size() && fits; ++pos) {
      const int r = order[pos];
      const int t = base.rules[r].patterns[0].template_index;
      const int ref = rules[r].ref[0];
      dg.rule.push_back(r);
      dg.salience.push_back(base.rules[r].salience);
      dg.ref.push_back(ref);
      const std::uint64_t bit = std::uint64_t{1} << (pos % 64);
      const std::size_t word = pos / 64;
      dg.of_template[static_cast<std::size_t>(t) * words + word] |= bit;
      auto& needed = dg.needed_by[t];
      const std::size_t size = templates[t].alpha.size() * static_cast<std::size_t>(words);
      if (size > max_needed_by_words) fits = false;
      else if (needed.size() != size) needed.assign(size, 0);
      std::uint64_t need = 0;
      bool need_fits = true;
      for (int id : templates[t].refs[ref].alpha) {
        if (fits) needed[static_cast<std::size_t>(id) * words + word] |= bit;
        if (id < 64) need |= std::uint64_t{1} << id;
        else need_fits = false;
      }
      dg.need.push_back(need);
      dg.need_fits.push_back(need_fits);
    }
    if (!fits) {
      dg = DirectGroup{};
      continue;
    }
    dg.direct = true;
    dg.one_word = words == 1 && std::all_of(dg.need_fits.begin(), dg.need_fits.end(), [](char c) { return c != 0; });
    for (std::size_t pos = 0; pos < order.size(); ++pos) direct_position[order[pos]] = static_cast<int>(pos);
    direct_words = std::max(direct_words, words);
  }
}

}  // namespace kbc
