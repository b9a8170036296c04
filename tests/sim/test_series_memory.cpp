// Series memory (kbc/sim/series_memory.hpp): large series in 2 MB-aligned mappings advised for huge
// pages, small ones on the heap, and either kind an ordinary vector to its users.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "kbc/sim/series_memory.hpp"

namespace {
using kbc::sim::series_memory::huge_page;

bool aligned_to_huge_page(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % huge_page == 0; }

// The AnonHugePages of the mapping that holds `p` (kB), from /proc/self/smaps; -1 if not found.
long huge_kb_of(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t from = 0, to = 0;
    char dash = 0;
    std::istringstream head(line);
    if (line.find(':') > line.find(' ') && (head >> std::hex >> from >> dash >> to) && dash == '-') {
      inside = from <= at && at < to;
      continue;
    }
    if (inside && line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
  }
  return -1;
}

bool kernel_offers_huge_pages() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(f, modes);
  return modes.find("[always]") != std::string::npos || modes.find("[madvise]") != std::string::npos;
}
}  // namespace

TEST_CASE("a series of a megabyte or more is mapped 2 MB-aligned; a smaller one comes from the heap", "[series]") {
  CHECK_FALSE(kbc::sim::series_memory::maps(1000));
  CHECK_FALSE(kbc::sim::series_memory::maps(kbc::sim::series_memory::huge_threshold - 1));
  if (!kbc::sim::series_memory::maps(kbc::sim::series_memory::huge_threshold)) {
    WARN("series memory is heap memory in this build (AddressSanitizer or not Linux)");
    return;
  }
  kbc::sim::Series<double> small(1000, 1.0), large(300001, std::nan(""));
  CHECK(aligned_to_huge_page(large.data()));
  CHECK(std::isnan(large.front()));
  CHECK(std::isnan(large.back()));
  large[150000] = 2.5;
  kbc::sim::Series<double> copy = large;  // a copy is a series of its own, mapped as well
  CHECK(copy.data() != large.data());
  CHECK(aligned_to_huge_page(copy.data()));
  CHECK(copy[150000] == 2.5);
  large.resize(10);  // shrinking keeps the block; growing past it maps a new one and frees the old
  large.shrink_to_fit();
  CHECK(large.size() == 10);
  CHECK(large.capacity() == 10);
  CHECK(small.size() == 1000);
}

TEST_CASE("a large series's memory is in huge pages where the kernel offers them", "[series]") {
  if (!kbc::sim::series_memory::maps(kbc::sim::series_memory::huge_threshold) || !kernel_offers_huge_pages()) {
    WARN("no transparent huge pages here: the series stay in 4 KB pages");
    return;
  }
  kbc::sim::Series<double> series(2 * huge_page / sizeof(double), 0.0);  // touches both 2 MB pages
  const long huge = huge_kb_of(series.data());
  INFO("AnonHugePages of the series's mapping: " << huge << " kB");
  CHECK(huge >= 2048);
}
