// policy.hpp and hand.hpp promise that a tick never allocates. This file replaces the global
// operator new/delete of the test program to count heap allocations (a replacement is
// necessarily program-wide; only the tests below look at the count), warms the loop up, and
// asserts that many further ticks allocate nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "fingerbench/core/paper_policy.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "scripted_hand.hpp"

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

Thresholds band() { return fingerbench::core::testing::band_thresholds(); }

// Slowly varying pressures between 12 and 28 kPa, out of phase per finger: the policy accepts,
// readjusts and spends its increments, but never stops (steps are far below the change threshold
// and the minimum is above safety).
FingerValues pressures_at(int frame) {
  FingerValues p{};
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    p[f] = 20.0 + 8.0 * std::sin(0.05 * frame + 2.1 * static_cast<double>(f));
  }
  return p;
}

TEST(NoAllocation, TheCounterSeesAllocations) {
  static void* volatile sink = nullptr;  // explicit operator calls may not be elided
  const std::uint64_t before = allocations();
  sink = ::operator new(16);
  ::operator delete(sink);
  EXPECT_EQ(allocations(), before + 1);
}

TEST(NoAllocation, PaperPolicyTick) {
  PaperPolicy policy(band());
  NullEventSink sink;
  Observation obs;
  obs.waypoint_count = 1'000'000;
  obs.torque_limit_nm = {0.1, 0.1, 0.1};
  obs.finger_max_kpa = pressures_at(0);
  policy.reset(obs);
  int readjust_frames = 0;
  auto step = [&](int frame) {
    obs.seq = static_cast<std::uint64_t>(frame);
    obs.time_s = frame / 30.0;
    obs.finger_max_kpa = pressures_at(frame);
    const Command cmd = policy.tick(obs, sink);
    if (cmd.advance) ++obs.waypoints_done;
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      obs.torque_limit_nm[f] += cmd.torque_delta_nm[f];
      if (cmd.torque_delta_nm[f] > 0.0) ++readjust_frames;
    }
    return cmd.verdict;
  };
  for (int frame = 1; frame <= 100; ++frame) ASSERT_EQ(step(frame), Verdict::Continue);
  const std::uint64_t before = allocations();
  for (int frame = 101; frame <= 10'000; ++frame) {
    if (step(frame) != Verdict::Continue) break;
  }
  EXPECT_EQ(allocations(), before);
  // The run went through the readjustment branch and kept executing waypoints.
  EXPECT_GT(readjust_frames, 100);
  EXPECT_GT(obs.waypoints_done, 1000u);
}

TEST(NoAllocation, TaskLoopTickOnAnInMemoryHand) {
  testing::ScriptedHand hand;
  PaperPolicy policy(band());
  NullEventSink sink;
  const std::vector<MotorCounts> path(20'000, MotorCounts{1000, 1000, 1000, 0});
  TaskLoop loop(hand, policy, path, sink, TaskConfig{.timeout_s = 1e9});
  hand.set_pressures(pressures_at(0));
  loop.start(0.0);
  int frame = 0;
  for (; frame < 100; ++frame) {
    hand.set_pressures(pressures_at(frame));
    ASSERT_TRUE(loop.tick(loop.next_tick_s()));
  }
  const std::uint64_t before = allocations();
  for (; frame < 10'000; ++frame) {
    hand.set_pressures(pressures_at(frame));
    if (!loop.tick(loop.next_tick_s())) break;
  }
  EXPECT_EQ(allocations(), before);
  EXPECT_FALSE(loop.finished());
  EXPECT_GT(loop.outcome().readjustments[0], 10u);
  EXPECT_GT(loop.outcome().waypoints_done, 1000u);
}

}  // namespace
}  // namespace fingerbench::core
