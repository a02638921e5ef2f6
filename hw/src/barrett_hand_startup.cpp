// BarrettHand::start(): wake-up, identification, HI and position mode (fact sheet 2.7). Every
// wait is bounded by the configuration; failures name the puck and the step.
#include <algorithm>
#include <string>
#include <thread>

#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw {
namespace {

using core::Motor;
using Clock = std::chrono::steady_clock;

constexpr std::array<Motor, 4> kMotors = {Motor::F1, Motor::F2, Motor::F3, Motor::Spread};
constexpr std::array<Motor, 3> kFingers = {Motor::F1, Motor::F2, Motor::F3};

std::string puck_name(std::uint8_t puck) {
  static constexpr const char* names[] = {"F1", "F2", "F3", "spread"};
  Motor m{};
  if (!motor_of_puck(puck, m)) return "puck " + std::to_string(puck);
  return "puck " + std::to_string(puck) + " (" + names[static_cast<int>(m)] + ")";
}

}  // namespace

void BarrettHand::start() {
  // Only replies from pucks to the groups we read (3 positions, 6 properties, 9 FULL tactile);
  // this also drops frames whose sender is the host, as libbarrett does.
  const std::array<CanFilter, 3> filters = {CanFilter{0x400 | kGroupPosition, 0x41F, false},
                                            CanFilter{0x400 | kGroupPropertyReply, 0x41F, false},
                                            CanFilter{0x400 | kGroupTactFull, 0x41F, false}};
  bus_.set_filters(filters);
  if (config_.wake) wake_pucks();
  identify_pucks();
  if (config_.initialise) home_hand();
  enter_position_mode();
  configure_tactile();
  started_ = true;
  watchdog_.reset();
  counters_ = {};
}

void BarrettHand::check_stop(const char* step) const {
  if (stop_ != nullptr && stop_->load())
    throw StartupInterrupted(std::string("start-up interrupted (stop requested) during ") + step);
}

void BarrettHand::pause(std::chrono::microseconds d, const char* step) {
  const auto until = Clock::now() + d;
  for (;;) {
    check_stop(step);
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - Clock::now());
    if (left.count() <= 0) return;
    std::this_thread::sleep_for(std::min(left, std::chrono::microseconds(20000)));
  }
}

void BarrettHand::drain(std::chrono::microseconds quiet) {
  // Bounded: at most 200 frames or one second, whichever comes first.
  const auto limit = Clock::now() + std::chrono::seconds(1);
  CanFrame f;
  for (int n = 0; n < 200 && Clock::now() < limit; ++n)
    if (bus_.receive(f, quiet) != RecvStatus::Frame) return;
}

std::int32_t BarrettHand::get_property(std::uint8_t puck, int prop_id, const char* what) {
  for (int attempt = 0; attempt < config_.property_attempts; ++attempt) {
    check_stop(what);
    if (!bus_.send(encode_get(host_to_node(puck), prop_id))) continue;
    const auto deadline = Clock::now() + config_.property_timeout;
    CanFrame f;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
      if (left.count() <= 0) break;
      const RecvStatus s = bus_.receive(f, left);
      if (s == RecvStatus::BusOff)
        throw HandStartupError("CAN bus-off while reading " + std::string(what) + " of " +
                               puck_name(puck));
      if (s != RecvStatus::Frame) break;
      const auto r = decode_property_reply(f);
      if (r && r.value.id.from == puck && r.value.prop_id == prop_id) return r.value.value;
      // Pucks answer GET P in the packed 22-bit format on group 3 (OWD, libbarrett's position
      // parser); whether a directed GET P may also come back on group 6 is not documented, so
      // both are accepted.
      if (prop_id == tables_[0].id(Prop::P) || prop_id == 48) {
        const auto pos = decode_position_reply(f);
        if (pos && pos.value.puck == puck) return pos.value.primary;
      }
    }
  }
  throw HandStartupError(puck_name(puck) + ": no reply to GET " + what + " within " +
                         std::to_string(config_.property_timeout.count() / 1000) + " ms (" +
                         std::to_string(config_.property_attempts) + " attempts)");
}

void BarrettHand::wake_pucks() {
  // As libbarrett: only pucks still in monitor mode (STAT = 0) are woken (newer firmware wakes
  // by itself, and a SET STAT to a running puck would reset it), one at a time with a gap:
  // transceivers joining the bus together can drive the host bus-off (fact sheet 2.7, 6.11).
  const int stat_id = PropertyTable::discovery().id(Prop::STAT);
  bool woke = false;
  for (const Motor m : kMotors) {
    if (get_property(puck_of(m), stat_id, "STAT") != stat::kReset) continue;
    if (!bus_.send(encode_set(host_to_node(puck_of(m)), stat_id, stat::kReady, SetWidth::Bits16)))
      throw HandStartupError("cannot send STAT = 2 to " + puck_name(puck_of(m)));
    woke = true;
    pause(config_.wake_gap, "the wake-up");
  }
  if (woke) {
    pause(config_.wake_settle, "the wake-up");
    drain(std::chrono::microseconds(1000));
  }
  for (const Motor m : kMotors) {
    const std::int32_t stat = get_property(puck_of(m), stat_id, "STAT");
    if (stat != stat::kReady)
      throw HandStartupError(puck_name(puck_of(m)) + ": STAT = " + std::to_string(stat) +
                             " after wake-up (expected 2, READY)");
  }
}

void BarrettHand::identify_pucks() {
  for (const Motor m : kMotors) {
    const std::uint8_t puck = puck_of(m);
    const auto i = static_cast<std::size_t>(m);
    PuckInfo& info = pucks_[i];
    info.vers = get_property(puck, 0, "VERS");
    info.role = get_property(puck, 1, "ROLE");
    if ((info.role & role::kProductMask) != role::kBHand)
      throw HandStartupError(puck_name(puck) + ": ROLE product " +
                             std::to_string(info.role & role::kProductMask) +
                             " is not a BarrettHand puck (5)");
    try {
      tables_[i] = PropertyTable::for_version(info.vers);
    } catch (const UnsupportedFirmware& e) {
      throw HandStartupError(puck_name(puck) + ": " + e.what());
    }
    const PropertyTable& t = tables_[i];
    info.cts = get_property(puck, t.require(Prop::CTS), "CTS");
    info.ipnm = get_property(puck, t.require(Prop::IPNM), "IPNM");
    if (info.cts <= 0 || info.ipnm <= 0)
      throw HandStartupError(puck_name(puck) + ": implausible CTS " + std::to_string(info.cts) +
                             " or IPNM " + std::to_string(info.ipnm));
    hold_[i] = t.has(Prop::HOLD) ? get_property(puck, t.id(Prop::HOLD), "HOLD") : 0;
    info.has_tactile = (info.role & role::kTactile) != 0 && t.has(Prop::TACT);
    if (info.has_tactile && t.has(Prop::TACTID) &&
        get_property(puck, t.id(Prop::TACTID), "TACTID") == -2)
      info.has_tactile = false;  // libbarrett: TACTID -2 = the pad failed to initialise
    info.pad_read = info.has_tactile;
    if (config_.require_tactile && !info.has_tactile)
      throw HandStartupError(puck_name(puck) +
                             ": no working tactile pad (ROLE bit 0x1000, TACT needs VERS >= 142)");
  }
  // The loop reads all pucks with one group GET, so P and TACT must have one id on all of them
  // (true for every VERS >= 64 and >= 142 respectively; checked rather than assumed).
  for (const auto& t : tables_)
    if (t.id(Prop::P) != tables_[0].id(Prop::P) ||
        (t.has(Prop::TACT) && t.id(Prop::TACT) != tables_[0].id(Prop::TACT)))
      throw HandStartupError("pucks disagree on the ids of P or TACT (mixed firmware)");
}

void BarrettHand::wait_until_done(std::span<const Motor> motors, const char* stage) {
  const auto deadline = Clock::now() + config_.hi_timeout;
  for (;;) {
    pause(config_.hi_poll, stage);
    bool done = true;
    std::string busy;
    for (const Motor m : motors) {
      const auto i = static_cast<std::size_t>(m);
      const std::int32_t mode = get_property(puck_of(m), tables_[i].require(Prop::MODE), "MODE");
      // libbarrett doneMoving(): IDLE, or PID when HOLD is set.
      if (mode != mode::kIdle && !(mode == mode::kPid && hold_[i] != 0)) {
        done = false;
        busy = puck_name(puck_of(m)) + " MODE " + std::to_string(mode);
      }
    }
    if (done) return;
    if (Clock::now() >= deadline)
      throw HandStartupError(std::string(stage) + " not finished after " +
                             std::to_string(config_.hi_timeout.count()) + " ms (" + busy + ")");
  }
}

void BarrettHand::home_hand() {
  // Fingers first, then the spread (libbarrett initialize()).
  try {
    for (const Motor m : kFingers) set_property(m, Prop::CMD, cmd::kHi);
    wait_until_done(kFingers, "HI of the fingers");
    const std::array<Motor, 1> spread = {Motor::Spread};
    set_property(Motor::Spread, Prop::CMD, cmd::kHi);
    wait_until_done(spread, "HI of the spread");
  } catch (const HandStartupError&) {
    // A HI cut short (Ctrl-C, a timeout) would drive on against the stops: stop every motor.
    for (const Motor m : kMotors) set_property(m, Prop::MODE, mode::kIdle);
    throw;
  }
}

void BarrettHand::enter_position_mode() {
  for (const Motor m : kMotors) {
    const auto i = static_cast<std::size_t>(m);
    positions_[i] = get_property(puck_of(m), tables_[i].require(Prop::P), "P");
    if (positions_[i] < config_.min_counts[i] || positions_[i] > config_.max_counts[i])
      throw HandStartupError(puck_name(puck_of(m)) + ": position " + std::to_string(positions_[i]) +
                             " outside the plausible range");
    // Without HI the encoders count from wherever the pucks powered up: a hand that was not
    // homed reads positions outside the homed (commandable) range, or by chance inside it.
    if (!config_.initialise &&
        (positions_[i] < config_.command_min[i] || positions_[i] > config_.command_max[i]))
      throw HandStartupError(puck_name(puck_of(m)) + ": position " + std::to_string(positions_[i]) +
                             " is outside the homed range " +
                             std::to_string(config_.command_min[i]) + ".." +
                             std::to_string(config_.command_max[i]) +
                             ": the hand is not homed; start without --no-home");
    sent_p_[i] = positions_[i];
  }
  for (int finger = 1; finger <= core::kFingerCount; ++finger)
    set_property(
        static_cast<Motor>(finger - 1), Prop::MT,
        torque_to_mt(finger, std::min(config_.initial_torque_nm, config_.torque_ceiling_nm)));
  // The spread is driven at its rated torque at most.
  set_property(Motor::Spread, Prop::MT,
               std::clamp<std::int32_t>(config_.max_mt, 0, kPackedTorqueMax));
  // Entering PID holds the present position; targets are then streamed as SET P (LB hand.cpp).
  for (const Motor m : kMotors) set_property(m, Prop::MODE, mode::kPid);
}

void BarrettHand::configure_tactile() {
  // libbarrett's pad initialisation: TACTID was checked (identify_pucks), then TACT = 0 (none),
  // TACT = 3 (tare: the pads must be untouched now), then FULL for the loop.
  for (const int step : {tact::kNone, tact::kTare, tact::kFull})
    for (const Motor m : kMotors) {
      const auto i = static_cast<std::size_t>(m);
      if (pucks_[i].pad_read) set_property(m, Prop::TACT, step);
    }
  // SET TACT = 2 also makes the pucks transmit a FULL reading: drain it.
  drain(std::chrono::microseconds(20000));
}

}  // namespace fingerbench::hw
