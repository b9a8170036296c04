// Series memory (see series_memory.hpp): large blocks mapped 2 MB-aligned and advised for huge pages.
#include "kbc/sim/series_memory.hpp"

#include <cstdint>
#include <new>

#include "address_sanitizer.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if !KBC_ADDRESS_SANITIZER && defined(__linux__) && defined(MADV_HUGEPAGE)
#define KBC_SERIES_MAPS 1
#else
#define KBC_SERIES_MAPS 0
#endif

namespace kbc::sim::series_memory {

namespace {
std::size_t mapped_size(std::size_t bytes) { return (bytes + huge_page - 1) / huge_page * huge_page; }

#if KBC_SERIES_MAPS
// `size` bytes (a multiple of huge_page), 2 MB-aligned, advised for huge pages.
void* map_huge(std::size_t size) {
  // One huge page more than needed, so that an aligned start lies inside; the ends are unmapped.
  void* raw = mmap(nullptr, size + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + huge_page - 1) / huge_page * huge_page;
  const std::size_t head = aligned - start;  // below huge_page; the tail is the rest of the extra page
  if (head > 0) munmap(raw, head);
  munmap(reinterpret_cast<void*>(aligned + size), huge_page - head);
  void* p = reinterpret_cast<void*>(aligned);
  madvise(p, size, MADV_HUGEPAGE);  // advice only: where it is refused, the pages are 4 KB ones
  return p;
}
void unmap(void* p, std::size_t size) noexcept { munmap(p, size); }
#else
// Never called: maps() is false here.
void* map_huge(std::size_t) { throw std::bad_alloc(); }
void unmap(void*, std::size_t) noexcept {}
#endif
}  // namespace

bool maps(std::size_t bytes) noexcept { return KBC_SERIES_MAPS && bytes >= huge_threshold; }

void* allocate(std::size_t bytes) { return maps(bytes) ? map_huge(mapped_size(bytes)) : ::operator new(bytes); }

void deallocate(void* p, std::size_t bytes) noexcept {
  if (maps(bytes)) unmap(p, mapped_size(bytes));
  else ::operator delete(p);
}

}  // namespace kbc::sim::series_memory
