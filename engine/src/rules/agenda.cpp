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

Agenda::Agenda(int capacity) {
  const std::size_t n = static_cast<std::size_t>(std::max(capacity, 0));
  items_.reserve(n);
  heap_position_.assign(n, -1);
  next_.assign(n * max_patterns_per_rule, -1);
  previous_.assign(n * max_patterns_per_rule, -1);
}

void Agenda::prepare(int groups, int facts) {
  heaps_.resize(static_cast<std::size_t>(std::max(groups, 1)));
  for (auto& heap : heaps_) heap.reserve(items_.capacity());
  head_.assign(static_cast<std::size_t>(std::max(facts, 0)), -1);
}

void Agenda::link(int item) {
  const Activation& a = items_[item];
  for (int j = 0; j < a.fact_count; ++j) {
    const auto f = static_cast<std::size_t>(a.facts[j]);
    if (f >= head_.size()) head_.resize(f + 1, -1);  // only an agenda the engine did not prepare
    const int n = node(item, j);
    previous_[n] = -1;
    next_[n] = head_[f];
    if (head_[f] >= 0) previous_[head_[f]] = n;
    head_[f] = n;
  }
}

void Agenda::unlink(int item) {
  const Activation& a = items_[item];
  for (int j = 0; j < a.fact_count; ++j) {
    const int n = node(item, j);
    if (previous_[n] >= 0) next_[previous_[n]] = next_[n];
    else head_[a.facts[j]] = next_[n];
    if (next_[n] >= 0) previous_[next_[n]] = previous_[n];
  }
}

void Agenda::sift_up(std::vector<int>& heap, int at) {
  const int item = heap[at];
  while (at > 0) {
    const int parent = (at - 1) / 2;
    if (!better(item, heap[parent])) break;
    place(heap, at, heap[parent]);
    at = parent;
  }
  place(heap, at, item);
}

void Agenda::sift_down(std::vector<int>& heap, int at) {
  const int item = heap[at];
  const int n = static_cast<int>(heap.size());
  for (;;) {
    int child = 2 * at + 1;
    if (child >= n) break;
    if (child + 1 < n && better(heap[child + 1], heap[child])) ++child;
    if (!better(heap[child], item)) break;
    place(heap, at, heap[child]);
    at = child;
  }
  place(heap, at, item);
}

bool Agenda::add(const Activation& activation) {
  Activation* a = begin_add();
  if (!a) return false;
  *a = activation;
  end_add();
  return true;
}

Activation* Agenda::begin_add() {
  if (items_.size() == items_.capacity()) return nullptr;
  return &items_.emplace_back();
}

void Agenda::end_add() {
  const int item = static_cast<int>(items_.size()) - 1;
  const Activation& activation = items_.back();
  const auto g = static_cast<std::size_t>(std::max(activation.group, 0));
  if (g >= heaps_.size()) heaps_.resize(g + 1);  // only an agenda the engine did not prepare
  auto& heap = heaps_[g];
  heap.push_back(item);
  sift_up(heap, static_cast<int>(heap.size()) - 1);
  link(item);
}

// Removes items_[index]; the last item moves into its place.
void Agenda::erase(int index) {
  unlink(index);
  {
    auto& heap = heaps_[static_cast<std::size_t>(std::max(items_[index].group, 0))];
    const int at = heap_position_[index];
    const int last = heap.back();
    heap.pop_back();
    if (at < static_cast<int>(heap.size())) {
      place(heap, at, last);
      sift_down(heap, at);
      sift_up(heap, heap_position_[last]);
    }
  }
  const int moved = static_cast<int>(items_.size()) - 1;
  if (index != moved) {
    unlink(moved);
    items_[index] = items_[moved];
    auto& heap = heaps_[static_cast<std::size_t>(std::max(items_[index].group, 0))];
    place(heap, heap_position_[moved], index);
    link(index);
  }
  heap_position_[moved] = -1;
  items_.pop_back();
}

void Agenda::remove_with_fact(FactId fact) {
  if (fact < 0 || static_cast<std::size_t>(fact) >= head_.size()) return;
  while (head_[fact] >= 0) erase(head_[fact] / max_patterns_per_rule);
}

namespace {
bool same(const Activation& a, int rule, const FactId* facts, int count) {
  if (a.rule != rule || a.fact_count != count) return false;
  for (int i = 0; i < count; ++i)
    if (a.facts[i] != facts[i]) return false;
  return true;
}
}  // namespace

// The item with this rule and these facts, or -1: looked for in the first fact's list of activations
// (every item, for an agenda the engine did not prepare).
int Agenda::find(int rule, const FactId* facts, int count) const {
  if (count > 0 && facts[0] >= 0 && static_cast<std::size_t>(facts[0]) < head_.size()) {
    for (int n = head_[facts[0]]; n >= 0; n = next_[n])
      if (same(items_[n / max_patterns_per_rule], rule, facts, count)) return n / max_patterns_per_rule;
    return -1;
  }
  for (std::size_t i = 0; i < items_.size(); ++i)
    if (same(items_[i], rule, facts, count)) return static_cast<int>(i);
  return -1;
}

bool Agenda::remove(int rule, const FactId* facts, int count) {
  const int item = find(rule, facts, count);
  if (item >= 0) erase(item);
  return item >= 0;
}

bool Agenda::contains(int rule, const FactId* facts, int count) const { return find(rule, facts, count) >= 0; }

int Agenda::next(int group) const {
  if (group < 0 || static_cast<std::size_t>(group) >= heaps_.size() || heaps_[group].empty()) return -1;
  return heaps_[group][0];
}

Activation Agenda::take(int index) {
  Activation a = items_[index];
  erase(index);
  return a;
}

}  // namespace kbc
