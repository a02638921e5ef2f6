#include "fingerbench/io/replay.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fingerbench::io {
namespace {

std::size_t finger_index(int finger) {
  if (finger < 1 || finger > core::kFingerCount)
    throw std::out_of_range("LogHand: finger " + std::to_string(finger) + " is not 1..3");
  return static_cast<std::size_t>(finger - 1);
}

}  // namespace

LogHand::LogHand(const TactileLog& log, const core::FingerValues& initial_torque_nm)
    : log_(log), frame_(log.layout.tactel_count()), torque_nm_(initial_torque_nm) {
  if (!log_.frames.empty()) select_frame(0);
}

void LogHand::select_frame(std::size_t i) {
  const core::TactileFrame& src = log_.frames.at(i);
  frame_.time_s = src.time_s;
  frame_.seq = src.seq;
  std::copy(src.pressures_kpa.begin(), src.pressures_kpa.end(), frame_.pressures_kpa.begin());
}

void LogHand::command_positions(const core::MotorCounts& target) {
  positions_ = target;
  commanded_.push_back(target);
}

void LogHand::set_torque_limit(int finger, double torque_nm) {
  torque_nm_[finger_index(finger)] = torque_nm;
}

double LogHand::torque_limit(int finger) const { return torque_nm_[finger_index(finger)]; }

ReplayResult replay_log(const TactileLog& log, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const ReplayOptions& options) {
  if (log.frames.empty()) throw std::invalid_argument("replay: the tactile log has no frames");
  LogHand hand(log, options.initial_torque_nm);
  core::TaskLoop loop(hand, policy, trajectory, events, options.task);
  loop.start(log.frames.front().time_s);
  ReplayResult result;
  for (std::size_t i = 0; i < log.frames.size(); ++i) {
    hand.select_frame(i);
    result.frames_used = i + 1;
    if (!loop.tick(log.frames[i].time_s)) break;
  }
  result.outcome = loop.outcome();
  return result;
}

}  // namespace fingerbench::io
