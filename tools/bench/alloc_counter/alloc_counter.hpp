// Counts the heap allocations made on this thread while it is armed, so that `kbc bench` and the
// tests can say "this call allocates nothing". alloc_counter.cpp replaces the global operator
// new/delete and malloc/calloc/realloc/free (forwarding to glibc's allocator); disarmed (the default,
// and on every other thread) they only forward. Linked (the kbc_alloc_counter object library) into
// the kbc executable and the test binary only, never into the libraries a host links.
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
