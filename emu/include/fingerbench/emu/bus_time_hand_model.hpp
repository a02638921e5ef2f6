#pragma once
// The simulated hand of `fingerbench hand-emu` with its physics on a thread of its own, so that
// the pucks answer at once from the last finished step instead of after the next one: a Bullet
// step of the hand costs milliseconds in a qemu tcg guest, and a serving loop that alternated
// steps and frames answered a cycle's requests in up to a period (stale data on the host).
//
// The physics thread steps the SimHandModel towards its time source (bus-time mode), sleeping
// while it is ahead, at a lower scheduling priority (nice +10) so the serving thread and the
// host get the CPU first when both want it; after each step it publishes a snapshot (motor counts
// and the four pads) and runs the caller's after-step hook. The serving thread reads the snapshot
// and queues commands, which the physics thread applies before its next step. Every wait is
// bounded (5 ms slices), and stop() ends the thread within one step.
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "fingerbench/emu/sim_hand_model.hpp"

namespace fingerbench::emu {

class BusTimeHandModel final : public hw::EmulatedHandModel {
 public:
  // `model` must be in bus-time mode (a time source set) and outlive this object; only the
  // physics thread touches it until stop(). `after_step` runs on that thread after every step.
  explicit BusTimeHandModel(SimHandModel& model, std::function<void()> after_step = {});
  ~BusTimeHandModel() override;
  BusTimeHandModel(const BusTimeHandModel&) = delete;
  BusTimeHandModel& operator=(const BusTimeHandModel&) = delete;

  // Ends the physics thread (idempotent); the model may be used directly afterwards.
  void stop();
  // Physics steps taken so far.
  std::uint64_t steps() const { return steps_.load(); }

  std::int32_t position_counts(int motor) override;
  std::int32_t joint_counts(int motor) override;
  void pad_pressures_kpa(int motor, std::span<double, hw::kCellsPerPad> out) override;
  void command_position(int motor, std::int32_t counts) override;
  void set_torque_limit_mt(int motor, std::int32_t mt) override;
  void set_mode(int motor, int mode) override;
  void home(int motor) override;

 private:
  enum class Kind : std::uint8_t { Position, TorqueMt, Mode, Home };
  struct Command {
    Kind kind;
    int motor;
    std::int32_t value;
  };
  struct Snapshot {
    std::array<std::int32_t, 4> counts{};
    std::array<std::int32_t, 4> joint_counts{};
    std::array<std::array<double, hw::kCellsPerPad>, 4> pads{};
  };
  void run();
  void publish();
  void queue(Command c);
  static std::size_t index(int motor);

  SimHandModel& model_;
  std::function<void()> after_step_;
  std::mutex mutex_;  // guards snapshot_, pending_, stop_requested_
  std::condition_variable wake_;
  Snapshot snapshot_;
  std::vector<Command> pending_;
  bool stop_requested_ = false;
  std::atomic<std::uint64_t> steps_{0};
  std::thread thread_;
};

}  // namespace fingerbench::emu
