#include "fingerbench/hw/puck_emulator.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <algorithm>

#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw {
namespace {
// Group memberships of hand pucks (pyHand defaults GRPA/B/C = 0/7/5).
constexpr std::array<std::uint8_t, 3> kPuckGroups = {kGroupEveryone, 7, kHandGroup};

// Answers go back on the bus the request came from.
class BusSink final : public FrameSink {
 public:
  explicit BusSink(CanBus& bus) : bus_(bus) {}
  void emit(const CanFrame& f) override { bus_.send(f); }

 private:
  CanBus& bus_;
};

}  // namespace

PuckEmulator::PuckEmulator(EmulatedHandModel& model, const PuckEmulatorConfig& config)
    : model_(model), config_(config), table_(PropertyTable::for_version(config.vers)) {
  for (std::size_t m = 0; m < pucks_.size(); ++m) {
    auto& v = pucks_[m].values;
    v[static_cast<std::size_t>(table_.id(Prop::VERS))] = config.vers;
    v[static_cast<std::size_t>(table_.id(Prop::ROLE))] = config.role;
    v[static_cast<std::size_t>(table_.id(Prop::ID))] = kFirstHandPuck + static_cast<int>(m);
    v[static_cast<std::size_t>(table_.id(Prop::STAT))] =
        config.start_awake ? stat::kReady : stat::kReset;
    v[static_cast<std::size_t>(table_.id(Prop::CTS))] = config.cts;
    v[static_cast<std::size_t>(table_.id(Prop::IPNM))] = config.ipnm;
    v[static_cast<std::size_t>(table_.id(Prop::MT))] = 2200;
    v[static_cast<std::size_t>(table_.id(Prop::HOLD))] = m == 3 ? 1 : 0;
    if (table_.has(Prop::TACTID)) v[static_cast<std::size_t>(table_.id(Prop::TACTID))] = 1;
  }
}

std::int32_t PuckEmulator::property(core::Motor m, Prop p) const {
  const int id = table_.require(p);
  return pucks_[static_cast<std::size_t>(m)].values[static_cast<std::size_t>(id)];
}

bool PuckEmulator::accepts(int motor, const CanFrame& frame) const {
  const auto id = decode_id(frame.id);
  if (!id || id.value.from != kHostId) return false;
  if (!id.value.group) return id.value.to == kFirstHandPuck + motor;
  for (const std::uint8_t g : kPuckGroups)
    if (id.value.to == g) return true;
  return false;
}

void PuckEmulator::schedule_faults(std::uint64_t after_frames, const PuckFaults& faults) {
  const auto at = std::upper_bound(
      scheduled_.begin(), scheduled_.end(), after_frames,
      [](std::uint64_t n, const std::pair<std::uint64_t, PuckFaults>& e) { return n < e.first; });
  scheduled_.insert(at, {after_frames, faults});
}

void PuckEmulator::apply_scheduled() {
  while (!scheduled_.empty() && scheduled_.front().first <= handled_) {
    faults_ = scheduled_.front().second;
    scheduled_.erase(scheduled_.begin());
  }
  if (faults_.bus_off && !bus_off_sent_) {
    bus_off_sent_ = true;
    held_.clear();  // frames queued in a controller that goes bus-off are lost
    if (bus_off_hook_) bus_off_hook_();
  }
}

void PuckEmulator::pump(FrameSink& out) {
  const auto now = Clock::now();
  for (auto it = held_.begin(); it != held_.end();) {
    if (it->due <= now) {
      out.emit(it->frame);
      it = held_.erase(it);
    } else {
      ++it;
    }
  }
}

RecvStatus PuckEmulator::serve(CanBus& bus, std::chrono::microseconds timeout) {
  if (!held_.empty()) {
    const auto next =
        std::min_element(held_.begin(), held_.end(), [](const auto& a, const auto& b) {
          return a.due < b.due;
        })->due;
    const auto until_due =
        std::chrono::duration_cast<std::chrono::microseconds>(next - Clock::now());
    timeout = std::clamp(until_due, std::chrono::microseconds(0), timeout);
  }
  BusSink sink(bus);
  CanFrame in;
  const RecvStatus s = bus.receive(in, timeout);
  if (s == RecvStatus::Frame) on_frame(in, sink);
  pump(sink);
  return s;
}

void PuckEmulator::reply(int motor, const CanFrame& frame, FrameSink& out) {
  const auto m = static_cast<std::size_t>(motor);
  Puck& p = pucks_[m];
  const int every = faults_.drop_every[m];
  ++p.replies;
  if (every > 0 && p.replies % static_cast<std::uint64_t>(every) == 0) {
    ++dropped_;
    return;
  }
  if (faults_.reply_delay[m].count() > 0) {
    ++delayed_;
    held_.push_back({Clock::now() + faults_.reply_delay[m], frame});
    return;
  }
  out.emit(frame);
}

void PuckEmulator::on_frame(const CanFrame& frame, FrameSink& out) {
  pump(out);
  const auto msg = decode_property(frame);
  if (!msg) return;  // a puck ignores what it cannot parse
  ++handled_;
  apply_scheduled();
  if (faults_.bus_off) return;
  for (int m = 0; m < 4; ++m) {
    if (faults_.silent[static_cast<std::size_t>(m)] || !accepts(m, frame)) continue;
    auto& values = pucks_[static_cast<std::size_t>(m)].values;
    // Monitor firmware answers only STAT and VERS and accepts only STAT (WAM manual p.48).
    const bool monitor = values[static_cast<std::size_t>(table_.id(Prop::STAT))] == stat::kReset;
    if (monitor && msg.value.prop_id != table_.id(Prop::STAT) &&
        msg.value.prop_id != table_.id(Prop::VERS))
      continue;
    if (msg.value.has_value)
      handle_set(m, msg.value.prop_id, msg.value.value, out);
    else
      handle_get(m, msg.value.prop_id, out);
  }
}

void PuckEmulator::handle_get(int motor, int prop_id, FrameSink& out) {
  const auto m = static_cast<std::size_t>(motor);
  const auto puck = static_cast<std::uint8_t>(kFirstHandPuck + motor);
  auto& p = pucks_[m];
  if (prop_id == table_.id(Prop::P)) {
    if (faults_.drop_positions[m]) return;
    PositionReply r;
    r.puck = puck;
    r.flags = 0x80;  // real pucks set bit 7 (OWD, pyHand)
    r.primary = faults_.position_out_of_range[m] ? kPosition22Max : model_.position_counts(motor);
    r.has_secondary = config_.secondary_encoder;
    r.secondary = model_.joint_counts(motor);
    CanFrame reply_frame = encode_position_reply(r);
    int& corrupt = faults_.corrupt_positions[m];
    if (corrupt != 0) {
      reply_frame.dlc = 5;  // neither 3 nor 6 bytes: no puck sends this
      if (corrupt > 0) --corrupt;
    }
    reply(motor, reply_frame, out);
    return;
  }
  if (prop_id == table_.id(Prop::TACT) &&
      p.values[static_cast<std::size_t>(prop_id)] == tact::kFull) {
    send_tactile(motor, out);
    return;
  }
  std::int32_t value = p.values[static_cast<std::size_t>(prop_id)];
  if (prop_id == table_.id(Prop::MODE) && p.hi_polls_left > 0) {
    --p.hi_polls_left;
    value = mode::kTrapezoidal;  // still homing
  }
  const Prop prop = table_.find(prop_id);
  const SetWidth w = prop != Prop::Count && is_32bit(prop) ? SetWidth::Bits32 : SetWidth::Bits16;
  if (w == SetWidth::Bits16 && (value < -32768 || value > 65535)) value = 0;
  reply(motor, encode_set(puck_to_group(puck, kGroupPropertyReply), prop_id, value, w), out);
}

void PuckEmulator::handle_set(int motor, int prop_id, std::int32_t value, FrameSink& out) {
  const auto m = static_cast<std::size_t>(motor);
  auto& p = pucks_[m];
  p.values[static_cast<std::size_t>(prop_id)] = value;
  if (prop_id == table_.id(Prop::CMD) && value == cmd::kHi) {
    model_.home(motor);
    p.hi_polls_left = config_.hi_busy_polls;
    // After HI fingers end IDLE and the spread in PID (fact sheet 2.7.5).
    p.values[static_cast<std::size_t>(table_.id(Prop::MODE))] =
        motor == 3 ? mode::kPid : mode::kIdle;
  } else if (prop_id == table_.id(Prop::MODE)) {
    model_.set_mode(motor, value);
  } else if (prop_id == table_.id(Prop::P)) {
    if (p.values[static_cast<std::size_t>(table_.id(Prop::MODE))] == mode::kPid)
      model_.command_position(motor, value);
  } else if (prop_id == table_.id(Prop::MT)) {
    model_.set_torque_limit_mt(motor, value);
  } else if (prop_id == table_.id(Prop::TACT) && value == tact::kFull) {
    send_tactile(motor, out);  // the SET triggers a transmission too
  }
}

void PuckEmulator::send_tactile(int motor, FrameSink& out) {
  const auto m = static_cast<std::size_t>(motor);
  if (faults_.drop_tactile[m]) return;
  if ((config_.role & role::kTactile) == 0) return;
  std::array<double, kCellsPerPad> kpa{};
  model_.pad_pressures_kpa(motor, kpa);
  for (std::uint8_t seq = 0; seq < kFullFramesPerPad; ++seq) {
    TactileFullFrame f;
    f.puck = static_cast<std::uint8_t>(kFirstHandPuck + motor);
    f.seq = seq;
    for (int k = 0; k < f.valid_cells(); ++k)
      f.raw[static_cast<std::size_t>(k)] =
          tactile_kpa_to_raw(kpa[static_cast<std::size_t>(kCellsPerFullFrame * seq + k)]);
    CanFrame frame = encode_tactile_full(f);
    if (faults_.corrupt_tactile[m])
      frame.data[0] = static_cast<std::uint8_t>(0x70 | (frame.data[0] & 0x0F));
    reply(motor, frame, out);
  }
}

bool send_bus_off_error_frame(SocketCanBus& bus) {
  can_frame raw{};
  raw.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  raw.len = CAN_ERR_DLC;
  return ::write(bus.fd(), &raw, sizeof raw) == static_cast<ssize_t>(sizeof raw);
}

}  // namespace fingerbench::hw
