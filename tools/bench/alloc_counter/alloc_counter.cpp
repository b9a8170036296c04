// The allocation counter of alloc_counter.hpp: replacement global operator new/delete and
// malloc/calloc/realloc that count, on the calling thread and only while armed, every heap
// allocation, then forward to glibc's allocator. One source for the kbc executable (kbc bench) and
// the test binary; never linked into the libraries a host links.
#include "alloc_counter.hpp"
#include "address_sanitizer.hpp"  // engine/src/sim: series_memory.cpp needs it too

#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
}

// AddressSanitizer owns malloc and friends (replacing them crashes at start-up): under it only
// operator new/delete are replaced, and operator new counts.
#define KBC_REPLACE_MALLOC (!KBC_ADDRESS_SANITIZER)

namespace {
thread_local bool armed = false;
thread_local std::size_t counted = 0;
inline void note() noexcept {
  if (armed) ++counted;
}
void* counted_malloc(std::size_t size) noexcept {
  if (!KBC_REPLACE_MALLOC) note();
  return std::malloc(size ? size : 1);
}
void* or_throw(void* p) {
  if (!p) throw std::bad_alloc();
  return p;
}
void* aligned(std::size_t size, std::align_val_t alignment) noexcept {
  note();
  const std::size_t a = static_cast<std::size_t>(alignment);
  const std::size_t rounded = ((size ? size : 1) + a - 1) / a * a;  // aligned_alloc wants a multiple
  const bool was = armed;
  armed = false;  // aligned_alloc is glibc's, not counted twice
  void* p = std::aligned_alloc(a, rounded);
  armed = was;
  return p;
}
}  // namespace

namespace alloc_counter {
void arm(bool on) noexcept { armed = on; }
std::size_t count() noexcept { return counted; }
}  // namespace alloc_counter

#if KBC_REPLACE_MALLOC
extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#endif

// operator new goes through malloc above, which counts it (under ASan, counted_malloc counts).
void* operator new(std::size_t size) { return or_throw(counted_malloc(size)); }
void* operator new[](std::size_t size) { return or_throw(counted_malloc(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new(std::size_t size, std::align_val_t a) { return or_throw(aligned(size, a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return or_throw(aligned(size, a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept { return aligned(size, a); }
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept { return aligned(size, a); }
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
