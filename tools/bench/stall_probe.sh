#!/bin/sh
# How often this machine stalls a busy loop for more than 10 µs, to hold kbc bench's `over_10us` against:
# a plain loop of about 1 µs of arithmetic per iteration (writing PAGES pages of a buffer in each, 0 by
# default), timed like kbc bench times a step. Prints the median iteration, the iterations over 10 µs,
# and that count per µs of measured time, the figure to compare with kbc bench's over_10us / (steps ×
# median) of the same minute; then the longest iteration and those over 50 µs, to hold kbc bench's max
# against (a loop that allocates, locks and calls nothing: what this machine does to any 1 µs step).
#   tools/bench/stall_probe.sh [PAGES] [ITERATIONS]      (defaults 0 and 400000; needs g++)
set -eu
PAGES=${1:-0}
ITERATIONS=${2:-400000}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
cat > "$DIR/probe.cpp" <<'CPP'
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>
int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const int pages = std::atoi(argv[1]);
  const long iterations = std::atol(argv[2]);
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(iterations));
  std::vector<char> buffer(static_cast<std::size_t>(pages + 1) * 4096, 1);
  volatile double x = 1;
  for (long k = 0; k < iterations; ++k) {
    const auto t0 = Clock::now();
    for (int p = 0; p < pages; ++p) buffer[static_cast<std::size_t>(p) * 4096 + (k & 63) * 64] += 1;
    for (int i = 0; i < 200; ++i) x = x * 1.0000001 + 1e-9;
    const auto t1 = Clock::now();
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  long over = 0, over50 = 0;
  double total = 0;
  for (double v : t) { over += v > 10; over50 += v > 50; total += v; }
  std::sort(t.begin(), t.end());
  std::printf("stall_probe: %d written pages, %ld iterations: median %.3f us, %ld over 10 us, %.4f %% per us of measured time; "
              "max %.1f us, %ld over 50 us\n",
              pages, iterations, t[t.size() / 2], over, 100.0 * static_cast<double>(over) / total, t.back(), over50);
}
CPP
g++ -O2 -o "$DIR/probe" "$DIR/probe.cpp"
"$DIR/probe" "$PAGES" "$ITERATIONS"
