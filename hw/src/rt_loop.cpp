#include "fingerbench/hw/rt_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace fingerbench::hw {
namespace {

timespec to_timespec(double t_s) {
  timespec ts{};
  const double sec = std::floor(t_s);
  ts.tv_sec = static_cast<time_t>(sec);
  ts.tv_nsec = static_cast<long>((t_s - sec) * 1e9);
  if (ts.tv_nsec >= 1000000000L) {
    ts.tv_sec += 1;
    ts.tv_nsec -= 1000000000L;
  }
  return ts;
}

// A signal handler can only reach static storage; this is the one process-wide flag, and
// StopSignalGuard makes sure only one owner uses it at a time.
std::atomic<bool> g_stop_requested{false};
std::atomic<bool> g_guard_active{false};
static_assert(std::atomic<bool>::is_always_lock_free, "signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int) { g_stop_requested.store(true); }

struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

double monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace

RealClock::RealClock() : origin_s_(monotonic_s()) {}

double RealClock::now_s() { return monotonic_s() - origin_s_; }

void RealClock::sleep_until(double t_s) {
  const timespec ts = to_timespec(t_s + origin_s_);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

RtSetup apply_realtime(const RtConfig& config) {
  RtSetup s;
  if (!config.realtime) {
    s.fifo_note = s.lock_note = "not requested";
    return s;
  }
  sched_param param{};
  param.sched_priority = std::clamp(config.fifo_priority, sched_get_priority_min(SCHED_FIFO),
                                    sched_get_priority_max(SCHED_FIFO));
  const int r = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  s.fifo = r == 0;
  s.fifo_note = s.fifo ? "SCHED_FIFO priority " + std::to_string(param.sched_priority)
                       : std::string("SCHED_FIFO refused: ") + std::strerror(r) +
                             " (needs CAP_SYS_NICE or an rtprio limit)";
  s.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  s.lock_note = s.memory_locked ? "memory locked"
                                : std::string("mlockall refused: ") + std::strerror(errno) +
                                      " (needs CAP_IPC_LOCK or a memlock limit)";
  return s;
}

LoopStats run_periodic(PhasedTask& task, RealClock& clock, const RtConfig& config,
                       const std::atomic<bool>* stop) {
  if (!(config.rate_hz > 0.0)) throw std::invalid_argument("run_periodic: rate_hz must be > 0");
  LoopStats stats;
  stats.period_s = 1.0 / config.rate_hz;
  stats.cycles.reserve(config.reserve_cycles);
  const double t0 = clock.now_s();
  std::uint64_t k = 0;  // period index of the next deadline
  for (std::uint64_t n = 0; config.max_cycles == 0 || n < config.max_cycles; ++n) {
    if (stop != nullptr && stop->load()) {
      stats.stopped = true;
      break;
    }
    CycleTiming c;
    c.deadline_s = t0 + static_cast<double>(k) * stats.period_s;
    clock.sleep_until(c.deadline_s);
    c.wake_s = clock.now_s();
    task.read(c.wake_s);
    const double t_read = clock.now_s();
    const bool running = task.decide(c.wake_s);
    const double t_decide = clock.now_s();
    task.command();
    const double t_end = clock.now_s();
    c.read_s = t_read - c.wake_s;
    c.decide_s = t_decide - t_read;
    c.command_s = t_end - t_decide;
    ++k;
    const double next = t0 + static_cast<double>(k) * stats.period_s;
    c.slack_s = next - t_end;
    if (c.slack_s < 0.0) {
      ++stats.deadline_misses;
      const auto behind =
          static_cast<std::uint64_t>(std::floor((t_end - next) / stats.period_s)) + 1;
      k += behind;
      stats.skipped_periods += behind;
    }
    if (const CycleTraffic* t = task.traffic()) c.traffic = *t;
    if (stats.cycles.size() < stats.cycles.capacity()) stats.cycles.push_back(c);
    if (!running) break;
  }
  return stats;
}

StopSignalGuard::StopSignalGuard() {
  if (g_guard_active.exchange(true)) throw std::logic_error("only one StopSignalGuard at a time");
  g_stop_requested.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &g_previous_int);
  sigaction(SIGTERM, &sa, &g_previous_term);
}

StopSignalGuard::~StopSignalGuard() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  g_guard_active.store(false);
}

void restore_default_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const std::atomic<bool>& StopSignalGuard::flag() const { return g_stop_requested; }

Percentiles percentiles(std::vector<double> values) {
  Percentiles p;
  p.count = values.size();
  if (values.empty()) return p;
  std::sort(values.begin(), values.end());
  const auto rank = [&](double q) {
    const auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::min(values.size(), std::max<std::size_t>(r, 1)) - 1];
  };
  p.p50 = rank(0.50);
  p.p99 = rank(0.99);
  p.p999 = rank(0.999);
  p.max = values.back();
  return p;
}

std::string format_timing_table(const LoopStats& stats, double bitrate) {
  std::vector<double> jitter, wake, read, decide, command, compute, slack, frames, bits;
  for (std::size_t i = 0; i < stats.cycles.size(); ++i) {
    const CycleTiming& c = stats.cycles[i];
    if (i > 0) jitter.push_back(std::fabs(c.wake_s - stats.cycles[i - 1].wake_s - stats.period_s));
    wake.push_back(c.wake_s - c.deadline_s);
    read.push_back(c.read_s);
    decide.push_back(c.decide_s);
    command.push_back(c.command_s);
    compute.push_back(c.read_s + c.decide_s + c.command_s);
    slack.push_back(c.slack_s);
    frames.push_back(c.traffic.frames());
    bits.push_back(static_cast<double>(c.traffic.bits));
  }
  std::string out;
  char line[160];
  std::snprintf(line, sizeof line, "%-14s %10s %10s %10s %10s %8s\n", "us", "p50", "p99", "p99.9",
                "max", "n");
  out += line;
  const auto row = [&](const char* name, std::vector<double> v) {
    const Percentiles p = percentiles(std::move(v));
    std::snprintf(line, sizeof line, "%-14s %10.1f %10.1f %10.1f %10.1f %8zu\n", name, p.p50 * 1e6,
                  p.p99 * 1e6, p.p999 * 1e6, p.max * 1e6, p.count);
    out += line;
  };
  row("period jitter", jitter);
  row("wake latency", wake);
  row("read", read);
  row("decide", decide);
  row("command", command);
  row("compute", compute);
  row("slack", slack);
  std::snprintf(line, sizeof line,
                "cycles %zu at %.1f Hz, deadline misses %llu (%llu periods skipped)\n",
                stats.cycles.size(), 1.0 / stats.period_s,
                static_cast<unsigned long long>(stats.deadline_misses),
                static_cast<unsigned long long>(stats.skipped_periods));
  out += line;
  const Percentiles pb = percentiles(bits);
  if (pb.max > 0.0) {
    const Percentiles pf = percentiles(frames);
    std::snprintf(line, sizeof line,
                  "bus per cycle: %.0f frames, %.0f bits (p50; max %.0f bits) = %.2f %% of %.0f "
                  "kbit/s at %.1f Hz; highest rate the bus allows: %.0f Hz\n",
                  pf.p50, pb.p50, pb.max, 100.0 * pb.p50 / (stats.period_s * bitrate),
                  bitrate / 1000.0, 1.0 / stats.period_s, bitrate / pb.max);
    out += line;
  }
  return out;
}

}  // namespace fingerbench::hw
