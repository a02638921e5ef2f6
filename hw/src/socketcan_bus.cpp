#include "fingerbench/hw/socketcan_bus.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace fingerbench::hw {
namespace {

[[noreturn]] void throw_errno(const std::string& what, int err) {
  std::string msg = what + ": " + std::strerror(err);
  if (err == EAFNOSUPPORT)
    msg +=
        " (this kernel has no CAN support: load the can, can-raw and vcan modules, or run the "
        "test under qemu as in shared/reference/kernel-can-under-qemu.md)";
  throw CanError(msg);
}

timespec to_timespec(std::chrono::microseconds us) {
  const auto count = us.count() < 0 ? 0 : us.count();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(count / 1000000);
  ts.tv_nsec = static_cast<long>((count % 1000000) * 1000);
  return ts;
}

}  // namespace

SocketCanBus::SocketCanBus(int fd, std::string name, bool kernel_can)
    : fd_(fd), name_(std::move(name)), kernel_can_(kernel_can) {}

SocketCanBus::SocketCanBus(const std::string& interface) : name_(interface), kernel_can_(true) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw CanError("SocketCanBus: invalid interface name '" + interface + "'");
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) throw_errno("socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno);
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    const int err = errno;
    ::close(fd_);
    throw_errno("if_nametoindex(" + interface + ")", err);
  }
  // Bus-off, controller state changes and restarts arrive as error frames; without this filter
  // the kernel drops them and a bus-off would look like silence.
  const can_err_mask_t err_mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    const int err = errno;
    ::close(fd_);
    throw_errno("setsockopt(CAN_RAW_ERR_FILTER)", err);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd_);
    throw_errno("bind(" + interface + ")", err);
  }
}

SocketCanBus SocketCanBus::from_fd(int fd, std::string name) {
  if (fd < 0) throw CanError("SocketCanBus::from_fd: invalid descriptor");
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0)
    throw_errno("fcntl(O_NONBLOCK)", errno);
  return SocketCanBus(fd, std::move(name), false);
}

SocketCanBus::SocketCanBus(SocketCanBus&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      name_(std::move(other.name_)),
      kernel_can_(other.kernel_can_),
      filters_(std::move(other.filters_)),
      state_(other.state_),
      error_frames_(other.error_frames_),
      ignored_frames_(other.ignored_frames_) {}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanBus::send(const CanFrame& frame) {
  if (frame.dlc > CAN_MAX_DLEN) return false;
  can_frame raw{};
  raw.can_id = frame.id & CAN_SFF_MASK;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.dlc);
  for (;;) {
    const ssize_t n = ::write(fd_, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(sizeof raw)) return true;
    if (n < 0 && errno == EINTR) continue;
    // EAGAIN/ENOBUFS: transmit queue full; ENETDOWN: interface down or bus-off. Never wait.
    return false;
  }
}

bool SocketCanBus::apply_error_frame(std::uint32_t can_id, const std::uint8_t* data) {
  ++error_frames_;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    state_ = BusState::BusOff;
    return true;
  }
  if ((can_id & CAN_ERR_RESTARTED) != 0) state_ = BusState::Active;
  if ((can_id & CAN_ERR_CRTL) != 0) {
    const std::uint8_t ctrl = data[1];
    if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0)
      state_ = BusState::Passive;
    else if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0)
      state_ = BusState::Warning;
    else if ((ctrl & CAN_ERR_CRTL_ACTIVE) != 0)
      state_ = BusState::Active;
  }
  return false;
}

RecvStatus SocketCanBus::receive(CanFrame& out, std::chrono::microseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  // Records that do not count (error frames short of bus-off, extended/RTR frames, records of the
  // wrong size, frames the software filters drop) go round the loop again; the deadline is checked
  // after each of them, so a flood of such records cannot hold the caller past its timeout.
  const auto expired = [&] { return Clock::now() >= deadline; };
  for (;;) {
    can_frame raw{};
    const ssize_t n = ::read(fd_, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(sizeof raw)) {
      if ((raw.can_id & CAN_ERR_FLAG) != 0) {
        if (apply_error_frame(raw.can_id, raw.data)) return RecvStatus::BusOff;
        if (expired()) return RecvStatus::Timeout;
        continue;
      }
      if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0 || raw.len > CAN_MAX_DLEN) {
        ++ignored_frames_;
        if (expired()) return RecvStatus::Timeout;
        continue;
      }
      CanFrame f;
      f.id = raw.can_id & CAN_SFF_MASK;
      f.dlc = raw.len;
      std::memcpy(f.data.data(), raw.data, raw.len);
      // Kernel filters already ran on a CAN_RAW socket; repeat them here for fd transports.
      if (!passes(filters_, f.id)) {
        if (expired()) return RecvStatus::Timeout;
        continue;
      }
      out = f;
      return RecvStatus::Frame;
    }
    if (n == 0) return RecvStatus::Closed;  // SEQPACKET peer closed
    if (n > 0) {
      ++ignored_frames_;  // a record of the wrong size
      if (expired()) return RecvStatus::Timeout;
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      if (errno == ENETDOWN) return RecvStatus::Closed;
      throw_errno("read(" + name_ + ")", errno);
    }
    const auto remaining =
        std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    if (remaining.count() <= 0) return RecvStatus::Timeout;
    pollfd pfd{fd_, POLLIN, 0};
    const timespec ts = to_timespec(remaining);
    const int r = ::ppoll(&pfd, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) throw_errno("ppoll(" + name_ + ")", errno);
    if (r > 0 && (pfd.revents & (POLLERR | POLLNVAL)) != 0) return RecvStatus::Closed;
    if (r > 0 && (pfd.revents & POLLHUP) != 0 && (pfd.revents & POLLIN) == 0)
      return RecvStatus::Closed;
  }
}

void SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  filters_.assign(filters.begin(), filters.end());
  if (!kernel_can_) return;
  std::vector<can_filter> raw;
  raw.reserve(filters.size());
  for (const CanFilter& f : filters) {
    can_filter r{};
    r.can_id = (f.id & CAN_SFF_MASK) | (f.invert ? CAN_INV_FILTER : 0U);
    // Include EFF/RTR in the mask so only standard data frames match, as the protocol expects.
    r.can_mask = (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    raw.push_back(r);
  }
  // A zero-length CAN_RAW_FILTER means "receive nothing"; our empty list means "everything".
  if (raw.empty()) raw.push_back(can_filter{0, 0});
  const auto len = static_cast<socklen_t>(raw.size() * sizeof(can_filter));
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.data(), len) != 0)
    throw_errno("setsockopt(CAN_RAW_FILTER)", errno);
}

}  // namespace fingerbench::hw
