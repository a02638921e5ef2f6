#pragma once
// Linux SocketCAN transport: a non-blocking CAN_RAW socket bound to one interface, waits with
// ppoll (no busy waiting), kernel receive filters (CAN_RAW_FILTER) and error frames
// (CAN_RAW_ERR_FILTER) turned into a bus state. The fd constructor takes any descriptor that
// carries whole `struct can_frame` records (e.g. socketpair(AF_UNIX, SOCK_SEQPACKET)) so the
// read/write path can be tested on a kernel without CAN; filters are then applied in software.
#include <cstdint>
#include <string>
#include <vector>

#include "fingerbench/hw/can_bus.hpp"

namespace fingerbench::hw {

class SocketCanBus final : public CanBus {
 public:
  // Opens and binds a raw socket on `interface` ("can0", "vcan0"). Throws CanError naming the
  // failing call; on a kernel without CAN (EAFNOSUPPORT) the message says so explicitly.
  explicit SocketCanBus(const std::string& interface);
  // Adopts `fd` (takes ownership, sets O_NONBLOCK); `name` is used in logs.
  static SocketCanBus from_fd(int fd, std::string name);

  SocketCanBus(SocketCanBus&& other) noexcept;
  SocketCanBus& operator=(SocketCanBus&&) = delete;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  ~SocketCanBus() override;

  bool send(const CanFrame& frame) override;
  RecvStatus receive(CanFrame& out, std::chrono::microseconds timeout) override;
  void set_filters(std::span<const CanFilter> filters) override;
  BusState state() const override { return state_; }
  std::uint64_t error_frames() const override { return error_frames_; }
  const std::string& name() const override { return name_; }

  // Records of the wrong size, extended or RTR frames: dropped, counted.
  std::uint64_t ignored_frames() const { return ignored_frames_; }
  int fd() const { return fd_; }

 private:
  SocketCanBus(int fd, std::string name, bool kernel_can);
  // Applies one error frame's class bits to state_. Returns true when it reports bus-off.
  bool apply_error_frame(std::uint32_t can_id, const std::uint8_t* data);

  int fd_ = -1;
  std::string name_;
  bool kernel_can_ = false;  // a real CAN_RAW socket (kernel filters available)
  std::vector<CanFilter> filters_;
  BusState state_ = BusState::Active;
  std::uint64_t error_frames_ = 0;
  std::uint64_t ignored_frames_ = 0;
};

}  // namespace fingerbench::hw
