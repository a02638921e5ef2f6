#include "fingerbench/core/paper_policy.hpp"

#include <cmath>

namespace fingerbench::core {

PaperPolicy::PaperPolicy(const Thresholds& thresholds, const PaperOptions& options)
    : thresholds_(thresholds), options_(options) {
  validate(thresholds_);
}

std::string_view PaperPolicy::name() const noexcept {
  if (!options_.change_stop && !options_.safety_stop) return "paper-no-stops";
  if (!options_.change_stop) return "paper-no-change";
  if (!options_.safety_stop) return "paper-no-safety";
  return "paper";
}

void PaperPolicy::reset(const Observation& initial) {
  phase_ = Phase::Start;
  finger_ = 0;
  increments_ = {};
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    previous_kpa_[f] = initial.finger_max_kpa[f];
    has_previous_[f] = initial.finger_max_kpa[f] >= thresholds_.contact_floor_kpa;
  }
}

void PaperPolicy::retune(const Thresholds& thresholds, const Observation& now) {
  thresholds_ = thresholds;
  reset(now);
  // Resume checking (not advancing): the interrupted planner step is verified again.
  phase_ = Phase::Checking;
}

Command PaperPolicy::tick(const Observation& obs, EventSink& events) {
  Command cmd;
  if (phase_ == Phase::Done) return cmd;
  if (phase_ == Phase::Checking) {
    // Check fingers in order; a torque increment consumes the frame (the pressure it produces is
    // only visible in the next frame), everything else moves on within this frame.
    for (; finger_ < kFingerCount; ++finger_) {
      const auto f = static_cast<std::size_t>(finger_);
      const int finger_no = finger_ + 1;
      const FingerThresholds& th = thresholds_.finger[f];
      const double p = obs.finger_max_kpa[f];

      // Change first: a contact that vanishes suddenly is a pressure change, not "no contact".
      if (has_previous_[f]) {
        const double change = p - previous_kpa_[f];
        if (options_.change_stop && std::abs(change) > th.change_kpa) {
          events.on_event(make_event(obs, finger_no, Action::Stop, Reason::PressureChange, change));
          phase_ = Phase::Done;
          cmd.verdict = Verdict::PressureChange;
          cmd.stop_finger = finger_no;
          return cmd;
        }
      }
      if (p < thresholds_.contact_floor_kpa) {
        events.on_event(make_event(obs, finger_no, Action::Skip, Reason::NotInContact, p));
        has_previous_[f] = false;
        increments_[f] = 0;
        continue;
      }
      previous_kpa_[f] = p;
      has_previous_[f] = true;

      if (p >= th.readjust_kpa) {
        events.on_event(make_event(obs, finger_no, Action::Accept, Reason::AboveReadjust, p));
        increments_[f] = 0;
        continue;
      }
      if (increments_[f] < thresholds_.max_readjustments) {
        ++increments_[f];
        cmd.torque_delta_nm[f] = thresholds_.torque_increment_nm;
        events.on_event(make_event(obs, finger_no, Action::Readjust, Reason::BelowReadjust,
                                   obs.torque_limit_nm[f] + thresholds_.torque_increment_nm));
        return cmd;  // same finger again on the next frame
      }
      // Increments spent and still below the readjustment threshold.
      if (p < th.safety_kpa) {
        if (options_.safety_stop) {
          events.on_event(make_event(obs, finger_no, Action::Stop, Reason::WeakContact, p));
          phase_ = Phase::Done;
          cmd.verdict = Verdict::WeakContact;
          cmd.stop_finger = finger_no;
          return cmd;
        }
        events.on_event(make_event(obs, finger_no, Action::Accept, Reason::WeakContact, p));
      } else {
        events.on_event(make_event(obs, finger_no, Action::Accept, Reason::MaxReadjustmentsSafe,
                                   static_cast<double>(increments_[f])));
      }
      increments_[f] = 0;
    }
  }
  // Start, or every contacting finger verified: control returns to the planner.
  if (obs.waypoints_done < obs.waypoint_count) {
    events.on_event(make_event(obs, 0, Action::Advance, Reason::PlannerStep,
                               static_cast<double>(obs.waypoints_done + 1)));
    cmd.advance = true;
    phase_ = Phase::Checking;
    finger_ = 0;
    return cmd;
  }
  events.on_event(make_event(obs, 0, Action::Complete, Reason::LastWaypoint, 0.0));
  phase_ = Phase::Done;
  cmd.verdict = Verdict::Completed;
  return cmd;
}

Command OpenLoopPolicy::tick(const Observation& obs, EventSink& events) {
  Command cmd;
  if (obs.waypoints_done < obs.waypoint_count) {
    events.on_event(make_event(obs, 0, Action::Advance, Reason::PlannerStep,
                               static_cast<double>(obs.waypoints_done + 1)));
    cmd.advance = true;
  } else {
    events.on_event(make_event(obs, 0, Action::Complete, Reason::LastWaypoint, 0.0));
    cmd.verdict = Verdict::Completed;
  }
  return cmd;
}

}  // namespace fingerbench::core
