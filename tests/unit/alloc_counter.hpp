// Counts heap allocations made through operator new on this thread while a scope is armed, so a
// test can say "this call allocates nothing". The replacement operators live in alloc_counter.cpp;
// disarmed (the default, and on every other thread) they only forward to malloc/free.
#pragma once

#include <cstddef>

namespace alloc_counter {

void arm(bool on) noexcept;
std::size_t count() noexcept;  // allocations counted on this thread while armed

// Counts the allocations made on this thread during its lifetime.
class Scope {
 public:
  Scope() noexcept : start_(count()) { arm(true); }
  ~Scope() { arm(false); }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;
  std::size_t allocations() const noexcept { return count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace alloc_counter
