// BarrettHand over the in-memory bus against the puck emulator with a scripted hand: start-up,
// positions, tactile mapping, torque limits, and every watchdog fault ending in a safe stop.
#include <atomic>
#include <chrono>
#include <memory>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "fake_hand.hpp"
#include "fingerbench/hw/barrett_hand.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/loopback_bus.hpp"
#include "fingerbench/hw/puck_emulator.hpp"
#include "fingerbench/hw/puck_protocol.hpp"

namespace fingerbench::hw {
namespace {

using core::HandFault;
using core::Motor;
using testing::FakeHandModel;
using testing::fast_config;

struct Rig {
  FakeHandModel model;
  PuckEmulator emulator{model};
  LoopbackBus bus;
  std::unique_ptr<CanBus> port = bus.open_port("loop");
  BarrettHand hand;
  explicit Rig(const BarrettHandConfig& c = fast_config()) : hand(*port, c) {
    bus.attach(emulator);
  }
  ~Rig() { bus.detach(emulator); }
};

TEST(BarrettHand, StartWakesIdentifiesHomesAndEntersPid) {
  Rig rig;
  rig.hand.start();
  for (const Motor m : {Motor::F1, Motor::F2, Motor::F3, Motor::Spread}) {
    EXPECT_EQ(rig.emulator.property(m, Prop::STAT), stat::kReady);
    EXPECT_EQ(rig.emulator.property(m, Prop::MODE), mode::kPid);
    EXPECT_EQ(rig.emulator.property(m, Prop::TACT), tact::kFull);
    EXPECT_EQ(rig.hand.puck(m).vers, 175);
    EXPECT_TRUE(rig.hand.puck(m).has_tactile);
    EXPECT_EQ(rig.model.homed[static_cast<std::size_t>(m)], 1);
  }
  // Initial torque 0.35 N*m -> MT = 0.35 * 20000 / 125 = 56.
  EXPECT_EQ(rig.emulator.property(Motor::F1, Prop::MT), 56);
}

TEST(BarrettHand, StartFailsClearlyWithoutTactileOrWithSilentPuck) {
  {
    Rig rig;
    rig.emulator.faults().silent[2] = true;
    try {
      rig.hand.start();
      FAIL() << "start() must fail";
    } catch (const HandStartupError& e) {
      EXPECT_NE(std::string(e.what()).find("puck 13 (F3)"), std::string::npos) << e.what();
    }
  }
  FakeHandModel model;
  PuckEmulatorConfig no_pads;
  no_pads.role = role::kBHand;
  PuckEmulator emulator(model, no_pads);
  LoopbackBus bus;
  auto port = bus.open_port();
  bus.attach(emulator);
  BarrettHand hand(*port, fast_config());
  EXPECT_THROW(hand.start(), HandStartupError);
  bus.detach(emulator);
}

// Ctrl-C during the start-up: the wake-up's settle time (here an hour) ends at the stop flag.
TEST(BarrettHand, StartEndsAtTheStopFlag) {
  BarrettHandConfig c = fast_config();
  c.wake_settle = std::chrono::hours(1);
  Rig rig(c);
  std::atomic<bool> stop{true};
  rig.hand.set_stop_flag(&stop);
  EXPECT_THROW(rig.hand.start(), StartupInterrupted);
  // Nothing after the wake-up was sent: the pucks were never homed or put in position mode.
  EXPECT_EQ(rig.model.homed[0], 0);
  EXPECT_NE(rig.emulator.property(Motor::F1, Prop::MODE), mode::kPid);
}

// Late replies are drained at the start of a cycle only up to the configured bound.
TEST(BarrettHand, LateFrameDrainIsBounded) {
  BarrettHandConfig c = fast_config();
  c.max_late_frames_per_cycle = 5;
  Rig rig(c);
  rig.hand.start();
  std::unique_ptr<CanBus> other = rig.bus.open_port("flood");
  // 12 late position replies of F1 (group 3) queued before the cycle.
  PositionReply r;
  r.puck = 11;
  r.primary = 1000;
  for (int i = 0; i < 12; ++i) ASSERT_TRUE(other->send(encode_position_reply(r)));
  rig.hand.read_cycle(0.0);
  EXPECT_EQ(rig.hand.counters().late_frames, 5u);
}

TEST(BarrettHand, ReadCycleGetsPositionsAndTactileInLayoutOrder) {
  Rig rig;
  rig.hand.start();
  rig.model.counts = {150000, -1200, 99999, 17975};
  rig.model.kpa[1][7] = 50.0;    // F2 cell 7
  rig.model.kpa[3][23] = 120.0;  // palm cell 23
  const std::uint64_t seq0 = rig.hand.tactile().seq;
  rig.hand.read_cycle(1.0);
  EXPECT_FALSE(rig.hand.fault());
  EXPECT_EQ(rig.hand.positions(), (core::MotorCounts{150000, -1200, 99999, 17975}));
  const auto& frame = rig.hand.tactile();
  EXPECT_EQ(frame.seq, seq0 + 1);
  const auto& layout = rig.hand.tactile_layout();
  // 50 kPa = 5 N/cm^2 = 1280 raw -> exactly 50 kPa back; 120 kPa = 3072 raw.
  EXPECT_DOUBLE_EQ(frame.pressures_kpa[layout.pad_range(1).begin + 7], 50.0);
  EXPECT_DOUBLE_EQ(frame.pressures_kpa[layout.pad_range(3).begin + 23], 120.0);
  EXPECT_DOUBLE_EQ(frame.pressures_kpa[layout.pad_range(0).begin + 7], 0.0);
  // One cycle: GET P + 4 six-byte replies + GET TACT + 20 FULL frames.
  const CycleTraffic& t = rig.hand.last_cycle_traffic();
  EXPECT_EQ(t.frames_sent, 2u);
  EXPECT_EQ(t.frames_received, 24u);
  EXPECT_EQ(t.bits, 2u * 55u + 4u * 95u + 20u * 111u);
}

TEST(BarrettHand, CommandsAreQueuedUntilCommandCycle) {
  Rig rig;
  rig.hand.start();
  rig.hand.command_positions({10000, 20000, 30000, 500000});
  rig.hand.set_torque_limit(2, 1.0);  // 1.0 * 20000 / 125 = 160
  EXPECT_EQ(rig.emulator.property(Motor::F2, Prop::MT), 56);
  rig.hand.command_cycle();
  EXPECT_EQ(rig.emulator.property(Motor::F2, Prop::MT), 160);
  EXPECT_EQ(rig.model.counts[0], 10000);
  EXPECT_EQ(rig.model.counts[3], 35840);  // clamped to the spread's commandable range
  EXPECT_DOUBLE_EQ(rig.hand.torque_limit(2), 1.0);
  rig.hand.increment_torque(2, 0.25);
  EXPECT_DOUBLE_EQ(rig.hand.torque_limit(2), 1.25);
  rig.hand.command_cycle();
  EXPECT_EQ(rig.emulator.property(Motor::F2, Prop::MT), 200);  // 1.25 * 160
}

// Runs cycles until a fault or `max_cycles`; returns the cycle (1-based) of the fault, or 0.
int cycles_until_fault(Rig& rig, int max_cycles) {
  for (int c = 1; c <= max_cycles; ++c) {
    rig.hand.read_cycle(c / 30.0);
    rig.hand.command_cycle();
    if (rig.hand.fault()) return c;
  }
  return 0;
}

struct FaultCase {
  const char* name;
  void (*inject)(Rig&);
  HandFault expected;
  int motor;
  int within_cycles;  // threshold N = 3 -> the fault is raised on cycle N + 1
};

class WatchdogFaults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(WatchdogFaults, EndInSafeStopWithTheRightReason) {
  const FaultCase& fc = GetParam();
  Rig rig;
  rig.hand.start();
  rig.hand.set_torque_limit(1, 1.0);
  ASSERT_EQ(cycles_until_fault(rig, 2), 0) << "healthy hand must not fault";
  fc.inject(rig);
  const int cycle = cycles_until_fault(rig, 10);
  ASSERT_GT(cycle, 0) << fc.name << ": no fault";
  EXPECT_LE(cycle, fc.within_cycles) << fc.name;
  EXPECT_EQ(rig.hand.fault().fault, fc.expected) << core::to_string(rig.hand.fault().fault);
  EXPECT_EQ(rig.hand.fault().motor, fc.motor);
  rig.bus.set_state(BusState::Active);  // let make_safe's frames through after a bus-off test
  rig.hand.make_safe();
  // Safe torque 0.2 N*m -> MT 32 on every puck, the spread's included; the spread holds in PID.
  for (const Motor m : {Motor::F1, Motor::F2, Motor::F3, Motor::Spread}) {
    if (fc.expected == HandFault::PuckSilent && static_cast<int>(m) == fc.motor) continue;
    EXPECT_EQ(rig.emulator.property(m, Prop::MT), 32) << fc.name;  // a silent puck hears nothing
  }
  EXPECT_EQ(rig.emulator.property(Motor::Spread, Prop::MODE), mode::kPid);
}

INSTANTIATE_TEST_SUITE_P(
    Hand, WatchdogFaults,
    ::testing::Values(
        FaultCase{"silent", [](Rig& r) { r.emulator.faults().silent[1] = true; },
                  HandFault::PuckSilent, 1, 4},
        FaultCase{"no positions", [](Rig& r) { r.emulator.faults().drop_positions[2] = true; },
                  HandFault::StalePosition, 2, 4},
        FaultCase{"no tactile", [](Rig& r) { r.emulator.faults().drop_tactile[3] = true; },
                  HandFault::StaleTactile, 3, 4},
        FaultCase{"corrupt tactile", [](Rig& r) { r.emulator.faults().corrupt_tactile[0] = true; },
                  HandFault::ValueOutOfRange, 0, 1},
        FaultCase{"position range",
                  [](Rig& r) { r.emulator.faults().position_out_of_range[1] = true; },
                  HandFault::ValueOutOfRange, 1, 1},
        FaultCase{"bus-off", [](Rig& r) { r.bus.set_state(BusState::BusOff); }, HandFault::BusOff,
                  -1, 1},
        FaultCase{"torque", [](Rig& r) { r.hand.set_torque_limit(3, 2.6); },
                  HandFault::TorqueOverLimit, 2, 1}),
    [](const auto& test_info) {
      std::string n = test_info.param.name;
      for (char& ch : n)
        if (ch == ' ' || ch == '-') ch = '_';
      return n;
    });

TEST(BarrettHand, TorqueNeverAboveCeiling) {
  Rig rig;
  rig.hand.start();
  rig.hand.set_torque_limit(1, 100.0);
  EXPECT_EQ(rig.hand.fault().fault, HandFault::TorqueOverLimit);
  EXPECT_DOUBLE_EQ(rig.hand.torque_limit(1), 2.5);
  EXPECT_EQ(rig.hand.torque_to_mt(1, 100.0), 2200);  // 16000 MT: capped at the rated 2200
  EXPECT_EQ(rig.hand.torque_to_mt(1, -1.0), 0);
}

TEST(BarrettHand, IdleSafeAction) {
  BarrettHandConfig c = fast_config();
  c.safe_action = SafeAction::Idle;
  Rig rig(c);
  rig.hand.start();
  rig.hand.set_torque_limit(2, 1.0);
  rig.hand.command_cycle();
  ASSERT_EQ(rig.emulator.property(Motor::F2, Prop::MT), 160);
  rig.hand.make_safe();
  for (const Motor m : {Motor::F1, Motor::F2, Motor::F3, Motor::Spread}) {
    EXPECT_EQ(rig.emulator.property(m, Prop::MODE), mode::kIdle);
    EXPECT_EQ(rig.emulator.property(m, Prop::MT), 32);  // a later PID drives at the safe torque
  }
}

TEST(BarrettHand, MtIsCappedInPuckUnitsOnAllFourPucks) {
  BarrettHandConfig c = fast_config();
  c.torque_ceiling_nm = 100.0;  // a ceiling far above what the pucks are rated for
  c.max_mt = 1500;
  Rig rig(c);
  rig.hand.start();
  EXPECT_EQ(rig.emulator.property(Motor::Spread, Prop::MT), 1500);  // not the default 2200
  rig.hand.set_torque_limit(1, 50.0);                               // 8000 MT uncapped
  rig.hand.set_torque_limit(3, 5.0);                                // 800 MT: below the cap
  rig.hand.command_cycle();
  EXPECT_FALSE(rig.hand.fault());
  EXPECT_EQ(rig.emulator.property(Motor::F1, Prop::MT), 1500);
  EXPECT_EQ(rig.emulator.property(Motor::F3, Prop::MT), 800);
  // The default cap is the pucks' rated MT; above the packed format's 14 bits nothing goes.
  EXPECT_EQ(BarrettHandConfig{}.max_mt, 2200);
  BarrettHandConfig wide = fast_config();
  wide.max_mt = 100000;
  Rig unrated(wide);
  unrated.hand.start();
  EXPECT_EQ(unrated.hand.torque_to_mt(1, 100.0), 8191);
}

// The host's frames of a start-up, as a candump log shows them.
std::vector<CandumpRecord> host_frames_of_start(const PuckEmulatorConfig& emulator_config) {
  FakeHandModel model;
  PuckEmulator emulator(model, emulator_config);
  LoopbackBus bus;
  auto port = bus.open_port("loop");
  bus.attach(emulator);
  std::ostringstream log;
  LoggingBus logging(*port, log);
  BarrettHand hand(logging, fast_config());
  hand.start();
  bus.detach(emulator);
  std::vector<CandumpRecord> host;
  for (const CandumpRecord& r : parse_candump(log.str(), "start.log")) {
    const auto id = decode_id(r.frame.id);
    if (id && id.value.from == kHostId) host.push_back(r);
  }
  return host;
}

// SETs of property `prop` (id at VERS 175) to `puck`, in order.
std::vector<std::int32_t> sets_to(const std::vector<CandumpRecord>& host, std::uint8_t puck,
                                  int prop) {
  std::vector<std::int32_t> values;
  for (const CandumpRecord& r : host) {
    const auto id = decode_id(r.frame.id);
    if (id.value.group || id.value.to != puck || r.frame.dlc < 4 ||
        r.frame.data[0] != (0x80 | prop))
      continue;
    const auto p = decode_property(r.frame);
    if (p) values.push_back(p.value.value);
  }
  return values;
}

TEST(BarrettHandStartup, WakesOnlyPucksStillInMonitorMode) {
  PuckEmulatorConfig asleep;
  const auto cold = host_frames_of_start(asleep);
  PuckEmulatorConfig awake;
  awake.start_awake = true;  // newer firmware leaves monitor mode by itself
  const auto warm = host_frames_of_start(awake);
  for (std::uint8_t puck = 11; puck <= 14; ++puck) {
    EXPECT_EQ(sets_to(cold, puck, 5), std::vector<std::int32_t>{stat::kReady}) << int{puck};
    EXPECT_TRUE(sets_to(warm, puck, 5).empty()) << "SET STAT to running puck " << int{puck};
  }
}

TEST(BarrettHandStartup, TactileInitIsTactidThenNoneThenTareThenFull) {
  const auto host = host_frames_of_start({});
  for (std::uint8_t puck = 11; puck <= 14; ++puck) {
    // TACT = 106, TACTID = 107 at VERS 175.
    EXPECT_EQ(sets_to(host, puck, 106),
              (std::vector<std::int32_t>{tact::kNone, tact::kTare, tact::kFull}))
        << int{puck};
    std::size_t tactid_get = host.size(), first_tact_set = host.size();
    for (std::size_t i = 0; i < host.size(); ++i) {
      const auto id = decode_id(host[i].frame.id);
      if (id.value.group || id.value.to != puck) continue;
      if (host[i].frame.dlc == 1 && host[i].frame.data[0] == 107 && tactid_get == host.size())
        tactid_get = i;
      if (host[i].frame.data[0] == (0x80 | 106) && first_tact_set == host.size())
        first_tact_set = i;
    }
    EXPECT_LT(tactid_get, first_tact_set) << "TACTID is checked before the pad is set up";
  }
}

// Raises the stop flag when the first HI arrives, as a Ctrl-C during homing would.
struct StopOnHomeModel final : FakeHandModel {
  std::atomic<bool>* stop = nullptr;
  void home(int m) override {
    FakeHandModel::home(m);
    stop->store(true);
  }
};

TEST(BarrettHandStartup, AnInterruptedHiLeavesEveryPuckIdle) {
  for (const bool by_timeout : {false, true}) {
    std::atomic<bool> stop{false};
    StopOnHomeModel model;
    std::atomic<bool> unused{false};
    model.stop = by_timeout ? &unused : &stop;
    PuckEmulatorConfig ec;
    ec.hi_busy_polls = 1000000;  // a HI that does not finish
    PuckEmulator emulator(model, ec);
    LoopbackBus bus;
    auto port = bus.open_port("loop");
    bus.attach(emulator);
    BarrettHand hand(*port, fast_config());
    hand.set_stop_flag(&stop);
    EXPECT_THROW(hand.start(), HandStartupError);
    for (const Motor m : {Motor::F1, Motor::F2, Motor::F3, Motor::Spread})
      EXPECT_EQ(emulator.property(m, Prop::MODE), mode::kIdle) << (by_timeout ? "timeout" : "stop");
    EXPECT_GT(model.homed[0], 0);
    bus.detach(emulator);
  }
}

}  // namespace
}  // namespace fingerbench::hw
