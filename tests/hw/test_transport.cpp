// The SocketCAN read/write path over socketpair(AF_UNIX, SOCK_SEQPACKET) carrying struct
// can_frame, error frames -> bus state, and the in-memory loopback bus.
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include <gtest/gtest.h>

#include "fingerbench/hw/loopback_bus.hpp"
#include "fingerbench/hw/socketcan_bus.hpp"

namespace fingerbench::hw {
namespace {

using std::chrono::microseconds;

struct Pair {
  int peer = -1;  // raw end the test writes/reads struct can_frame on
  SocketCanBus bus;
  static Pair make() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) throw std::runtime_error("socketpair");
    return Pair{fds[1], SocketCanBus::from_fd(fds[0], "pair0")};
  }
  ~Pair() {
    if (peer >= 0) ::close(peer);
  }
  void write_raw(const can_frame& f) const {
    ASSERT_EQ(::write(peer, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  }
};

can_frame raw_frame(canid_t id, std::initializer_list<std::uint8_t> bytes) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}

TEST(SocketCanPair, SendWritesStructCanFrame) {
  Pair p = Pair::make();
  ASSERT_TRUE(p.bus.send(make_frame(0x00B, {0x85, 0x00, 0x02, 0x00})));
  can_frame got{};
  ASSERT_EQ(::read(p.peer, &got, sizeof got), static_cast<ssize_t>(sizeof got));
  EXPECT_EQ(got.can_id, 0x00Bu);
  EXPECT_EQ(got.len, 4);
  EXPECT_EQ(got.data[0], 0x85);
  EXPECT_EQ(got.data[2], 0x02);
}

TEST(SocketCanPair, ReceiveReadsFramesAndTimesOut) {
  Pair p = Pair::make();
  CanFrame out;
  EXPECT_EQ(p.bus.receive(out, microseconds(2000)), RecvStatus::Timeout);
  p.write_raw(raw_frame(0x583, {0x81, 0x86, 0xA0, 0x80, 0x9C, 0x40}));
  ASSERT_EQ(p.bus.receive(out, microseconds(100000)), RecvStatus::Frame);
  EXPECT_EQ(out, make_frame(0x583, {0x81, 0x86, 0xA0, 0x80, 0x9C, 0x40}));
}

TEST(SocketCanPair, SoftwareFiltersAndIgnoredFrames) {
  Pair p = Pair::make();
  // libbarrett's filter: drop frames whose FROM field is the host.
  const CanFilter not_from_host{0x000, 0x3E0, true};
  p.bus.set_filters({&not_from_host, 1});
  p.write_raw(raw_frame(0x405, {0x30}));                  // from host: dropped
  p.write_raw(raw_frame(0x12345678 | CAN_EFF_FLAG, {}));  // extended: ignored
  p.write_raw(raw_frame(0x566, {0x88, 0x00, 0x03, 0x00}));
  CanFrame out;
  ASSERT_EQ(p.bus.receive(out, microseconds(100000)), RecvStatus::Frame);
  EXPECT_EQ(out.id, 0x566u);
  EXPECT_EQ(p.bus.ignored_frames(), 1u);
}

// Records that do not count (here: frames the filters drop) must not hold receive() past its
// timeout, however many keep arriving: with a zero timeout it gives up after the first one and
// leaves the rest queued (reading them all first would be unbounded under a flood).
TEST(SocketCanPair, ReceiveStopsAtItsDeadlineAmidFramesThatDoNotCount) {
  Pair p = Pair::make();
  const std::array<CanFilter, 1> only_0x123 = {CanFilter{0x123, kCanSffMask, false}};
  p.bus.set_filters(only_0x123);
  for (int i = 0; i < 50; ++i) p.write_raw(raw_frame(0x321, {static_cast<std::uint8_t>(i)}));
  CanFrame out;
  EXPECT_EQ(p.bus.receive(out, microseconds(0)), RecvStatus::Timeout);
  p.bus.set_filters({});
  ASSERT_EQ(p.bus.receive(out, microseconds(0)), RecvStatus::Frame);
  EXPECT_EQ(out.id, 0x321u);
  EXPECT_GT(out.data[0], 0);  // the first one was consumed by the filtered receive
}

TEST(SocketCanPair, ErrorFramesReportBusOffAndRestart) {
  Pair p = Pair::make();
  can_frame passive =
      raw_frame(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 0, 0});
  p.write_raw(passive);
  CanFrame out;
  EXPECT_EQ(p.bus.receive(out, microseconds(2000)), RecvStatus::Timeout);
  EXPECT_EQ(p.bus.state(), BusState::Passive);
  p.write_raw(raw_frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(p.bus.receive(out, microseconds(100000)), RecvStatus::BusOff);
  EXPECT_EQ(p.bus.state(), BusState::BusOff);
  p.write_raw(raw_frame(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {0, 0, 0, 0, 0, 0, 0, 0}));
  p.write_raw(raw_frame(0x566, {0x88, 0x00, 0x03, 0x00}));
  EXPECT_EQ(p.bus.receive(out, microseconds(100000)), RecvStatus::Frame);
  EXPECT_EQ(p.bus.state(), BusState::Active);
  EXPECT_EQ(p.bus.error_frames(), 3u);
}

TEST(SocketCanPair, PeerCloseIsReported) {
  Pair p = Pair::make();
  ::close(p.peer);
  p.peer = -1;
  CanFrame out;
  EXPECT_EQ(p.bus.receive(out, microseconds(100000)), RecvStatus::Closed);
}

TEST(SocketCan, RealInterfaceOrClearReason) {
  // This machine's kernel may lack CAN entirely; the constructor must then say so.
  try {
    SocketCanBus bus("vcan0");
    SUCCEED() << "vcan0 present";
  } catch (const CanError& e) {
    const std::string what = e.what();
    if (what.find("socket(PF_CAN") != std::string::npos) {
      EXPECT_NE(what.find("no CAN support"), std::string::npos) << what;
      GTEST_SKIP() << "kernel without CAN: " << what;
    }
    EXPECT_NE(what.find("vcan0"), std::string::npos) << what;
  }
}

TEST(Loopback, PortsHearEachOtherNotThemselves) {
  LoopbackBus bus;
  auto a = bus.open_port("a");
  auto b = bus.open_port("b");
  ASSERT_TRUE(a->send(make_frame(0x405, {0x30})));
  CanFrame out;
  EXPECT_EQ(a->receive(out, microseconds(0)), RecvStatus::Timeout);
  ASSERT_EQ(b->receive(out, microseconds(0)), RecvStatus::Frame);
  EXPECT_EQ(out, make_frame(0x405, {0x30}));
}

struct EchoPuck final : CanResponder {
  int heard = 0;
  void on_frame(const CanFrame& f, FrameSink& out) override {
    ++heard;
    if (f.id == 0x405 && f.dlc == 1) out.emit(make_frame(0x583, {0x81, 0x86, 0xA0}));
  }
};

TEST(Loopback, RespondersAnswerSynchronouslyAndBusOffStopsTraffic) {
  LoopbackBus bus;
  EchoPuck puck;
  bus.attach(puck);
  auto host = bus.open_port("host");
  const CanFilter only_group3{0x403, 0x41F, false};
  host->set_filters({&only_group3, 1});
  ASSERT_TRUE(host->send(make_frame(0x405, {0x30})));
  CanFrame out;
  ASSERT_EQ(host->receive(out, microseconds(0)), RecvStatus::Frame);
  EXPECT_EQ(out.id, 0x583u);
  bus.set_state(BusState::BusOff);
  EXPECT_FALSE(host->send(make_frame(0x405, {0x30})));
  EXPECT_EQ(host->receive(out, microseconds(0)), RecvStatus::BusOff);
  EXPECT_EQ(puck.heard, 1);
  bus.detach(puck);
}

}  // namespace
}  // namespace fingerbench::hw
