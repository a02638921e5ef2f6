#pragma once
// The bus between a host (BarrettHand) and the puck emulator in one thread, in lock-step: over a
// LoopbackBus the emulator answers inside send(); over a socketpair or a kernel interface (vcan)
// the emulator's socket is pumped until it has handled every frame the host sent, before the host
// waits for replies and before the caller steps the physics. So a run is deterministic on every
// transport, and nothing here waits longer than a bound.
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "fingerbench/hw/loopback_bus.hpp"
#include "fingerbench/hw/puck_emulator.hpp"
#include "fingerbench/hw/socketcan_bus.hpp"

namespace fingerbench::hw::testing {

enum class Link { Loopback, SocketPair, Kernel };

class EmulatedLink {
 public:
  // `iface` is used for Link::Kernel only (e.g. "vcan0").
  EmulatedLink(Link link, PuckEmulator& emulator, const std::string& iface = "")
      : emulator_(emulator), host_view_(*this) {
    if (link == Link::Loopback) {
      loop_ = std::make_unique<LoopbackBus>();
      loop_->attach(emulator);
      emulator.set_bus_off_hook([this] { loop_->set_state(BusState::BusOff); });
      port_ = loop_->open_port("loop");
      return;
    }
    if (link == Link::SocketPair) {
      int fds[2];
      if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0)
        throw std::runtime_error("socketpair failed");
      host_.emplace(SocketCanBus::from_fd(fds[0], "pair-host"));
      device_.emplace(SocketCanBus::from_fd(fds[1], "pair-emu"));
    } else {
      host_.emplace(iface);
      device_.emplace(iface);
    }
    emulator.set_bus_off_hook([this] { send_bus_off_error_frame(*device_); });
  }
  ~EmulatedLink() {
    emulator_.set_bus_off_hook({});
    if (loop_) loop_->detach(emulator_);
  }
  EmulatedLink(const EmulatedLink&) = delete;
  EmulatedLink& operator=(const EmulatedLink&) = delete;

  CanBus& host() { return port_ ? *port_ : static_cast<CanBus&>(host_view_); }
  // Lets the emulator handle every frame the host has sent so far (bounded: 2 s).
  void settle() {
    if (!device_) return;
    const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (emulator_.frames_handled() < host_view_.sent && std::chrono::steady_clock::now() < limit)
      emulator_.serve(*device_, std::chrono::microseconds(1000));
    while (emulator_.serve(*device_, std::chrono::microseconds(0)) == RecvStatus::Frame) {
    }
  }

 private:
  // The host's socket, settling the emulator before every receive.
  class HostView final : public CanBus {
   public:
    explicit HostView(EmulatedLink& link) : link_(link) {}
    bool send(const CanFrame& f) override {
      const bool ok = link_.host_->send(f);
      if (ok) ++sent;
      return ok;
    }
    // While the emulator holds delayed frames, waits in short slices so that they leave on time.
    RecvStatus receive(CanFrame& out, std::chrono::microseconds timeout) override {
      using Clock = std::chrono::steady_clock;
      const auto deadline = Clock::now() + timeout;
      for (;;) {
        link_.settle();
        auto wait = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
        if (wait.count() < 0) wait = std::chrono::microseconds(0);
        if (link_.emulator_.frames_held() > 0)
          wait = std::min(wait, std::chrono::microseconds(500));
        const RecvStatus s = link_.host_->receive(out, wait);
        if (s != RecvStatus::Timeout || Clock::now() >= deadline) return s;
      }
    }
    void set_filters(std::span<const CanFilter> f) override { link_.host_->set_filters(f); }
    BusState state() const override { return link_.host_->state(); }
    std::uint64_t error_frames() const override { return link_.host_->error_frames(); }
    const std::string& name() const override { return link_.host_->name(); }
    std::uint64_t sent = 0;

   private:
    EmulatedLink& link_;
  };

  PuckEmulator& emulator_;
  std::unique_ptr<LoopbackBus> loop_;
  std::unique_ptr<CanBus> port_;
  std::optional<SocketCanBus> host_;
  std::optional<SocketCanBus> device_;
  HostView host_view_;
};

}  // namespace fingerbench::hw::testing
