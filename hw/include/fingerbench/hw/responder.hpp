#pragma once
// How something that answers on a CAN bus (a scripted fake puck set in a test, the simulator-
// driven puck emulator) plugs in: it implements CanResponder. On a LoopbackBus it is attached and
// called synchronously; on any other bus (SocketCAN, vcan under qemu) serve() pumps it.
#include <chrono>

#include "fingerbench/hw/can_bus.hpp"

namespace fingerbench::hw {

// Where a responder puts its answers.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void emit(const CanFrame& frame) = 0;
};

class CanResponder {
 public:
  virtual ~CanResponder() = default;
  // Called for every frame on the bus that the responder did not send itself.
  virtual void on_frame(const CanFrame& frame, FrameSink& out) = 0;
};

// Receives one frame from `bus` (waiting at most `timeout`) and hands it to `r`, whose answers
// are sent on the same bus. Returns the receive status (Frame when one was handled).
RecvStatus serve_once(CanBus& bus, CanResponder& r, std::chrono::microseconds timeout);

}  // namespace fingerbench::hw
