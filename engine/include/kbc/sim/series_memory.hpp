// Memory for a run's per-sample series (runner.hpp's AxisSeries): in transparent huge pages where a
// series is large.
//
// A run keeps about ten series of steps + 1 values per axis, megabytes each for a long run, and that
// memory is fresh on every run. With 4 KB pages the kernel faults it in one page at a time; on a
// paravirtual guest that costs about 10 µs a page, and 12 MB of series then cost more than a tenth of a
// 200 000-sample run (`kbc bench`'s runner figure). A series of huge_threshold bytes or more is mapped
// on its own, 2 MB-aligned and advised for huge pages (madvise MADV_HUGEPAGE), so that it faults in a
// few 2 MB pages; smaller ones, and every one where the kernel has no such pages, behave as before.
#pragma once

#include <cstddef>
#include <vector>

namespace kbc::sim {

namespace series_memory {
inline constexpr std::size_t huge_page = std::size_t{2} << 20;
inline constexpr std::size_t huge_threshold = std::size_t{1} << 20;
// Whether allocate(bytes) maps the memory for huge pages (false under AddressSanitizer, which then
// sees every series as ordinary heap memory, and off Linux).
bool maps(std::size_t bytes) noexcept;
void* allocate(std::size_t bytes);                     // throws std::bad_alloc
void deallocate(void* p, std::size_t bytes) noexcept;  // bytes: as given to allocate()
}  // namespace series_memory

template <class T>
struct SeriesAllocator {
  using value_type = T;
  SeriesAllocator() noexcept = default;
  template <class U>
  SeriesAllocator(const SeriesAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(series_memory::allocate(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { series_memory::deallocate(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const SeriesAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const SeriesAllocator<U>&) const noexcept {
    return false;
  }
};

// One value per sample of a run.
template <class T>
using Series = std::vector<T, SeriesAllocator<T>>;

}  // namespace kbc::sim
