#include "fingerbench/emu/bus_time_hand_model.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

namespace fingerbench::emu {
namespace {

// The longest sleep of the physics thread while it is ahead of the bus time.
constexpr std::chrono::microseconds kMaxSleep{5000};

}  // namespace

BusTimeHandModel::BusTimeHandModel(SimHandModel& model, std::function<void()> after_step)
    : model_(model), after_step_(std::move(after_step)) {
  if (!(model.step_due_in_s() < std::numeric_limits<double>::infinity()))
    throw std::invalid_argument("BusTimeHandModel: the SimHandModel needs a time source");
  publish();
  thread_ = std::thread([this] { run(); });
}

BusTimeHandModel::~BusTimeHandModel() { stop(); }

void BusTimeHandModel::stop() {
  {
    const std::lock_guard lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::size_t BusTimeHandModel::index(int motor) {
  if (motor < 0 || motor > 3)
    throw std::invalid_argument("BusTimeHandModel: motor " + std::to_string(motor) +
                                " is not 0..3");
  return static_cast<std::size_t>(motor);
}

void BusTimeHandModel::publish() {
  Snapshot s;
  for (int m = 0; m < 4; ++m) {
    const std::size_t i = index(m);
    s.counts[i] = model_.position_counts(m);
    s.joint_counts[i] = model_.joint_counts(m);
    model_.pad_pressures_kpa(m, s.pads[i]);
  }
  const std::lock_guard lock(mutex_);
  snapshot_ = s;
}

void BusTimeHandModel::run() {
  // Best effort: a thread's nice value is per thread on Linux (setpriority on its tid).
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 10);
  std::vector<Command> commands;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      const double due_s = model_.step_due_in_s();
      if (!stop_requested_ && pending_.empty() && due_s > 0.0) {
        const auto sleep = std::min(
            kMaxSleep, std::chrono::microseconds(static_cast<std::int64_t>(due_s * 1e6) + 1));
        wake_.wait_for(lock, sleep);
      }
      if (stop_requested_) return;
      commands.swap(pending_);
    }
    for (const Command& c : commands) {
      switch (c.kind) {
        case Kind::Position:
          model_.command_position(c.motor, c.value);
          break;
        case Kind::TorqueMt:
          model_.set_torque_limit_mt(c.motor, c.value);
          break;
        case Kind::Mode:
          model_.set_mode(c.motor, c.value);
          break;
        case Kind::Home:
          model_.home(c.motor);
          break;
      }
    }
    commands.clear();
    if (model_.step_due_in_s() > 0.0) continue;
    model_.advance();
    steps_.fetch_add(1);
    if (after_step_) after_step_();
    publish();
  }
}

void BusTimeHandModel::queue(Command c) {
  index(c.motor);
  {
    const std::lock_guard lock(mutex_);
    pending_.push_back(c);
  }
  wake_.notify_all();
}

std::int32_t BusTimeHandModel::position_counts(int motor) {
  const std::lock_guard lock(mutex_);
  return snapshot_.counts[index(motor)];
}

std::int32_t BusTimeHandModel::joint_counts(int motor) {
  const std::lock_guard lock(mutex_);
  return snapshot_.joint_counts[index(motor)];
}

void BusTimeHandModel::pad_pressures_kpa(int motor, std::span<double, hw::kCellsPerPad> out) {
  const std::lock_guard lock(mutex_);
  const auto& pad = snapshot_.pads[index(motor)];
  std::copy(pad.begin(), pad.end(), out.begin());
}

void BusTimeHandModel::command_position(int motor, std::int32_t counts) {
  queue({Kind::Position, motor, counts});
}
void BusTimeHandModel::set_torque_limit_mt(int motor, std::int32_t mt) {
  queue({Kind::TorqueMt, motor, mt});
}
void BusTimeHandModel::set_mode(int motor, int mode) { queue({Kind::Mode, motor, mode}); }
void BusTimeHandModel::home(int motor) { queue({Kind::Home, motor, 0}); }

}  // namespace fingerbench::emu
