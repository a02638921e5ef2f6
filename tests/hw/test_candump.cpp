// candump log format: round trip, malformed lines with their line numbers, logging a live hand
// and decoding the log back into tactile frames.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>

#include <gtest/gtest.h>

#include "fake_hand.hpp"
#include "fingerbench/hw/can_log_replay.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/loopback_bus.hpp"
#include "fingerbench/hw/puck_protocol.hpp"
#include "fingerbench/hw/tactile_protocol.hpp"

namespace fingerbench::hw {
namespace {

TEST(Candump, ParsesTheFactSheetExamples) {
  const auto a = parse_candump_line("(1436509052.249713) vcan0 044#2A366C2BBA", "t", 1);
  EXPECT_EQ(a.sec, 1436509052);
  EXPECT_EQ(a.nsec, 249713000);
  EXPECT_EQ(a.iface, "vcan0");
  EXPECT_EQ(a.frame, make_frame(0x044, {0x2A, 0x36, 0x6C, 0x2B, 0xBA}));
  const auto b = parse_candump_line("(1436509052.249713) can0 00B#9D000D000000", "t", 1);
  EXPECT_EQ(b.frame, make_frame(0x00B, {0x9D, 0x00, 0x0D, 0x00, 0x00, 0x00}));
  // '.'-separated bytes, 9-digit fraction, empty data, direction marker, remote and error frames.
  const auto c = parse_candump_line("(0000000001.000000001) can0 405#30.00 T", "t", 1);
  EXPECT_EQ(c.nsec, 1);
  EXPECT_EQ(c.frame, make_frame(0x405, {0x30, 0x00}));
  EXPECT_EQ(parse_candump_line("(1.000000) can0 405#", "t", 1).frame.dlc, 0);
  const auto r = parse_candump_line("(1.000000) can0 123#R4", "t", 1);
  EXPECT_TRUE(r.rtr);
  EXPECT_EQ(r.frame.dlc, 4);
  const auto e = parse_candump_line("(1.000000) can0 20000040#0000000000000000", "t", 1);
  EXPECT_TRUE(e.error_frame);
  EXPECT_FALSE(e.extended);
}

TEST(Candump, RoundTrip) {
  const std::string text =
      "(0000000012.345678) can0 583#8186A0809C40\n"
      "(0000000012.345700) can0 405#30\n"
      "(0000000012.345800) can0 12345678#0102\n";
  const auto records = parse_candump(text, "log");
  ASSERT_EQ(records.size(), 3u);
  std::string again;
  for (const auto& rec : records) again += format_candump(rec) + "\n";
  EXPECT_EQ(again, text);
  EXPECT_EQ(records[2].line, 3u);
  EXPECT_TRUE(records[2].extended);
}

TEST(Candump, MalformedLinesNameTheLineAndColumn) {
  const struct {
    const char* line;
    int column;
    const char* message;
  } bad[] = {
      {"1436509052.249713 can0 044#2A", 1, "expected '('"},
      {"(1436509052.249713 can0 044#2A", 31, "missing ')'"},
      {"(1436509052.2497 can0 044#2A)", 13, "6 (usec) or 9 (nsec)"},
      {"(1.000000) can0 0440#2A", 17, "3 (standard) or 8"},
      {"(1.000000) can0 G44#2A", 17, "not hex"},
      {"(1.000000) can0 0G4#2A", 18, "not hex"},
      {"(1.000000) can0 044#2A3", 23, "odd number"},
      {"(1.000000) can0 044#2AX3", 23, "data is not hex"},
      {"(1.000000) can0 044#010203040506070809", 37, "more than 8"},
      {"(1.000000) can0 044##12A", 21, "CAN FD"},
      {"(1.000000) can0 044", 17, "ID#DATA"},
      {"(1.000000) can0 800#00", 17, "above 7FF"},
      {"(1.000000) can0 044#00 X", 24, "unexpected text"},
  };
  for (const auto& b : bad) {
    const std::string text = std::string("(1.000000) can0 405#30\n\n") + b.line + "\n";
    try {
      parse_candump(text, "run.log");
      ADD_FAILURE() << "accepted: " << b.line;
    } catch (const CandumpError& e) {
      const std::string what = e.what();
      const std::string where = "run.log:3:" + std::to_string(b.column) + ": ";
      EXPECT_EQ(what.rfind(where, 0), 0u) << b.line << " -> " << what;
      EXPECT_NE(what.find(b.message), std::string::npos) << what;
    }
  }
}

TEST(Candump, CommentLinesAreSkippedAndHostMarksKept) {
  const std::string text =
      "# candump of the lab's hand\n"
      "(1.000000) can0 405#30\n"
      "   # indented comment\n"
      "# fingerbench tick t=0.5\n"
      "(1.000100) can0 405#30\n";
  const CandumpLog log = parse_candump_log(text, "c.log");
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(log.records[1].line, 5u);
  ASSERT_EQ(log.marks.size(), 1u);
  EXPECT_EQ(log.marks[0].line, 4u);
  EXPECT_EQ(log.marks[0].text, "tick t=0.5");
  EXPECT_EQ(parse_candump(text, "c.log").size(), 2u);
}

TEST(Candump, TimestampGoingBackwardsIsAnErrorNamingTheLine) {
  const std::string text =
      "(1.000000) can0 405#30\n(1.000200) can0 405#30\n(1.000100) can0 405#30\n";
  try {
    parse_candump(text, "back.log");
    FAIL() << "accepted a timestamp going backwards";
  } catch (const CandumpError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("back.log:3:2: ", 0), 0u) << what;
    EXPECT_NE(what.find("backwards"), std::string::npos) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
  }
  // Equal stamps (a coarse clock) are not backwards.
  EXPECT_EQ(parse_candump("(1.000000) can0 405#30\n(1.000000) can0 405#30\n", "eq").size(), 2u);
}

TEST(Candump, TimestampCoarserThanAMicrosecondAsADoubleIsRefused) {
  // 2^33 s: a double's spacing there is 2^-19 s = 1.9 us; today's epoch (2^30.7 s) spaces 0.24 us.
  EXPECT_NO_THROW(parse_candump_line("(1436509052.249713) can0 405#30", "t", 1));
  EXPECT_NO_THROW(parse_candump_line("(4294967296.000001) can0 405#30", "t", 1));
  try {
    parse_candump_line("(8589934592.000001) can0 405#30", "t.log", 7);
    FAIL() << "accepted a timestamp a double cannot hold to 1 us";
  } catch (const CandumpError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("t.log:7:2: ", 0), 0u) << what;
    EXPECT_NE(what.find("coarser than 1 us"), std::string::npos) << what;
  }
}

// Hand-built logs of read cycles: the host's GET P to group 5, then the pads' FULL frames.
class CycleLog {
 public:
  // A read cycle at `t` s: F1's pad with cell 0 at `raw`, all five frames but those in `skip`.
  void cycle(double t, std::uint16_t raw, std::initializer_list<int> skip = {}) {
    line(t, encode_get(host_to_group(kHandGroup), 48));
    for (int seq = 0; seq < kFullFramesPerPad; ++seq) {
      if (std::find(skip.begin(), skip.end(), seq) != skip.end()) continue;
      full(t, 11, seq, raw);
    }
  }
  void full(double t, std::uint8_t puck, int seq, std::uint16_t raw) {
    TactileFullFrame f;
    f.puck = puck;
    f.seq = static_cast<std::uint8_t>(seq);
    f.raw[0] = raw;
    line(t + 0.0001 * (seq + 1), encode_tactile_full(f));
  }
  void line(double t, const CanFrame& frame) {
    CandumpRecord r;
    const auto us = static_cast<std::int64_t>(std::llround(t * 1e6));
    r.sec = us / 1000000;
    r.nsec = (us % 1000000) * 1000;
    r.iface = "can0";
    r.raw_id = frame.id;
    r.frame = frame;
    text += format_candump(r) + "\n";
  }
  DecodedCanLog decode() const {
    return decode_can_log(parse_candump(text, "cycles.log"), "cycles.log");
  }
  std::string text;
};

TEST(CanLogDecode, PadFramesAreNeverStitchedFromTwoCycles) {
  CycleLog log;
  log.cycle(1.0, 256);                  // complete: 10 kPa in cell 0
  log.cycle(1.0 + 1 / 30.0, 512, {4});  // the last frame missing
  log.cycle(1.0 + 2 / 30.0, 768, {0});  // the first missing: with the one before, a whole pad
  log.cycle(1.0 + 3 / 30.0, 1024);
  const DecodedCanLog d = log.decode();
  EXPECT_EQ(d.cycles, 4u);
  EXPECT_EQ(d.incomplete_cycles, 2u);
  ASSERT_EQ(d.tactile.frames.size(), 2u);
  EXPECT_EQ(d.tactile.frames[0].pressures_kpa[0], 10.0);
  EXPECT_EQ(d.tactile.frames[1].pressures_kpa[0], 40.0);
  EXPECT_EQ(d.tactile.frames[1].time_s, parse_candump(log.text, "x")[16].time_s());
}

TEST(CanLogDecode, AStrayFrameOfAnUnusedPadDoesNotFailTheLog) {
  CycleLog log;
  log.cycle(1.0, 256);
  log.full(1.01, 14, 2, 100);  // one FULL frame of the palm (puck 14), whose pad is not read
  log.cycle(1.0 + 1 / 30.0, 512);
  const DecodedCanLog d = log.decode();
  EXPECT_EQ(d.stray_frames, 1u);
  EXPECT_EQ(d.incomplete_cycles, 0u);
  ASSERT_EQ(d.tactile.frames.size(), 2u);
  EXPECT_EQ(d.tactile.frames[1].pressures_kpa[0], 20.0);
}

TEST(CanLogDecode, AGapOfMoreThanTenCyclesIsAWarningWithTheLine) {
  CycleLog log;
  log.cycle(1.0, 256);
  log.cycle(1.0 + 10 / 30.0, 256);  // exactly 10 periods: no warning
  log.cycle(1.0 + 21 / 30.0, 256);  // 11 periods after the one before
  const DecodedCanLog d = log.decode();
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_EQ(d.warnings[0].rfind("cycles.log:13:2: warning: ", 0), 0u) << d.warnings[0];
  EXPECT_NE(d.warnings[0].find("line 7"), std::string::npos) << d.warnings[0];
  EXPECT_EQ(d.tactile.frames.size(), 3u);
}

TEST(Candump, LoggedHandRunDecodesBackToItsTactileFrames) {
  testing::FakeHandModel model;
  PuckEmulator emulator(model);
  LoopbackBus bus;
  auto port = bus.open_port("can0");
  bus.attach(emulator);
  std::ostringstream log;
  std::int64_t fake_ns = 1'000'000'000;
  LoggingBus logging(*port, log, [&] { return std::chrono::nanoseconds(fake_ns += 1000); });
  BarrettHand hand(logging, testing::fast_config());
  hand.start();
  std::vector<std::vector<double>> published;
  for (int cycle = 0; cycle < 3; ++cycle) {
    model.kpa[static_cast<std::size_t>(cycle)][5] = 10.0 * (cycle + 1);  // 10, 20, 30 kPa
    hand.read_cycle(cycle / 30.0);
    published.push_back(hand.tactile().pressures_kpa);
    hand.command_positions({1000 * cycle, 0, 0, 0});
    hand.command_cycle();
  }
  bus.detach(emulator);
  const auto records = parse_candump(log.str(), "hand.log");
  const DecodedCanLog decoded = decode_can_log(records, "hand.log");
  // The FULL reading that SET TACT triggers at start-up is before the first read cycle: it is
  // not a frame of the log.
  ASSERT_EQ(decoded.tactile.frames.size(), published.size());
  EXPECT_EQ(decoded.cycles, published.size());
  for (std::size_t i = 0; i < published.size(); ++i)
    EXPECT_EQ(decoded.tactile.frames[i].pressures_kpa, published[i]) << "frame " << i;
  ASSERT_EQ(decoded.commanded.size(), 3u);
  EXPECT_EQ(decoded.commanded[2][0], 2000);
}

TEST(Candump, CorruptHandFrameInLogIsAnError) {
  const std::string text =
      "(1.000000) can0 569#0000000000000000\n(1.000100) can0 569#7000000000000000\n";
  const auto records = parse_candump(text, "bad.log");
  try {
    decode_can_log(records, "bad.log");
    FAIL() << "accepted a FULL frame with sequence 7";
  } catch (const CandumpError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.log:2:17: 569#"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sequence"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fingerbench::hw
