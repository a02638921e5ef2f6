#pragma once
// The four pucks of a BH8-280 (and their tactile pads) as a CanResponder: property GET/SET per
// firmware table, STAT wake-up, HI taking a few MODE polls, PID position mode, group-3 position
// replies and FULL tactile frames. The hand itself is an EmulatedHandModel: a scripted fake in
// unit tests, the simulated Bullet hand in `fingerbench hand-emu`. Attach the emulator to a
// LoopbackBus, or pump it over SocketCAN with serve_once(). Faults can be injected per puck.
#include <array>
#include <cstdint>
#include <span>

#include "fingerbench/core/types.hpp"
#include "fingerbench/hw/property_table.hpp"
#include "fingerbench/hw/responder.hpp"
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

// Per puck, Motor order.
struct PuckFaults {
  std::array<bool, 4> silent{};                 // answers nothing at all
  std::array<bool, 4> drop_positions{};         // no group-3 replies (still answers the rest)
  std::array<bool, 4> drop_tactile{};           // no FULL frames
  std::array<bool, 4> corrupt_tactile{};        // FULL frames with sequence number 7
  std::array<bool, 4> position_out_of_range{};  // replies 2^21 - 1 counts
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
  explicit PuckEmulator(EmulatedHandModel& model, const PuckEmulatorConfig& config = {});

  void on_frame(const CanFrame& frame, FrameSink& out) override;

  PuckFaults& faults() { return faults_; }
  // The value a puck holds for a property (what the host last set, or the default).
  std::int32_t property(core::Motor m, Prop p) const;
  std::uint64_t frames_handled() const { return handled_; }

 private:
  struct Puck {
    std::array<std::int32_t, 128> values{};
    int hi_polls_left = 0;
  };
  void handle_get(int motor, int prop_id, FrameSink& out);
  void handle_set(int motor, int prop_id, std::int32_t value, FrameSink& out);
  void send_tactile(int motor, FrameSink& out);
  bool accepts(int motor, const CanFrame& frame) const;

  EmulatedHandModel& model_;
  PuckEmulatorConfig config_;
  PropertyTable table_;
  PuckFaults faults_{};
  std::array<Puck, 4> pucks_{};
  std::uint64_t handled_ = 0;
};

}  // namespace fingerbench::hw
