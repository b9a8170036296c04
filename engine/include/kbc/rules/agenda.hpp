// The agenda: rule instantiations whose conditions hold, and the conflict-resolution order that
// picks the next one to fire. The order is total: salience (higher first), then recency (the
// instantiation whose facts changed most recently, compared newest stamp first), then the rule's
// position in the file, then fact ids. Capacity is fixed when the engine is built.
// Each group's activations form a heap in that order, and each fact lists the activations that
// contain it, so that taking the next activation and removing a fact's cost O(log n) and O(k).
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
  explicit Agenda(int capacity);
  bool add(const Activation& activation);  // false when full
  void remove_with_fact(FactId fact);
  bool remove(int rule, const FactId* facts, int count);
  // Index of the next activation of `group` to fire, or -1.
  int next(int group) const;
  Activation take(int index);
  const std::vector<Activation>& items() const { return items_; }
  bool contains(int rule, const FactId* facts, int count) const;
  template <class Archive>
  void visit_state(Archive& archive) {  // state_io.hpp
    archive.field(items_);
    archive.field(heaps_);
    archive.field(heap_position_);
    archive.field(next_);
    archive.field(previous_);
    archive.field(head_);
  }

 private:
  friend class Engine;
  // Sizes the heaps and fact lists so that nothing allocates later (the engine calls it once).
  void prepare(int groups, int facts);
  // add() in two steps, so that the engine fills the activation in place: nullptr when full.
  Activation* begin_add();
  void end_add();
  int find(int rule, const FactId* facts, int count) const;
  void erase(int index);
  bool better(int a, int b) const { return fires_before(items_[a], items_[b]); }
  void sift_up(std::vector<int>& heap, int at);
  void sift_down(std::vector<int>& heap, int at);
  void place(std::vector<int>& heap, int at, int item) {
    heap[at] = item;
    heap_position_[item] = at;
  }
  int node(int item, int j) const { return item * max_patterns_per_rule + j; }
  void link(int item);
  void unlink(int item);

  std::vector<Activation> items_;
  std::vector<std::vector<int>> heaps_;  // per group: item indexes, a binary heap on fires_before
  std::vector<int> heap_position_;       // per item
  std::vector<int> next_, previous_;     // per (item, fact position): the fact's list of activations
  std::vector<int> head_;                // per fact: first node of its list, or -1
};

}  // namespace kbc
