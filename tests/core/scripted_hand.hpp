#pragma once
// Test doubles for core: an in-memory Hand whose per-finger pressure is either scripted by the
// test or follows its torque limit (a blocked finger squeezes harder when its limit rises), a
// manual clock and an event sink that records. The hand never allocates after construction, so
// it can also serve the allocation test.
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/tactile.hpp"
#include "fingerbench/core/thresholds.hpp"

namespace fingerbench::core::testing {

class ScriptedHand final : public Hand {
 public:
  explicit ScriptedHand(TactileLayout layout = TactileLayout::pps_robotouch())
      : layout_(std::move(layout)), frame_(layout_.tactel_count()) {}

  // Scripted mode: the maximum pressure each finger reports from now on.
  void set_pressures(const FingerValues& kpa) {
    pressures_kpa_ = kpa;
    from_torque_ = false;
  }
  // Torque mode: pressure = gain * (torque limit - start) + base, per finger.
  void follow_torque(const FingerValues& base_kpa, double gain_kpa_per_nm) {
    pressures_kpa_ = base_kpa;
    gain_kpa_per_nm_ = gain_kpa_per_nm;
    torque_at_base_nm_ = torque_nm_;
    from_torque_ = true;
  }
  void set_fault(FaultStatus f) { fault_ = f; }

  const TactileLayout& tactile_layout() const override { return layout_; }
  MotorCounts positions() override { return positions_; }
  const TactileFrame& tactile() override {
    for (int f = 1; f <= kFingerCount; ++f) {
      const double p = pressure_kpa(f);
      // The maximum sits on the last tactel of the finger's last pad; the other tactels carry
      // less, so the test also exercises the per-finger maximum.
      const auto ranges = layout_.finger_ranges(f);
      for (const TactelRange& r : ranges) {
        for (std::size_t i = r.begin; i < r.end; ++i) frame_.pressures_kpa[i] = 0.25 * p;
      }
      if (!ranges.empty()) frame_.pressures_kpa[ranges.back().end - 1] = p;
    }
    ++frame_.seq;
    return frame_;
  }
  void command_positions(const MotorCounts& target) override {
    if (command_count_ < history_.size()) history_[command_count_] = target;
    ++command_count_;
    positions_ = target;  // an ideal position controller
  }
  void set_torque_limit(int finger, double torque_nm) override {
    torque_nm_[static_cast<std::size_t>(finger - 1)] = torque_nm;
  }
  double torque_limit(int finger) const override {
    return torque_nm_[static_cast<std::size_t>(finger - 1)];
  }
  FaultStatus fault() const override { return fault_; }
  void make_safe() override { ++make_safe_count_; }

  double pressure_kpa(int finger) const {
    const auto f = static_cast<std::size_t>(finger - 1);
    if (!from_torque_) return pressures_kpa_[f];
    return pressures_kpa_[f] + gain_kpa_per_nm_ * (torque_nm_[f] - torque_at_base_nm_[f]);
  }
  std::size_t command_count() const { return command_count_; }
  const MotorCounts& command(std::size_t i) const { return history_.at(i); }
  int make_safe_count() const { return make_safe_count_; }

 private:
  TactileLayout layout_;
  TactileFrame frame_;
  MotorCounts positions_{};
  FingerValues torque_nm_{0.1, 0.1, 0.1};
  FingerValues torque_at_base_nm_{};
  FingerValues pressures_kpa_{};
  double gain_kpa_per_nm_ = 0.0;
  bool from_torque_ = false;
  FaultStatus fault_{};
  std::array<MotorCounts, 64> history_{};
  std::size_t command_count_ = 0;
  int make_safe_count_ = 0;
};

class ManualClock final : public Clock {
 public:
  explicit ManualClock(double t0_s = 0.0) : now_s_(t0_s) {}
  double now_s() override { return now_s_; }
  void sleep_until(double t_s) override {
    sleeps_.push_back(t_s);
    if (t_s > now_s_) now_s_ = t_s;
  }
  const std::vector<double>& sleeps() const { return sleeps_; }

 private:
  double now_s_;
  std::vector<double> sleeps_;
};

class RecordingSink final : public EventSink {
 public:
  void on_event(const Event& e) noexcept override { events.push_back(e); }
  void clear() { events.clear(); }
  std::vector<Event> events;
};

// The thresholds most core tests share: every finger readjusts below 20 kPa, stops below 10 kPa
// once increments are spent and on a jump of more than 15 kPa; 3 increments of 0.02 N*m per
// planner step; contact from 1 kPa.
inline fingerbench::core::Thresholds band_thresholds() {
  fingerbench::core::Thresholds t;
  for (fingerbench::core::FingerThresholds& f : t.finger) f = {20.0, 10.0, 15.0};
  t.max_readjustments = 3;
  t.torque_increment_nm = 0.02;
  t.contact_floor_kpa = 1.0;
  return t;
}
// n distinct waypoints (F1 1000, 2000, ... counts; F2/F3 one and two more; spread 500).
inline std::vector<MotorCounts> trajectory(std::size_t n) {
  std::vector<MotorCounts> out;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::int32_t>(1000 * (i + 1));
    out.push_back({c, c + 1, c + 2, 500});
  }
  return out;
}

}  // namespace fingerbench::core::testing
