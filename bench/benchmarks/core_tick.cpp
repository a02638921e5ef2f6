// Cost of one decision frame of the core: the per-finger maximum over a full 7-pad PPS frame
// (162 tactels) plus one PaperPolicy tick, and one TaskLoop tick on a trivial in-memory hand.
// A tick runs at 30 Hz on the real hand, so anything near a microsecond is irrelevant there;
// it matters for sweeps and counterfactual replays that run millions of frames.
//
// allocs_per_tick counts heap allocations inside the timed loop (global operator new is
// replaced in this program for that purpose); policy.hpp promises 0.
//
//   bench_core_tick --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/core/tactile.hpp"
#include "fingerbench/core/task_loop.hpp"

namespace {
std::atomic<std::uint64_t> allocation_count{0};
}  // namespace

void* operator new(std::size_t n) {
  allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// GCC pairs the replaced operator new with free() once both are inlined and warns; the pairing
// is correct here (malloc inside operator new).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace fingerbench::core {
namespace {

std::uint64_t allocations() { return allocation_count.load(std::memory_order_relaxed); }

Thresholds band() {
  Thresholds t;
  for (FingerThresholds& f : t.finger) f = {20.0, 10.0, 15.0};
  t.max_readjustments = 3;
  t.torque_increment_nm = 0.02;
  t.contact_floor_kpa = 1.0;
  return t;
}

// A cycle of frames whose per-finger maximum drifts slowly between 17 and 31 kPa (so the policy
// accepts, readjusts and spends increments, but never stops), on a contact blob of a few tactels
// and sensor noise of up to 1.4 kPa elsewhere, quantised like the PPS pads.
std::vector<TactileFrame> make_frames(const TactileLayout& layout, int count) {
  std::mt19937_64 rng(42);
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<TactileFrame> frames;
  for (int k = 0; k < count; ++k) {
    TactileFrame frame(layout.tactel_count());
    frame.seq = static_cast<std::uint64_t>(k);
    for (double& p : frame.pressures_kpa) p = quantise_pressure(1.4 * unit());
    for (int f = 1; f <= kFingerCount; ++f) {
      const double peak = 24.0 + 7.0 * std::sin(0.05 * k + 2.1 * f);
      // The blob sits on the inner pad for F1, the outer pad for F2 and F3.
      const auto ranges = layout.finger_ranges(f);
      const TactelRange pad = ranges[f == 1 ? 0 : ranges.size() - 1];
      const std::size_t centre = pad.begin + (pad.end - pad.begin) / 2;
      for (std::size_t i = centre - 2; i <= centre + 2; ++i) {
        const double falloff =
            1.0 - 0.2 * std::abs(static_cast<double>(i) - static_cast<double>(centre));
        frame.pressures_kpa[i] = quantise_pressure(peak * falloff);
      }
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

constexpr int kFrameCycle = 1024;

void BM_PaperPolicyTick(benchmark::State& state) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  const std::vector<TactileFrame> frames = make_frames(layout, kFrameCycle);
  PaperPolicy policy(band());
  NullEventSink sink;
  Observation obs;
  obs.layout = &layout;
  obs.waypoint_count = static_cast<std::size_t>(1) << 62;
  obs.torque_limit_nm = {0.1, 0.1, 0.1};
  obs.finger_max_kpa = finger_max_pressure(layout, frames[0].pressures_kpa);
  policy.reset(obs);
  std::size_t k = 0;
  std::uint64_t readjustments = 0;
  std::uint64_t stops = 0;
  const std::uint64_t before = allocations();
  for (auto _ : state) {
    const TactileFrame& frame = frames[k];
    k = (k + 1) % kFrameCycle;
    obs.seq = frame.seq;
    obs.frame = &frame;
    obs.finger_max_kpa = finger_max_pressure(layout, frame.pressures_kpa);
    const Command cmd = policy.tick(obs, sink);
    if (cmd.advance) ++obs.waypoints_done;
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      obs.torque_limit_nm[f] += cmd.torque_delta_nm[f];
      readjustments += cmd.torque_delta_nm[f] > 0.0 ? 1 : 0;
    }
    stops += cmd.verdict != Verdict::Continue ? 1 : 0;
    benchmark::DoNotOptimize(cmd);
  }
  if (stops > 0) state.SkipWithError("the scripted frames stopped the task");
  const auto allocs = static_cast<double>(allocations() - before);
  state.counters["allocs_per_tick"] =
      benchmark::Counter(allocs, benchmark::Counter::kAvgIterations);
  state.counters["readjusts_per_tick"] =
      benchmark::Counter(static_cast<double>(readjustments), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PaperPolicyTick);

// A hand that only hands out precomputed frames and stores what it is told.
class InMemoryHand final : public Hand {
 public:
  explicit InMemoryHand(const TactileLayout& layout)
      : layout_(layout), frames_(make_frames(layout, kFrameCycle)) {}
  const TactileLayout& tactile_layout() const override { return layout_; }
  MotorCounts positions() override { return positions_; }
  const TactileFrame& tactile() override {
    const TactileFrame& f = frames_[next_];
    next_ = (next_ + 1) % frames_.size();
    return f;
  }
  void command_positions(const MotorCounts& target) override { positions_ = target; }
  void set_torque_limit(int finger, double torque_nm) override {
    torque_nm_[static_cast<std::size_t>(finger - 1)] = torque_nm;
  }
  double torque_limit(int finger) const override {
    return torque_nm_[static_cast<std::size_t>(finger - 1)];
  }
  FaultStatus fault() const override { return {}; }
  void make_safe() override {}

 private:
  const TactileLayout& layout_;
  std::vector<TactileFrame> frames_;
  std::size_t next_ = 0;
  MotorCounts positions_{};
  FingerValues torque_nm_{0.1, 0.1, 0.1};
};

void BM_TaskLoopTick(benchmark::State& state) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  InMemoryHand hand(layout);
  PaperPolicy policy(band());
  NullEventSink sink;
  const std::vector<MotorCounts> path(100'000, MotorCounts{90000, 90000, 90000, 0});
  TaskLoop loop(hand, policy, path, sink, TaskConfig{.timeout_s = 1e15});
  loop.start(0.0);
  std::uint64_t restarts = 0;
  std::uint64_t stops = 0;
  const std::uint64_t before = allocations();
  for (auto _ : state) {
    if (!loop.tick(loop.next_tick_s())) {
      // The trajectory ran out (every ~10^5 ticks): start it again.
      ++restarts;
      stops += loop.outcome().end != TaskEnd::Completed ? 1 : 0;
      loop.start(loop.next_tick_s());
    }
  }
  const auto allocs = static_cast<double>(allocations() - before);
  state.counters["allocs_per_tick"] =
      benchmark::Counter(allocs, benchmark::Counter::kAvgIterations);
  if (stops > 0) state.SkipWithError("the scripted frames stopped the task");
  state.counters["restarts"] = static_cast<double>(restarts);
}
BENCHMARK(BM_TaskLoopTick);

void BM_FingerMaxPressure(benchmark::State& state) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  const std::vector<TactileFrame> frames = make_frames(layout, kFrameCycle);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(finger_max_pressure(layout, frames[k].pressures_kpa));
    k = (k + 1) % kFrameCycle;
  }
}
BENCHMARK(BM_FingerMaxPressure);

}  // namespace
}  // namespace fingerbench::core

BENCHMARK_MAIN();
