#pragma once
// The emulated hand of the puck emulator as the simulator's Bullet hand (sim::Scene + sim::SimHand)
// holding its object: GET P answers the multibody's motor counts, FULL tactile frames carry the
// SimHand's BH8-280 pads, SET P becomes SimHand::command_positions and SET MT the proximal torque
// limit (N*m = MT * 125 / IPNM, the inverse of BarrettHand::torque_to_mt).
//
// Time: in lock-step mode (no time source) the caller steps the physics (sim::SimClock) and the
// model only reads and commands; deterministic. In bus-time mode the server calls advance() after
// every frame it handled (and when the bus is quiet), which steps the physics towards
// time_source() (simulated seconds) in bounded chunks; answers come at once from the state reached
// so far, so a host on a real bus sees a hand that moves in (emulated) real time and never waits
// on the physics.
//
// The emulated hand starts in the grasp the trial formed (closed and lifted): CMD HI is
// acknowledged but does not move it (homing would drop the object), and entering PID keeps the
// present targets (a real worm drive keeps the squeeze of a formed grasp; the sim's PD drive
// would release it if the target became the measured position).
#include <array>
#include <cstdint>
#include <functional>

#include "fingerbench/hw/puck_emulator.hpp"

namespace fingerbench::sim {
class Scene;
class SimHand;
}  // namespace fingerbench::sim

namespace fingerbench::emu {

struct SimHandModelConfig {
  std::int32_t ipnm = 20000;  // must equal the emulated pucks' IPNM (PuckEmulatorConfig::ipnm)
  // Bus-time mode: physics steps per advance() at most, so that a slow machine (a qemu guest)
  // keeps answering within the host's timeouts; the emulated hand then lags behind the bus.
  int max_steps_per_advance = 1;
};

class SimHandModel final : public hw::EmulatedHandModel {
 public:
  // `scene` and `hand` must outlive the model. Throws std::invalid_argument unless the hand's
  // tactile layout has the BH8-280's four 24-cell pads (pad i read through puck i) or ipnm <= 0.
  SimHandModel(sim::Scene& scene, sim::SimHand& hand, const SimHandModelConfig& config = {});

  // Bus-time mode: before answering, step the physics to time_source() (no step backwards).
  // An empty function returns to lock-step mode.
  void set_time_source(std::function<double()> time_source);
  // Steps the physics towards the time source (at most max_steps_per_advance steps; bus-time
  // mode only, a no-op in lock-step mode).
  void advance();
  // How far the physics is behind the time source after the last advance(), s.
  double lag_s() const { return lag_s_; }
  // Bus-time mode: how long until the next physics step falls due, s (<= 0: it is due now, the
  // physics is behind); a server waits on the bus at most this long. Lock-step mode: +infinity.
  double step_due_in_s() const;

  std::int32_t position_counts(int motor) override;
  void pad_pressures_kpa(int motor, std::span<double, hw::kCellsPerPad> out) override;
  void command_position(int motor, std::int32_t counts) override;
  void set_torque_limit_mt(int motor, std::int32_t mt) override;
  void set_mode(int motor, int mode) override;
  void home(int motor) override;

  // What the host did, for tests and the hand-emu status line.
  const core::MotorCounts& targets() const { return targets_; }
  int mode(int motor) const { return modes_.at(static_cast<std::size_t>(motor)); }
  int homes() const { return homes_; }
  double mt_to_nm(std::int32_t mt) const;

 private:
  static void check_motor(int motor);

  sim::Scene& scene_;
  sim::SimHand& hand_;
  SimHandModelConfig config_;
  std::function<double()> time_source_;
  core::MotorCounts targets_{};
  std::array<int, 4> modes_{};
  std::array<bool, 4> idled_{};  // set to IDLE by the host after another mode
  int homes_ = 0;
  double lag_s_ = 0.0;
};

}  // namespace fingerbench::emu
