#include "fingerbench/hw/loopback_bus.hpp"

#include <algorithm>
#include <functional>

namespace fingerbench::hw {

class LoopbackBus::Port final : public CanBus {
 public:
  Port(LoopbackBus& bus, std::string name) : bus_(bus), name_(std::move(name)) {}
  ~Port() override { bus_.unregister(this); }

  bool send(const CanFrame& frame) override {
    if (frame.dlc > 8 || bus_.state() == BusState::BusOff) return false;
    bus_.deliver(frame, this);
    return true;
  }

  RecvStatus receive(CanFrame& out, std::chrono::microseconds timeout) override {
    std::unique_lock lock(bus_.mutex_);
    const auto ready = [&] { return !queue_.empty() || bus_.state_ == BusState::BusOff; };
    if (!bus_.arrived_.wait_for(lock, timeout, ready)) return RecvStatus::Timeout;
    if (bus_.state_ == BusState::BusOff) return RecvStatus::BusOff;
    out = queue_.front();
    queue_.pop_front();
    return RecvStatus::Frame;
  }

  void set_filters(std::span<const CanFilter> filters) override {
    std::lock_guard lock(bus_.mutex_);
    filters_.assign(filters.begin(), filters.end());
  }
  BusState state() const override { return bus_.state(); }
  std::uint64_t error_frames() const override {
    std::lock_guard lock(bus_.mutex_);
    return bus_.error_events_;
  }
  const std::string& name() const override { return name_; }

  // Called with the bus mutex held.
  void enqueue(const CanFrame& f, std::size_t capacity) {
    if (!passes(filters_, f.id)) return;
    if (queue_.size() >= capacity) return;  // receive overrun: the frame is lost, as on a real bus
    queue_.push_back(f);
  }

 private:
  LoopbackBus& bus_;
  std::string name_;
  std::vector<CanFilter> filters_;
  std::deque<CanFrame> queue_;
};

namespace {
// Answers of a responder go to the bus as if sent by a node that is not any port.
class BusSink final : public FrameSink {
 public:
  explicit BusSink(std::function<void(const CanFrame&)> emit) : emit_(std::move(emit)) {}
  void emit(const CanFrame& f) override { emit_(f); }

 private:
  std::function<void(const CanFrame&)> emit_;
};
}  // namespace

LoopbackBus::~LoopbackBus() = default;

std::unique_ptr<CanBus> LoopbackBus::open_port(std::string name) {
  auto port = std::make_unique<Port>(*this, std::move(name));
  std::lock_guard lock(mutex_);
  ports_.push_back(port.get());
  return port;
}

void LoopbackBus::unregister(Port* p) {
  std::lock_guard lock(mutex_);
  ports_.erase(std::remove(ports_.begin(), ports_.end(), p), ports_.end());
}

void LoopbackBus::attach(CanResponder& r) {
  std::lock_guard lock(mutex_);
  responders_.push_back(&r);
}

void LoopbackBus::detach(CanResponder& r) {
  std::lock_guard lock(mutex_);
  responders_.erase(std::remove(responders_.begin(), responders_.end(), &r), responders_.end());
}

void LoopbackBus::set_state(BusState s) {
  {
    std::lock_guard lock(mutex_);
    if (s != state_) ++error_events_;
    state_ = s;
  }
  arrived_.notify_all();
}

BusState LoopbackBus::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

std::uint64_t LoopbackBus::frames_carried() const {
  std::lock_guard lock(mutex_);
  return carried_;
}

void LoopbackBus::deliver(const CanFrame& frame, const Port* from) {
  std::vector<CanResponder*> responders;
  {
    std::lock_guard lock(mutex_);
    if (state_ == BusState::BusOff) return;
    ++carried_;
    for (Port* p : ports_)
      if (p != from) p->enqueue(frame, capacity_);
    // Only frames from ports reach responders: a responder never hears itself or other
    // responders (fake pucks do not talk to each other).
    if (from != nullptr) responders = responders_;
  }
  arrived_.notify_all();
  // Outside the lock: responders answer through deliver() again.
  BusSink sink([this](const CanFrame& f) { deliver(f, nullptr); });
  for (CanResponder* r : responders) r->on_frame(frame, sink);
}

RecvStatus serve_once(CanBus& bus, CanResponder& r, std::chrono::microseconds timeout) {
  CanFrame in;
  const RecvStatus s = bus.receive(in, timeout);
  if (s != RecvStatus::Frame) return s;
  BusSink sink([&bus](const CanFrame& f) { bus.send(f); });
  r.on_frame(in, sink);
  return s;
}

}  // namespace fingerbench::hw
