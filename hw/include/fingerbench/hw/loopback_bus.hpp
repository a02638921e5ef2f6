#pragma once
// An in-memory CAN bus: any number of ports (each a CanBus) and synchronous responders (fake
// pucks, an in-process emulator). A frame sent on one port reaches every other port (through its
// filters) and every responder, like a real bus where a node does not hear its own frames.
// Responders answer inside send(), so single-threaded tests are deterministic; ports are
// thread-safe and wait on a condition variable, so a threaded emulator can share the bus too.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fingerbench/hw/can_bus.hpp"
#include "fingerbench/hw/responder.hpp"

namespace fingerbench::hw {

class LoopbackBus {
 public:
  explicit LoopbackBus(std::size_t queue_capacity = 4096) : capacity_(queue_capacity) {}
  LoopbackBus(const LoopbackBus&) = delete;
  LoopbackBus& operator=(const LoopbackBus&) = delete;
  ~LoopbackBus();

  // A new port; it must not outlive the bus.
  std::unique_ptr<CanBus> open_port(std::string name = "loop");
  // `r` hears every frame sent on any port and may answer; it must outlive the bus or be detached.
  void attach(CanResponder& r);
  void detach(CanResponder& r);
  // Fault injection: BusOff makes every port's send fail and receive report BusOff.
  void set_state(BusState s);
  BusState state() const;
  // Frames carried so far (sent by ports and emitted by responders).
  std::uint64_t frames_carried() const;

 private:
  class Port;
  friend class Port;
  void deliver(const CanFrame& frame, const Port* from);
  void unregister(Port* p);

  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::size_t capacity_;
  std::vector<Port*> ports_;
  std::vector<CanResponder*> responders_;
  BusState state_ = BusState::Active;
  std::uint64_t carried_ = 0;
  std::uint64_t error_events_ = 0;
};

}  // namespace fingerbench::hw
