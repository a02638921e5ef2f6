#pragma once
// A scripted hand behind the puck emulator: positions jump to their targets, pressures are set
// by the test.
#include <array>

#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/puck_emulator.hpp"

namespace fingerbench::hw::testing {

struct FakeHandModel : EmulatedHandModel {
  std::array<std::int32_t, 4> counts{1000, 2000, 3000, 500};
  std::array<std::array<double, kCellsPerPad>, 4> kpa{};
  std::array<std::int32_t, 4> mt{};
  std::array<int, 4> mode{};
  std::array<int, 4> homed{};

  std::int32_t position_counts(int m) override { return counts[static_cast<std::size_t>(m)]; }
  void pad_pressures_kpa(int m, std::span<double, kCellsPerPad> out) override {
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = kpa[static_cast<std::size_t>(m)][k];
  }
  void command_position(int m, std::int32_t c) override { counts[static_cast<std::size_t>(m)] = c; }
  void set_torque_limit_mt(int m, std::int32_t v) override { mt[static_cast<std::size_t>(m)] = v; }
  void set_mode(int m, int v) override { mode[static_cast<std::size_t>(m)] = v; }
  void home(int m) override {
    ++homed[static_cast<std::size_t>(m)];
    counts[static_cast<std::size_t>(m)] = 0;
  }
};

// Start-up settings that keep unit tests fast (no real 1 s wake-up wait).
inline BarrettHandConfig fast_config() {
  BarrettHandConfig c;
  c.wake_gap = std::chrono::milliseconds(0);
  c.wake_settle = std::chrono::milliseconds(0);
  c.hi_poll = std::chrono::milliseconds(1);
  c.hi_timeout = std::chrono::milliseconds(200);
  c.property_timeout = std::chrono::microseconds(2000);
  c.read_timeout = std::chrono::microseconds(2000);
  return c;
}

}  // namespace fingerbench::hw::testing
