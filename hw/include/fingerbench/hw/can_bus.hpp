#pragma once
// The CAN transport seen by the Puck protocol: a frame type independent of <linux/can.h>, and a
// bus interface (send, receive with a bounded wait, receive filters, error / bus-off reporting).
// Implementations: SocketCanBus (Linux raw socket, or an already-open fd carrying struct
// can_frame) and LoopbackBus (in memory, for unit tests and in-process emulators).
#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fingerbench::hw {

inline constexpr std::uint32_t kCanSffMask = 0x7FF;  // 11-bit standard identifier

struct CanFrame {
  std::uint32_t id = 0;  // 11-bit identifier (the Puck protocol uses standard frames only)
  std::uint8_t dlc = 0;  // 0..8
  std::array<std::uint8_t, 8> data{};

  std::span<const std::uint8_t> payload() const { return {data.data(), dlc}; }
  friend bool operator==(const CanFrame& a, const CanFrame& b) {
    if (a.id != b.id || a.dlc != b.dlc) return false;
    for (std::size_t i = 0; i < a.dlc && i < a.data.size(); ++i)
      if (a.data[i] != b.data[i]) return false;
    return true;
  }
};

// Builds a frame from a byte list; throws std::invalid_argument when longer than 8 bytes.
CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes);

// A frame passes when (frame.id & mask) == (id & mask); `invert` negates the test (CAN_INV_FILTER).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool invert = false;
  bool matches(std::uint32_t frame_id) const {
    return ((frame_id & mask) == (id & mask)) != invert;
  }
};
// True when `filters` is empty (no filtering) or any filter matches.
bool passes(std::span<const CanFilter> filters, std::uint32_t frame_id);

// Controller state as reported by error frames (SocketCAN) or the bus implementation.
enum class BusState : std::uint8_t { Active, Warning, Passive, BusOff };
const char* to_string(BusState s);

enum class RecvStatus : std::uint8_t {
  Frame,    // `out` holds a frame that passed the filters
  Timeout,  // nothing arrived before the timeout
  BusOff,   // the controller is bus-off (see CanBus::state())
  Closed,   // the peer or interface went away
};

// An I/O error of the transport (socket calls); the message names the call and errno text.
class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  // Queues one frame. Returns false (never blocks) when the transmit queue is full or the bus is
  // off; the caller counts it as a lost frame.
  virtual bool send(const CanFrame& frame) = 0;
  // Waits at most `timeout` for a frame that passes the filters; a zero timeout only polls.
  virtual RecvStatus receive(CanFrame& out, std::chrono::microseconds timeout) = 0;
  // Replaces the receive filters (empty = receive everything).
  virtual void set_filters(std::span<const CanFilter> filters) = 0;
  virtual BusState state() const = 0;
  // Error frames seen (SocketCAN) or injected (loopback) since construction.
  virtual std::uint64_t error_frames() const = 0;
  // Name used in candump logs ("can0", "vcan0", "loop").
  virtual const std::string& name() const = 0;
  // A note from the host about what it is doing, for a bus that logs (LoggingBus writes it as a
  // `# fingerbench` comment line): the marks a replay needs. Other buses ignore it.
  virtual void annotate(std::string_view /*mark*/) {}
  // Whether annotate() records anything (the host formats marks only then).
  virtual bool takes_marks() const { return false; }
};

}  // namespace fingerbench::hw
