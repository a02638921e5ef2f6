#pragma once
// The BH8-280 over a CanBus, as a core::Hand. Start-up (start()) wakes the four pucks, reads their
// firmware and constants, homes the hand (HI) and puts it in position mode; every wait there is
// bounded. In the loop the hand is split into the loop's phases so that nothing the policy calls
// touches the bus:
//   read_cycle(now)  - request positions (GET P to group 5) and tactile (GET TACT to group 5),
//                      collect the replies until all arrived or read_timeout passed, feed the
//                      watchdog;
//   core calls       - positions(), tactile(), command_positions(), set_torque_limit(): cached
//                      values and queued commands only;
//   command_cycle()  - send the queued position (SET P) and torque-limit (SET MT) frames.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/hw/bus_load.hpp"
#include "fingerbench/hw/can_bus.hpp"
#include "fingerbench/hw/motion_limits.hpp"
#include "fingerbench/hw/property_table.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"
#include "fingerbench/hw/watchdog.hpp"

namespace fingerbench::hw {

// Either way make_safe() lowers MT on every puck (spread included) to safe_torque_nm.
enum class SafeAction : std::uint8_t {
  HoldPosition,  // PID on the last measured position at the safe torque
  Idle,          // MODE = IDLE on every puck (the fingers' worm drives are not backdrivable),
                 // then the safe MT, so that a later PID drives no harder
};

struct BarrettHandConfig {
  // Start-up (all bounded).
  bool wake = true;
  std::chrono::milliseconds wake_gap{10};       // between STAT = 2 to successive pucks (libbarrett)
  std::chrono::milliseconds wake_settle{1000};  // before polling STAT
  std::chrono::microseconds property_timeout{50000};
  int property_attempts = 3;
  bool initialise = true;  // HI (homes the hand: it moves!)
  std::chrono::milliseconds hi_poll{100};
  std::chrono::milliseconds hi_timeout{10000};  // per HI stage (fingers, then spread)
  bool require_tactile = true;                  // refuse to start without all four pads
  // Loop. The read window bounds read_cycle's wait for the cycle's replies. 5 ms: a BH8-280
  // answers the group GETs of a cycle (30 frames, ~3.1 ms of bus time at 1 Mbit/s) well within
  // it, and it leaves 28 ms of a 33 ms (30 Hz) period for the policy and the commands. Slow
  // emulators (the simulator-driven emulator in a qemu tcg guest) need longer: `--read-window`.
  std::chrono::microseconds read_timeout{5000};
  // Late replies (of an earlier window) drained at the start of a cycle, at most; more in one
  // cycle means something floods the bus; the rest is read in the window like any reply.
  int max_late_frames_per_cycle = 256;
  // Torque (N*m at the proximal joint; MT = tau * IPNM / 125). Every SET MT, on all four pucks,
  // is capped at max_mt puck units: the pucks' rated (default) MT, 2200 (fact sheet 2.8).
  std::int32_t max_mt = 2200;
  // Motion: the pucks' maximum close and open velocities (MCV, MOV), counts/ms; they bound the
  // step of the position target per cycle (motion_limits.hpp) once set_step_limits() is called.
  int close_velocity = 200;
  int open_velocity = 200;
  double initial_torque_nm = 0.35;
  double torque_ceiling_nm = 2.5;  // a request above it is a TorqueOverLimit fault
  double safe_torque_nm = 0.2;
  SafeAction safe_action = SafeAction::HoldPosition;
  // Plausible measured counts (outside: ValueOutOfRange) and the commandable range (clamped).
  core::MotorCounts min_counts{-5000, -5000, -5000, -2000};
  core::MotorCounts max_counts{215000, 215000, 215000, 40000};
  core::MotorCounts command_min{0, 0, 0, 0};
  core::MotorCounts command_max{199000, 199000, 199000, 35840};
  WatchdogConfig watchdog{};
};

// What start() learnt about a puck.
struct PuckInfo {
  int vers = -1;
  int role = 0;
  std::int32_t cts = 4096;
  std::int32_t ipnm = 20000;
  bool has_tactile = false;
  bool pad_read = false;  // the loop reads its pad
};

// Counters since start().
struct HandCounters {
  std::uint64_t cycles = 0;
  std::uint64_t decode_errors = 0;
  std::uint64_t late_frames = 0;  // replies that arrived after their cycle's read window
  std::uint64_t send_failures = 0;
  std::uint64_t tactile_frames = 0;  // complete hand frames published
};

class HandStartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// start() gave up because the stop flag (set_stop_flag, e.g. Ctrl-C) was raised.
class StartupInterrupted : public HandStartupError {
 public:
  using HandStartupError::HandStartupError;
};

class BarrettHand final : public core::Hand {
 public:
  BarrettHand(CanBus& bus, const BarrettHandConfig& config = {});

  // Bounded start-up; throws HandStartupError naming the puck and step that failed, and
  // StartupInterrupted within ~20 ms once the stop flag is raised.
  void start();
  // A flag (StopSignalGuard::flag(), owned by the caller, may be null) that start() polls
  // during its waits.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }
  void read_cycle(double now_s);
  void command_cycle();

  const PuckInfo& puck(core::Motor m) const { return pucks_[static_cast<std::size_t>(m)]; }
  const HandCounters& counters() const { return counters_; }
  const CycleTraffic& last_cycle_traffic() const { return traffic_; }
  const BarrettHandConfig& config() const { return config_; }
  // The last decode error, for messages ("583#81: wrong DLC: ..."); empty when none.
  const std::string& last_decode_error() const { return last_decode_error_; }
  // From now on every cycle's SET P moves each target at most this far from the last one sent
  // (the first from the position measured at start-up); the queued target is kept, so a far
  // target is approached over several cycles.
  void set_step_limits(const StepLimits& limits) { step_limits_ = limits; }
  // The last position targets sent (the measured positions until the first SET P).
  const core::MotorCounts& sent_targets() const { return sent_p_; }
  // Writes a host mark into the bus's log when it takes marks (host_marks.hpp).
  bool takes_marks() const { return bus_.takes_marks(); }
  void annotate(std::string_view mark) { bus_.annotate(mark); }
  // Puck MT units for a finger torque (capped at max_mt and 8191, no ceiling check).
  std::int32_t torque_to_mt(int finger, double torque_nm) const;
  // The same for any motor (the spread's torque with its own IPNM).
  std::int32_t motor_torque_to_mt(core::Motor m, double torque_nm) const;

  // core::Hand
  const core::TactileLayout& tactile_layout() const override { return layout_; }
  core::MotorCounts positions() override { return positions_; }
  const core::TactileFrame& tactile() override { return frame_; }
  void command_positions(const core::MotorCounts& target) override;
  void set_torque_limit(int finger, double torque_nm) override;
  double torque_limit(int finger) const override;
  core::FaultStatus fault() const override { return watchdog_.fault(); }
  void make_safe() override;

 private:
  // Start-up steps (barrett_hand_startup.cpp).
  void wake_pucks();
  void identify_pucks();
  void home_hand();
  void enter_position_mode();
  void configure_tactile();
  std::int32_t get_property(std::uint8_t puck, int prop_id, const char* what);
  void set_property(core::Motor m, Prop p, std::int32_t value);
  void wait_until_done(std::span<const core::Motor> motors, const char* stage);
  void drain(std::chrono::microseconds quiet);
  // Sleeps `d` in slices, throwing StartupInterrupted as soon as the stop flag is raised.
  void pause(std::chrono::microseconds d, const char* step);
  void check_stop(const char* step) const;

  // Loop steps.
  void send_frame(const CanFrame& f);
  void handle(const CanFrame& f, CycleObservation& obs);
  void publish_tactile(double now_s);

  CanBus& bus_;
  BarrettHandConfig config_;
  core::TactileLayout layout_;
  std::array<PropertyTable, core::kMotorCount> tables_;  // per puck, by its VERS
  Watchdog watchdog_;
  std::array<PuckInfo, core::kMotorCount> pucks_{};
  core::MotorCounts positions_{};
  core::TactileFrame frame_;
  std::array<FullPadAssembler, core::kMotorCount> pads_{};
  core::FingerValues torque_nm_{};
  std::array<std::optional<std::int32_t>, core::kMotorCount> pending_p_{};
  core::MotorCounts sent_p_{};
  std::optional<StepLimits> step_limits_;
  core::MotorCounts last_target_{};  // the trajectory's last target, before squeeze offsets
  bool has_target_ = false;
  std::array<std::optional<std::int32_t>, core::kFingerCount> pending_mt_{};
  HandCounters counters_{};
  CycleTraffic traffic_{};
  std::string last_decode_error_;
  std::array<int, core::kMotorCount> hold_{};  // HOLD per puck (PID after a move = done)
  bool started_ = false;
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace fingerbench::hw
