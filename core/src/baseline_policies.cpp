#include "fingerbench/core/baseline_policies.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fingerbench::core {
namespace {

// One waypoint per frame; Completed after the last (shared by squeeze and pi).
void advance_or_complete(const Observation& obs, EventSink& events, Command& cmd) {
  if (obs.waypoints_done < obs.waypoint_count) {
    events.on_event(make_event(obs, 0, Action::Advance, Reason::PlannerStep,
                               static_cast<double>(obs.waypoints_done + 1)));
    cmd.advance = true;
  } else {
    events.on_event(make_event(obs, 0, Action::Complete, Reason::LastWaypoint, 0.0));
    cmd.verdict = Verdict::Completed;
  }
}

}  // namespace

Command SqueezePolicy::tick(const Observation& obs, EventSink& events) {
  Command cmd;
  if (!squeezed_) {
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      cmd.torque_delta_nm[f] = params_.squeeze_torque_nm - obs.torque_limit_nm[f];
      events.on_event(make_event(obs, static_cast<int>(f) + 1, Action::Regulate, Reason::None,
                                 params_.squeeze_torque_nm));
    }
    squeezed_ = true;
  }
  advance_or_complete(obs, events, cmd);
  return cmd;
}

PiPolicy::PiPolicy(const Thresholds& thresholds, const PolicyParams& params)
    : thresholds_(thresholds), params_(params) {
  validate(thresholds_);
  if (!(params_.pi_min_torque_nm >= 0.0 && params_.pi_max_torque_nm > params_.pi_min_torque_nm))
    throw std::invalid_argument("pi: need 0 <= pi_min_torque_nm < pi_max_torque_nm");
}

void PiPolicy::reset(const Observation& initial) {
  previous_error_kpa_ = {};
  previous_time_s_ = initial.time_s;
  started_ = false;
}

Command PiPolicy::tick(const Observation& obs, EventSink& events) {
  Command cmd;
  const double dt = started_ ? std::max(obs.time_s - previous_time_s_, 0.0) : 0.0;
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    const FingerThresholds& th = thresholds_.finger[f];
    const double p = obs.finger_max_kpa[f];
    if (p < thresholds_.contact_floor_kpa) continue;  // nothing to regulate without contact
    const double target = 0.5 * (th.safety_kpa + th.readjust_kpa);
    const double error = target - p;
    // Velocity form: the torque limit is the integrator state, so no wind-up beyond its clamp.
    const double prev_error = started_ ? previous_error_kpa_[f] : error;
    double delta =
        params_.pi_kp_nm_per_kpa * (error - prev_error) + params_.pi_ki_nm_per_kpa_s * error * dt;
    const double limit = obs.torque_limit_nm[f];
    delta = std::clamp(limit + delta, params_.pi_min_torque_nm, params_.pi_max_torque_nm) - limit;
    previous_error_kpa_[f] = error;
    if (delta != 0.0) {
      cmd.torque_delta_nm[f] = delta;
      events.on_event(make_event(obs, static_cast<int>(f) + 1, Action::Regulate,
                                 Reason::PressureError, limit + delta));
    }
  }
  previous_time_s_ = obs.time_s;
  started_ = true;
  advance_or_complete(obs, events, cmd);
  return cmd;
}

RebaselinePolicy::RebaselinePolicy(const Thresholds& thresholds, const PolicyParams& params)
    : original_(thresholds), current_(thresholds), params_(params), paper_(thresholds) {
  if (params_.rebaseline_settle_frames < 0 || params_.rebaseline_max < 0)
    throw std::invalid_argument("rebaseline: settle frames and max must be >= 0");
}

void RebaselinePolicy::reset(const Observation& initial) {
  current_ = original_;
  paper_.retune(current_, initial);
  paper_.reset(initial);
  last_kpa_ = initial.finger_max_kpa;
  for (int f = 1; f <= kFingerCount; ++f)
    last_centroid_[static_cast<std::size_t>(f - 1)] = centroid(initial, f);
  settle_left_ = 0;
  rebaselines_ = 0;
}

double RebaselinePolicy::centroid(const Observation& obs, int finger) {
  if (obs.frame == nullptr || obs.layout == nullptr) return -1.0;
  double sum = 0.0;
  double weighted = 0.0;
  double index = 0.0;
  for (const TactelRange& r : obs.layout->finger_ranges(finger)) {
    for (std::size_t i = r.begin; i < r.end; ++i, index += 1.0) {
      const double p = obs.frame->pressures_kpa[i];
      sum += p;
      weighted += p * index;
    }
  }
  return sum > 0.0 ? weighted / sum : -1.0;
}

Command RebaselinePolicy::tick(const Observation& obs, EventSink& events) {
  if (settle_left_ > 0) {
    // Hold still while the moved mass settles; then scale each band to the new equilibrium.
    if (--settle_left_ > 0) return Command{};
    Thresholds next = current_;
    for (std::size_t f = 0; f < kFingerCount; ++f) {
      const double before = before_change_kpa_[f];
      const double now = obs.finger_max_kpa[f];
      if (before <= current_.contact_floor_kpa || now <= current_.contact_floor_kpa) continue;
      const double ratio = now / before;
      next.finger[f].readjust_kpa *= ratio;
      next.finger[f].safety_kpa =
          std::max(next.finger[f].safety_kpa * ratio, next.contact_floor_kpa);
      next.finger[f].readjust_kpa =
          std::max(next.finger[f].readjust_kpa, next.finger[f].safety_kpa);
      events.on_event(make_event(obs, static_cast<int>(f) + 1, Action::Rebaseline,
                                 Reason::CentreOfMassShift, ratio));
    }
    if (threshold_error(next).empty()) current_ = next;
    paper_.retune(current_, obs);
  }
  Command cmd = paper_.tick(obs, events);
  if (cmd.verdict == Verdict::PressureChange && rebaselines_ < params_.rebaseline_max) {
    ++rebaselines_;
    before_change_kpa_ = last_kpa_;
    settle_left_ = std::max(params_.rebaseline_settle_frames, 1);
    cmd = Command{};
  }
  // Slip anticipation: a centroid moving fast along the pads precedes a pressure drop.
  if (params_.centroid_shift_tactels > 0.0 && cmd.verdict == Verdict::Continue) {
    for (int f = 1; f <= kFingerCount; ++f) {
      const auto i = static_cast<std::size_t>(f - 1);
      const double c = centroid(obs, f);
      if (c >= 0.0 && last_centroid_[i] >= 0.0 &&
          std::abs(c - last_centroid_[i]) > params_.centroid_shift_tactels &&
          cmd.torque_delta_nm[i] == 0.0) {
        cmd.torque_delta_nm[i] = current_.torque_increment_nm;
        events.on_event(make_event(obs, f, Action::Readjust, Reason::CentreOfMassShift,
                                   obs.torque_limit_nm[i] + current_.torque_increment_nm));
      }
      last_centroid_[i] = c;
    }
  }
  last_kpa_ = obs.finger_max_kpa;
  return cmd;
}

}  // namespace fingerbench::core
