#pragma once
// The real-time loop: absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep, TIMER_ABSTIME),
// SCHED_FIFO and mlockall when permitted, per-cycle timing of the read / decide / command phases,
// deadline misses, and a Ctrl-C guard. RealClock is core::Clock in real time.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/hw/bus_load.hpp"

namespace fingerbench::hw {

// CLOCK_MONOTONIC in seconds since the clock was made (so task times read as run times).
class RealClock final : public core::Clock {
 public:
  RealClock();
  double now_s() override;
  void sleep_until(double t_s) override;  // absolute deadline, resumes after signals

 private:
  double origin_s_ = 0.0;
};

struct RtConfig {
  double rate_hz = 30.0;
  bool realtime = true;  // try SCHED_FIFO and mlockall
  int fifo_priority = 80;
  std::uint64_t max_cycles = 0;           // 0 = until the task ends or a stop is requested
  std::size_t reserve_cycles = 30 * 660;  // timing records preallocated (no allocation in loop)
};

// What apply_realtime() obtained; notes say why something was not granted.
struct RtSetup {
  bool fifo = false;
  bool memory_locked = false;
  std::string fifo_note;
  std::string lock_note;
};
// SCHED_FIFO for the calling thread and mlockall(MCL_CURRENT | MCL_FUTURE); never throws.
RtSetup apply_realtime(const RtConfig& config);

// One loop iteration in three phases; decide() returns false when the task has ended.
class PhasedTask {
 public:
  virtual ~PhasedTask() = default;
  virtual void read(double now_s) = 0;
  virtual bool decide(double now_s) = 0;
  virtual void command() = 0;
  // Bus traffic of the cycle just run, if the task talks to a bus.
  virtual const CycleTraffic* traffic() const { return nullptr; }
};

struct CycleTiming {
  double deadline_s = 0.0;  // when the cycle was due
  double wake_s = 0.0;      // when it started
  double read_s = 0.0;      // phase durations
  double decide_s = 0.0;
  double command_s = 0.0;
  double slack_s = 0.0;  // next deadline - end of command (negative: missed)
  CycleTraffic traffic{};
};

struct LoopStats {
  double period_s = 0.0;
  std::vector<CycleTiming> cycles;
  std::uint64_t deadline_misses = 0;
  std::uint64_t skipped_periods = 0;  // whole periods dropped after a miss to keep the phase
  bool stopped = false;               // ended by a stop request (Ctrl-C)
};

// Runs `task` every 1/rate_hz on absolute deadlines until decide() returns false, max_cycles
// passed or *stop becomes true. A cycle that overruns its period counts as a miss; the next
// deadline is then the first future one (no burst of catch-up cycles).
LoopStats run_periodic(PhasedTask& task, RealClock& clock, const RtConfig& config,
                       const std::atomic<bool>* stop = nullptr);

// While alive, SIGINT and SIGTERM set stop_requested() instead of killing the process, so the
// loop can end and leave the hand safe. One guard at a time.
class StopSignalGuard {
 public:
  StopSignalGuard();
  ~StopSignalGuard();
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;
  const std::atomic<bool>& flag() const;
  bool stop_requested() const { return flag().load(); }
};

// A process started in the background by a non-interactive shell (`hand-emu ... &` in a script)
// inherits SIGINT and SIGQUIT ignored (POSIX, "asynchronous lists"), so a Ctrl-C or `kill -INT`
// before a StopSignalGuard exists would be lost and the process would run on. Restores the
// default action of SIGINT and SIGTERM; call it first thing in a command that installs a guard
// later (the guard then restores the default when it ends).
void restore_default_stop_signals();

// Nearest-rank percentiles of a sample (sorted copy).
struct Percentiles {
  std::size_t count = 0;
  double p50 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};
Percentiles percentiles(std::vector<double> values);

// The loop-timing table: rows period jitter (|period - nominal|), wake latency, read, decide,
// command, compute (read + decide + command), slack; columns p50, p99, p99.9, max in
// microseconds. Then misses and, when traffic was recorded, the bus load per cycle.
std::string format_timing_table(const LoopStats& stats, double bitrate = kBarrettBitrate);

}  // namespace fingerbench::hw
