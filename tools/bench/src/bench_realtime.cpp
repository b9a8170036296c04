// kbc bench --realtime (bench_realtime.hpp).
#include "bench_realtime.hpp"

#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>

namespace kbc::bench {

namespace {

std::string failed(const std::string& call, int error, const std::string& consequence) {
  return "--realtime: " + call + " failed (" + std::strerror(error) + "); " + consequence;
}

// Touches stack_prefault_kib KiB of stack below this frame, so that the measured loop's stack is resident.
__attribute__((noinline)) void touch_stack() {
  volatile unsigned char stack[RealtimeSection::stack_prefault_kib * 1024];
  for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
  stack[sizeof stack - 1] = 0;
}

std::optional<long> read_number(const char* path) {
  std::ifstream in(path);
  long value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

}  // namespace

RealtimeSection::RealtimeSection(RealtimeFigures& figures) : figures_(figures) {
  if (!figures_.requested) return;
  active_ = true;
  auto& warn = figures_.warnings;

  figures_.rt_runtime_us = read_number("/proc/sys/kernel/sched_rt_runtime_us");
  figures_.rt_period_us = read_number("/proc/sys/kernel/sched_rt_period_us");
  if (!figures_.rt_runtime_us)
    warn.push_back("--realtime: cannot read /proc/sys/kernel/sched_rt_runtime_us (RT throttling unknown)");
  else if (*figures_.rt_runtime_us < 0)
    warn.push_back(
        "--realtime: RT throttling is off (sched_rt_runtime_us = -1): only the loop's own pacing "
        "(2 ms running, 2 ms asleep) leaves its CPU to anything else");

  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    figures_.mlockall = true;
    unlock_ = true;
  } else {
    warn.push_back(failed("mlockall(MCL_CURRENT | MCL_FUTURE)", errno, "pages may still fault while measuring"));
  }
  touch_stack();
  figures_.stack_prefault_kib = stack_prefault_kib;

  pin_to_one_cpu();
  enter_sched_fifo();
  figures_.busy_us = busy_us;
  figures_.pause_us = pause_us;
  rusage usage{};
  if (getrusage(RUSAGE_THREAD, &usage) == 0) {
    switches_ = usage.ru_nivcsw;
    minor_ = usage.ru_minflt;
    major_ = usage.ru_majflt;
  }
  since_ = Clock::now();
}

void RealtimeSection::end() noexcept {
  rusage usage{};
  if (!active_ || getrusage(RUSAGE_THREAD, &usage) != 0) return;
  figures_.involuntary_switches = usage.ru_nivcsw - switches_;
  figures_.minor_faults = usage.ru_minflt - minor_;
  figures_.major_faults = usage.ru_majflt - major_;
}

// Pins the thread to the last CPU it may run on.
void RealtimeSection::pin_to_one_cpu() {
  if (sched_getaffinity(0, sizeof old_cpus_, &old_cpus_) != 0) {
    figures_.warnings.push_back(failed("sched_getaffinity", errno, "the thread may migrate between CPUs"));
    return;
  }
  int last = -1;
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0 && last < 0; --cpu)
    if (CPU_ISSET(cpu, &old_cpus_)) last = cpu;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(last, &one);
  if (last < 0 || sched_setaffinity(0, sizeof one, &one) != 0) {
    figures_.warnings.push_back(
        failed("sched_setaffinity(CPU " + std::to_string(last) + ")", errno, "the thread may migrate between CPUs"));
    return;
  }
  restore_cpus_ = true;
  figures_.cpu = last;
}

void RealtimeSection::enter_sched_fifo() {
  const int get_error = pthread_getschedparam(pthread_self(), &old_policy_, &old_param_);
  if (get_error != 0) {
    figures_.warnings.push_back(failed("pthread_getschedparam", get_error, "measuring under the normal scheduler"));
    return;
  }
  sched_param param{};
  param.sched_priority = priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (error != 0) {
    figures_.warnings.push_back(failed("pthread_setschedparam(SCHED_FIFO, " + std::to_string(priority) + ")", error,
                                       "measuring under the normal scheduler"));
    return;
  }
  restore_scheduling_ = true;
  figures_.sched_fifo = true;
  figures_.priority = priority;
}

RealtimeSection::~RealtimeSection() {
  if (restore_scheduling_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  if (restore_cpus_) sched_setaffinity(0, sizeof old_cpus_, &old_cpus_);
  if (unlock_) munlockall();
}

void RealtimeSection::pause() noexcept {
  timespec pause{pause_us / 1000000, (pause_us % 1000000) * 1000};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &pause, &pause) == EINTR) {}
  ++figures_.pauses;
  since_ = Clock::now();
}

}  // namespace kbc::bench
