#include "fingerbench/hw/barrett_hand.hpp"

#include <algorithm>
#include <cmath>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/hw/host_marks.hpp"
#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw {
namespace {

using core::kFingerCount;
using core::kMotorCount;
using core::Motor;

constexpr std::array<Motor, kMotorCount> kMotors = {Motor::F1, Motor::F2, Motor::F3, Motor::Spread};

}  // namespace

BarrettHand::BarrettHand(CanBus& bus, const BarrettHandConfig& config)
    : bus_(bus),
      config_(config),
      layout_(core::TactileLayout::bh8_280()),
      tables_{PropertyTable::discovery(), PropertyTable::discovery(), PropertyTable::discovery(),
              PropertyTable::discovery()},
      watchdog_(config.watchdog),
      frame_(layout_.tactel_count()) {
  // The pads of bh8_280() are F1-tip, F2-tip, F3-tip, palm: pad i is read through the puck of
  // motor i (the palm through the spread puck 14), 24 cells each.
  for (std::size_t i = 0; i < layout_.pads().size(); ++i)
    if (layout_.pads()[i].tactel_count() != kCellsPerPad)
      throw std::logic_error("bh8_280 layout: every pad must have 24 tactels");
  if (layout_.pads().size() != static_cast<std::size_t>(kMotorCount))
    throw std::logic_error("bh8_280 layout: expected 4 pads");
  torque_nm_.fill(config.initial_torque_nm);
}

std::int32_t BarrettHand::motor_torque_to_mt(Motor m, double torque_nm) const {
  // libbarrett: puck torque = N*m * IPNM / 125 at the proximal joint of a finger (fact sheet 1.4).
  const PuckInfo& p = pucks_[static_cast<std::size_t>(m)];
  const double mt = std::round(std::max(0.0, torque_nm) * p.ipnm / 125.0);
  const double cap = std::min<double>(kPackedTorqueMax, std::max<std::int32_t>(0, config_.max_mt));
  return static_cast<std::int32_t>(std::min(mt, cap));
}

std::int32_t BarrettHand::torque_to_mt(int finger, double torque_nm) const {
  return motor_torque_to_mt(static_cast<Motor>(finger - 1), torque_nm);
}

void BarrettHand::send_frame(const CanFrame& f) {
  if (bus_.send(f))
    traffic_.add(f.dlc, true);
  else
    ++counters_.send_failures;
}

void BarrettHand::command_positions(const core::MotorCounts& target) {
  last_target_ = target;
  has_target_ = true;
  for (std::size_t m = 0; m < target.size(); ++m)
    pending_p_[m] = std::clamp(target[m], config_.command_min[m], config_.command_max[m]);
}

void BarrettHand::set_torque_limit(int finger, double torque_nm) {
  if (finger < 1 || finger > kFingerCount)
    throw std::invalid_argument("set_torque_limit: finger " + std::to_string(finger) +
                                " is not 1..3");
  const auto f = static_cast<std::size_t>(finger - 1);
  if (std::isnan(torque_nm)) {
    watchdog_.raise(core::HandFault::ValueOutOfRange, finger - 1);
    return;
  }
  if (torque_nm > config_.torque_ceiling_nm) {
    // Never command above the ceiling; the request itself ends the task.
    watchdog_.raise(core::HandFault::TorqueOverLimit, finger - 1);
    torque_nm = config_.torque_ceiling_nm;
  }
  torque_nm_[f] = std::max(0.0, torque_nm);
  pending_mt_[f] = torque_to_mt(finger, torque_nm_[f]);
}

double BarrettHand::torque_limit(int finger) const {
  if (finger < 1 || finger > kFingerCount) return 0.0;
  return torque_nm_[static_cast<std::size_t>(finger - 1)];
}

void BarrettHand::handle(const CanFrame& f, CycleObservation& obs) {
  const auto id = decode_id(f.id);
  Motor motor{};
  if (!id || !id.value.group || !motor_of_puck(id.value.from, motor)) return;  // not ours
  const auto m = static_cast<std::size_t>(motor);
  obs.heard[m] = true;
  DecodeError error{};
  if (id.value.to == kGroupPosition) {
    const auto r = decode_position_reply(f);
    if (r && (r.value.primary < config_.min_counts[m] || r.value.primary > config_.max_counts[m]))
      error = {DecodeErrc::OutOfRange, "position outside the configured plausible range"};
    else if (r) {
      positions_[m] = r.value.primary;
      obs.position_fresh[m] = true;
    } else {
      error = r.error;
    }
  } else if (id.value.to == kGroupTactFull) {
    const auto t = decode_tactile_full(f);
    if (t) {
      ++counters_.tactile_frames;
      pads_[m].add(t.value);
      if (pads_[m].complete()) obs.pad_fresh[m] = true;
    } else {
      error = t.error;
    }
  } else if (id.value.to == kGroupPropertyReply) {
    const auto p = decode_property_reply(f);
    if (!p) error = p.error;  // a valid late reply carries nothing the loop needs
  }
  if (error.code != DecodeErrc::None) {
    ++counters_.decode_errors;
    last_decode_error_ = describe(error, f);
    if (obs.out_of_range_motor == -2) obs.out_of_range_motor = static_cast<int>(m);
  }
}

void BarrettHand::publish_tactile(double now_s) {
  for (std::size_t m = 0; m < pads_.size(); ++m)
    if (pucks_[m].pad_read && !pads_[m].complete()) return;  // publish whole-hand snapshots only
  // Barrett's cell geometry is not published (fact sheet 7): cell k of a pad is tactel k of the
  // layout's pad (row-major over its rows x cols).
  for (std::size_t m = 0; m < pads_.size(); ++m) {
    if (!pucks_[m].pad_read) continue;
    const core::TactelRange r = layout_.pad_range(m);
    for (std::size_t k = 0; k < r.end - r.begin; ++k)
      frame_.pressures_kpa[r.begin + k] = tactile_raw_to_kpa(pads_[m].raw()[k]);
  }
  frame_.time_s = now_s;
  ++frame_.seq;
}

void BarrettHand::read_cycle(double now_s) {
  using Clock = std::chrono::steady_clock;
  if (!started_) throw std::logic_error("BarrettHand::read_cycle before start()");
  traffic_ = {};
  ++counters_.cycles;
  CycleObservation obs;
  CanFrame f;
  // Replies that missed the previous window must not mix into this cycle's snapshot.
  // A puck whose replies come late still talks: its data goes stale (StalePosition/Tactile),
  // it is not silent.
  for (int late = 0; late < config_.max_late_frames_per_cycle &&
                     bus_.receive(f, std::chrono::microseconds(0)) == RecvStatus::Frame;
       ++late) {
    traffic_.add(f.dlc, false);
    ++counters_.late_frames;
    const auto id = decode_id(f.id);
    Motor motor{};
    if (id && id.value.group && motor_of_puck(id.value.from, motor))
      obs.heard[static_cast<std::size_t>(motor)] = true;
  }
  const bool marks = bus_.takes_marks();
  if (marks) bus_.annotate(format_time_mark(MarkKind::Read, now_s));
  bool any_pad = false;
  for (std::size_t m = 0; m < pads_.size(); ++m) {
    pads_[m].reset();
    obs.pad_expected[m] = pucks_[m].pad_read;
    any_pad = any_pad || pucks_[m].pad_read;
  }
  send_frame(encode_get(host_to_group(kHandGroup), tables_[0].id(Prop::P)));
  if (any_pad) send_frame(encode_get(host_to_group(kHandGroup), tables_[0].id(Prop::TACT)));

  const auto deadline = Clock::now() + config_.read_timeout;
  const auto all_in = [&] {
    for (std::size_t m = 0; m < obs.heard.size(); ++m)
      if (!obs.position_fresh[m] || (obs.pad_expected[m] && !obs.pad_fresh[m])) return false;
    return true;
  };
  while (!all_in()) {
    const auto left =
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    if (left.count() <= 0) break;
    const RecvStatus s = bus_.receive(f, left);
    if (s == RecvStatus::Frame) {
      traffic_.add(f.dlc, false);
      handle(f, obs);
    } else if (s == RecvStatus::BusOff) {
      obs.bus_off = true;
      break;
    } else {
      break;  // timeout or closed: what is missing is the watchdog's business
    }
  }
  obs.bus_off = obs.bus_off || bus_.state() == BusState::BusOff;
  if (marks) bus_.annotate(format_window_end_mark(obs.bus_off));
  if (obs.bus_off) {
    // Frames seen before the bus went off may be partial; trust nothing of this cycle.
    obs.position_fresh.fill(false);
    obs.pad_fresh.fill(false);
  }
  if (!obs.bus_off) publish_tactile(now_s);
  const bool had_fault = static_cast<bool>(watchdog_.fault());
  const core::FaultStatus fault = watchdog_.update(obs);
  if (marks && fault && !had_fault) bus_.annotate(format_fault_mark(fault));
}

void BarrettHand::command_cycle() {
  if (watchdog_.fault()) {
    // After a fault only make_safe() talks to the hand.
    pending_p_.fill(std::nullopt);
    pending_mt_.fill(std::nullopt);
    return;
  }
  // Targets beyond a step limit stay queued and are approached cycle by cycle.
  core::MotorCounts next = sent_p_;
  for (std::size_t m = 0; m < next.size(); ++m)
    if (pending_p_[m]) next[m] = *pending_p_[m];
  if (step_limits_) next = limit_step(sent_p_, next, *step_limits_);
  for (const Motor motor : kMotors) {
    const auto m = static_cast<std::size_t>(motor);
    if (m < pending_mt_.size() && pending_mt_[m]) {
      set_property(motor, Prop::MT, *pending_mt_[m]);
      pending_mt_[m].reset();
    }
    if (pending_p_[m]) {
      set_property(motor, Prop::P, next[m]);
      sent_p_[m] = next[m];
      if (next[m] == *pending_p_[m]) pending_p_[m].reset();
    }
  }
}

void BarrettHand::make_safe() {
  pending_p_.fill(std::nullopt);
  pending_mt_.fill(std::nullopt);
  const double safe = std::min(config_.safe_torque_nm, config_.torque_ceiling_nm);
  for (int finger = 1; finger <= kFingerCount; ++finger)
    torque_nm_[static_cast<std::size_t>(finger - 1)] = safe;
  const auto lower_torque = [&] {
    for (const Motor motor : kMotors)
      set_property(motor, Prop::MT, motor_torque_to_mt(motor, safe));
  };
  if (config_.safe_action == SafeAction::Idle) {
    // Idle first: no puck is driven at the old torque while the others are being lowered.
    for (const Motor motor : kMotors) set_property(motor, Prop::MODE, mode::kIdle);
    lower_torque();
    return;
  }
  lower_torque();
  // Hold where the hand is, not where it was going.
  for (const Motor motor : kMotors) {
    const auto m = static_cast<std::size_t>(motor);
    set_property(motor, Prop::P,
                 std::clamp(positions_[m], config_.command_min[m], config_.command_max[m]));
  }
}

void BarrettHand::set_property(Motor m, Prop p, std::int32_t value) {
  // libbarrett sends every SET with DLC 6, which firmware accepts for 16-bit properties too
  // (fact sheet 6.10); only the monitor-firmware wake-up uses the manual's DLC 4.
  const PropertyTable& t = tables_[static_cast<std::size_t>(m)];
  send_frame(encode_set(host_to_node(puck_of(m)), t.require(p), value, SetWidth::Bits32));
}

}  // namespace fingerbench::hw
