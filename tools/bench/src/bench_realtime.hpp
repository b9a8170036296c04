// kbc bench --realtime: the measuring thread made as real-time as this machine lets it be, for the
// measured loop only, then put back as it was. In order: mlockall(MCL_CURRENT | MCL_FUTURE), so that
// nothing pages; 512 KiB of stack touched, so that the stack does not fault either; the thread
// pinned to the last CPU it may run on (sched_setaffinity); SCHED_FIFO at priority 10
// (pthread_setschedparam: above every normal process, below the kernel's threaded interrupts at 50).
// A call that fails (not root, a container's limits) is reported in RealtimeFigures::warnings, which
// kbc bench prints on stderr, and the measurement goes on with what did take effect.
//
// The kernel's RT throttling (/proc/sys/kernel/sched_rt_runtime_us of every sched_rt_period_us,
// 950 000 of 1 000 000 by default) is left on: it stops a SCHED_FIFO thread that runs flat out for
// the rest of each period, 50 ms per second, which would be the run's max. So the loop paces itself
// as a control loop that runs one step per sampling interval does: after every 2 ms of running it
// sleeps 2 ms (pace()), half a CPU, under the budget, and the pinned CPU is the other processes' the
// other half of the time. Steps are timed inside, so the pauses are in no step's time.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include "bench.hpp"
#include "bench_stats.hpp"

namespace kbc::bench {

class RealtimeSection {
 public:
  static constexpr int priority = 10;
  static constexpr int stack_prefault_kib = 512;
  static constexpr long busy_us = 2000, pause_us = 2000;

  // Enters real time when figures.requested, and fills figures with what took effect.
  explicit RealtimeSection(RealtimeFigures& figures);
  // Call when the measured loop ends: the kernel's counts of preemptions and faults since the start.
  void end() noexcept;
  ~RealtimeSection();  // back to the scheduling, CPUs and memory locking there were before
  RealtimeSection(const RealtimeSection&) = delete;
  RealtimeSection& operator=(const RealtimeSection&) = delete;

  // Call after every step: sleeps pause_us once the loop has run busy_us since the last pause.
  void pace() noexcept {
    if (!active_) return;
    if (Clock::now() - since_ >= std::chrono::microseconds(busy_us)) pause();
  }

 private:
  void pin_to_one_cpu();  // each of these records what took effect, or a warning
  void enter_sched_fifo();
  void pause() noexcept;

  RealtimeFigures& figures_;
  bool active_ = false;
  bool restore_scheduling_ = false, restore_cpus_ = false, unlock_ = false;
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  cpu_set_t old_cpus_{};
  Clock::time_point since_{};
  long switches_ = 0, minor_ = 0, major_ = 0;  // at the start
};

}  // namespace kbc::bench
