// Series memory (see series_memory.hpp): large blocks mapped 2 MB-aligned and advised for huge pages.
#include "series_memory.hpp"

#include <cstdint>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define KBC_SERIES_MAPS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KBC_SERIES_MAPS 0
#endif
#endif
#if !defined(KBC_SERIES_MAPS) && defined(__linux__) && defined(MADV_HUGEPAGE)
#define KBC_SERIES_MAPS 1
#endif
#ifndef KBC_SERIES_MAPS
#define KBC_SERIES_MAPS 0
#endif

namespace kbc::series_memory {

namespace {
std::size_t mapped_size(std::size_t bytes) { return (bytes + huge_page - 1) / huge_page * huge_page; }
}  // namespace

bool maps(std::size_t bytes) noexcept { return KBC_SERIES_MAPS && bytes >= huge_threshold; }

void* allocate(std::size_t bytes) {
#if KBC_SERIES_MAPS
  if (maps(bytes)) {
    const std::size_t size = mapped_size(bytes);
    // One huge page more than needed, so that an aligned start lies inside; the ends are unmapped.
    void* raw = mmap(nullptr, size + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (start + huge_page - 1) / huge_page * huge_page;
    if (aligned > start) munmap(raw, aligned - start);
    if (const std::size_t tail = start + size + huge_page - (aligned + size)) munmap(reinterpret_cast<void*>(aligned + size), tail);
    void* p = reinterpret_cast<void*>(aligned);
    madvise(p, size, MADV_HUGEPAGE);  // advice only: where it is refused, the pages are 4 KB ones
    return p;
  }
#endif
  return ::operator new(bytes);
}

void deallocate(void* p, std::size_t bytes) noexcept {
#if KBC_SERIES_MAPS
  if (maps(bytes)) {
    munmap(p, mapped_size(bytes));
    return;
  }
#endif
  ::operator delete(p);
}

}  // namespace kbc::series_memory
