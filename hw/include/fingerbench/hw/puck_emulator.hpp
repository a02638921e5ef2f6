#pragma once
// The four pucks of a BH8-280 (and their tactile pads) as a CanResponder: property GET/SET per
// firmware table, STAT wake-up, HI taking a few MODE polls, PID position mode, group-3 position
// replies and FULL tactile frames. The hand itself is an EmulatedHandModel: a scripted fake in
// unit tests, the simulated Bullet hand in `fingerbench hand-emu`. Attach the emulator to a
// LoopbackBus, or pump it over SocketCAN with serve_once(). Faults can be injected per puck.
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "fingerbench/core/types.hpp"
#include "fingerbench/hw/property_table.hpp"
#include "fingerbench/hw/responder.hpp"
#include "fingerbench/hw/socketcan_bus.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"

namespace fingerbench::hw {

// What the emulated pucks read from and write to the (simulated) hand. Motor index 0..3.
class EmulatedHandModel {
 public:
  virtual ~EmulatedHandModel() = default;
  virtual std::int32_t position_counts(int motor) = 0;
  // Secondary (worm-shaft) encoder; default: primary * 50/125 (no breakaway).
  virtual std::int32_t joint_counts(int motor) { return position_counts(motor) * 2 / 5; }
  // The pad read through puck `motor` (palm on the spread puck), 24 cells in kPa.
  virtual void pad_pressures_kpa(int motor, std::span<double, kCellsPerPad> out) = 0;
  virtual void command_position(int motor, std::int32_t counts) = 0;
  virtual void set_torque_limit_mt(int motor, std::int32_t mt) = 0;
  virtual void set_mode(int motor, int mode) = 0;
  // CMD HI: home the motor (the emulator reports it busy for a few MODE polls).
  virtual void home(int motor) = 0;
};

// The simplest hand: every motor is at its last target at once, pads show fixed pressures. For
// smoke runs and bus timing without a simulator (`fingerbench hw ... --emulate`).
class StaticHandModel final : public EmulatedHandModel {
 public:
  std::array<std::int32_t, 4> counts{};
  std::array<std::array<double, kCellsPerPad>, 4> kpa{};
  std::int32_t position_counts(int motor) override {
    return counts[static_cast<std::size_t>(motor)];
  }
  void pad_pressures_kpa(int motor, std::span<double, kCellsPerPad> out) override {
    const auto& pad = kpa[static_cast<std::size_t>(motor)];
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = pad[k];
  }
  void command_position(int motor, std::int32_t c) override {
    counts[static_cast<std::size_t>(motor)] = c;
  }
  void set_torque_limit_mt(int, std::int32_t) override {}
  void set_mode(int, int) override {}
  void home(int motor) override { counts[static_cast<std::size_t>(motor)] = 0; }
};

// Injected faults, per puck in Motor order. Every field can be combined with the others; faults
// can be switched on mid-run with PuckEmulator::schedule_faults().
struct PuckFaults {
  std::array<bool, 4> silent{};                 // answers nothing at all
  std::array<bool, 4> drop_positions{};         // no group-3 replies (still answers the rest)
  std::array<bool, 4> drop_tactile{};           // no FULL frames
  std::array<bool, 4> corrupt_tactile{};        // FULL frames with sequence number 7
  std::array<bool, 4> position_out_of_range{};  // replies 2^21 - 1 counts
  // Drops one reply frame in N (every kind, counted per puck; N = 1 drops all); 0 = none.
  std::array<int, 4> drop_every{};
  // Every reply frame of the puck is held back this long (0 = none). Held frames leave at the
  // next frame the emulator hears or at its next serve()/pump() after they fall due, so on a
  // LoopbackBus a delay beyond the host's read window arrives as a late frame of a later cycle.
  std::array<std::chrono::microseconds, 4> reply_delay{};
  // The next N position replies are sent with 5 data bytes (a frame no puck sends: decoders must
  // reject it); -1 = all of them, 0 = none. Counts down as frames go out.
  std::array<int, 4> corrupt_positions{};
  // The bus goes off when these faults become active (through the bus-off hook, see
  // PuckEmulator::set_bus_off_hook); the pucks then fall silent.
  bool bus_off = false;
};

struct PuckEmulatorConfig {
  int vers = 175;
  int role = role::kBHand | role::kTactile;
  std::int32_t cts = 4096;
  std::int32_t ipnm = 20000;
  int hi_busy_polls = 2;          // MODE reads that still see the HI running
  bool secondary_encoder = true;  // 6-byte position replies
  bool start_awake = false;       // STAT = 2 at power-up (newer firmware wakes by itself)
};

class PuckEmulator final : public CanResponder {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PuckEmulator(EmulatedHandModel& model, const PuckEmulatorConfig& config = {});

  void on_frame(const CanFrame& frame, FrameSink& out) override;

  // The faults in force now (editable between frames).
  PuckFaults& faults() { return faults_; }
  // `faults` replace the present ones once `after_frames` host frames have been handled (counted
  // by frames_handled()); a fault mid-task without touching the emulator from the test's loop.
  void schedule_faults(std::uint64_t after_frames, const PuckFaults& faults);
  // How the emulator takes the bus down when PuckFaults::bus_off becomes active: on a LoopbackBus
  // set its state to BusOff, on SocketCAN send an error frame (send_bus_off_error_frame).
  void set_bus_off_hook(std::function<void()> hook) { bus_off_hook_ = std::move(hook); }

  // Emits the held-back (delayed) frames that are due.
  void pump(FrameSink& out);
  // One step of serving a bus that is not a LoopbackBus (SocketCAN, vcan, a socketpair): waits
  // at most `timeout` (less when a held frame falls due earlier) for a frame, answers it on
  // `bus`, then sends the due held frames. Returns the receive status.
  RecvStatus serve(CanBus& bus, std::chrono::microseconds timeout);

  // The value a puck holds for a property (what the host last set, or the default).
  std::int32_t property(core::Motor m, Prop p) const;
  std::uint64_t frames_handled() const { return handled_; }
  // Reply frames withheld by drop faults, and sent late by delay faults.
  std::uint64_t frames_dropped() const { return dropped_; }
  std::uint64_t frames_delayed() const { return delayed_; }
  std::size_t frames_held() const { return held_.size(); }

 private:
  struct Puck {
    std::array<std::int32_t, 128> values{};
    int hi_polls_left = 0;
    std::uint64_t replies = 0;  // reply frames produced (for drop_every)
  };
  struct HeldFrame {
    Clock::time_point due;
    CanFrame frame;
  };
  void handle_get(int motor, int prop_id, FrameSink& out);
  void handle_set(int motor, int prop_id, std::int32_t value, FrameSink& out);
  void send_tactile(int motor, FrameSink& out);
  // Every reply leaves through here: drop and delay faults apply.
  void reply(int motor, const CanFrame& frame, FrameSink& out);
  bool accepts(int motor, const CanFrame& frame) const;
  void apply_scheduled();

  EmulatedHandModel& model_;
  PuckEmulatorConfig config_;
  PropertyTable table_;
  PuckFaults faults_{};
  std::vector<std::pair<std::uint64_t, PuckFaults>> scheduled_;  // ascending frame counts
  std::function<void()> bus_off_hook_;
  bool bus_off_sent_ = false;
  std::deque<HeldFrame> held_;  // due times ascending per puck; pump() scans all
  std::array<Puck, 4> pucks_{};
  std::uint64_t handled_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t delayed_ = 0;
};

// Writes one SocketCAN error frame reporting bus-off (CAN_ERR_FLAG | CAN_ERR_BUSOFF) on `bus`'s
// descriptor, as a CAN controller's driver would: the host's SocketCanBus then reports BusOff.
// Works over a socketpair and, where the kernel lets raw sockets send error frames, on vcan.
// Returns false when the write failed.
bool send_bus_off_error_frame(SocketCanBus& bus);

}  // namespace fingerbench::hw
