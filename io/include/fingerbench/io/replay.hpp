#pragma once
// Replaying a recorded tactile log through a policy: the decisions a live run would have taken on
// the same pressures. There is no hand, so LogHand serves the log's frames one per tick and only
// records what it is told (position targets, torque limits).
#include <cstddef>
#include <span>
#include <vector>

#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/policy.hpp"
#include "fingerbench/core/task_loop.hpp"
#include "fingerbench/io/tactile_log.hpp"

namespace fingerbench::io {

// A core::Hand that plays back a log. positions() are the last commanded targets (the log has no
// positions: the hand is taken to reach them at once); the torque limits start at the given values
// and move as commanded. The log must outlive the hand.
class LogHand final : public core::Hand {
 public:
  explicit LogHand(const TactileLog& log, const core::FingerValues& initial_torque_nm = {});

  std::size_t frame_count() const { return log_.frames.size(); }
  // Serves frame i from now on (copied in place: the reference from tactile() stays valid).
  void select_frame(std::size_t i);
  const std::vector<core::MotorCounts>& commanded_positions() const { return commanded_; }
  bool made_safe() const { return made_safe_; }

  const core::TactileLayout& tactile_layout() const override { return log_.layout; }
  core::MotorCounts positions() override { return positions_; }
  const core::TactileFrame& tactile() override { return frame_; }
  void command_positions(const core::MotorCounts& target) override;
  void set_torque_limit(int finger, double torque_nm) override;
  double torque_limit(int finger) const override;
  core::FaultStatus fault() const override { return {}; }
  void make_safe() override { made_safe_ = true; }

 private:
  const TactileLog& log_;
  core::TactileFrame frame_;
  core::MotorCounts positions_{};
  core::FingerValues torque_nm_{};
  std::vector<core::MotorCounts> commanded_;
  bool made_safe_ = false;
};

struct ReplayOptions {
  core::TaskConfig task{};
  core::FingerValues initial_torque_nm{};
};

struct ReplayResult {
  core::TaskOutcome outcome;  // end == Running when the log ran out first
  std::size_t frames_used = 0;
  bool log_ended() const { return outcome.end == core::TaskEnd::Running; }
};

// The first frame is the initial grasp (the policy is reset on it) and the first tick's frame;
// every further tick gets the next frame, at the frame's recorded time. Events go to `events`.
ReplayResult replay_log(const TactileLog& log, core::Policy& policy,
                        std::span<const core::MotorCounts> trajectory, core::EventSink& events,
                        const ReplayOptions& options = {});

}  // namespace fingerbench::io
