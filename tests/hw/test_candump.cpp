// candump log format: round trip, malformed lines with their line numbers, logging a live hand
// and decoding the log back into tactile frames.
#include <sstream>

#include <gtest/gtest.h>

#include "fake_hand.hpp"
#include "fingerbench/hw/can_log_replay.hpp"
#include "fingerbench/hw/candump.hpp"
#include "fingerbench/hw/loopback_bus.hpp"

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

TEST(Candump, MalformedLinesNameTheLine) {
  const struct {
    const char* line;
    const char* message;
  } bad[] = {
      {"1436509052.249713 can0 044#2A", "expected '('"},
      {"(1436509052.249713 can0 044#2A", "missing ')'"},
      {"(1436509052.2497 can0 044#2A)", "6 (usec) or 9 (nsec)"},
      {"(1.000000) can0 0440#2A", "3 (standard) or 8"},
      {"(1.000000) can0 G44#2A", "not hex"},
      {"(1.000000) can0 044#2A3", "odd number"},
      {"(1.000000) can0 044#010203040506070809", "more than 8"},
      {"(1.000000) can0 044##12A", "CAN FD"},
      {"(1.000000) can0 044", "ID#DATA"},
      {"(1.000000) can0 800#00", "above 7FF"},
      {"(1.000000) can0 044#00 X", "unexpected text"},
  };
  for (const auto& b : bad) {
    const std::string text = std::string("(1.000000) can0 405#30\n\n") + b.line + "\n";
    try {
      parse_candump(text, "run.log");
      ADD_FAILURE() << "accepted: " << b.line;
    } catch (const CandumpError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("run.log:3: ", 0), 0u) << what;
      EXPECT_NE(what.find(b.message), std::string::npos) << what;
    }
  }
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
  // start() drains the FULL reading that SET TACT triggers: it is in the log as frame 0.
  ASSERT_EQ(decoded.tactile.frames.size(), published.size() + 1);
  for (std::size_t i = 0; i < published.size(); ++i)
    EXPECT_EQ(decoded.tactile.frames[i + 1].pressures_kpa, published[i]) << "frame " << i;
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
    EXPECT_NE(std::string(e.what()).find("bad.log:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sequence"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fingerbench::hw
