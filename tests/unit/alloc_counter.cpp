// Replacement global operator new/delete for the test binary: every allocation made while this
// thread is armed is counted (see alloc_counter.hpp). Aligned forms use aligned_alloc.
#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace alloc_counter {
namespace {
thread_local bool armed = false;
thread_local std::size_t counted = 0;
}  // namespace

void arm(bool on) noexcept { armed = on; }
std::size_t count() noexcept { return counted; }

}  // namespace alloc_counter

namespace {
void* allocate(std::size_t size) noexcept {
  if (alloc_counter::armed) ++alloc_counter::counted;
  return std::malloc(size ? size : 1);
}
void* allocate_aligned(std::size_t size, std::align_val_t alignment) noexcept {
  if (alloc_counter::armed) ++alloc_counter::counted;
  const std::size_t a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = ((size ? size : 1) + a - 1) / a * a;  // aligned_alloc wants a multiple
  return std::aligned_alloc(a, rounded);
}
void* or_throw(void* p) {
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return or_throw(allocate(size)); }
void* operator new[](std::size_t size) { return or_throw(allocate(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t alignment) { return or_throw(allocate_aligned(size, alignment)); }
void* operator new[](std::size_t size, std::align_val_t alignment) { return or_throw(allocate_aligned(size, alignment)); }
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_aligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_aligned(size, alignment);
}

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
