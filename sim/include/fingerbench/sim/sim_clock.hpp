#pragma once
// core::Clock in simulated time: sleep_until(t) steps the scene's physics until its time reaches
// t (steps of dt; time = steps * dt exactly, so no drift).
#include "fingerbench/core/hand.hpp"
#include "fingerbench/sim/scene.hpp"

namespace fingerbench::sim {

class SimClock final : public core::Clock {
 public:
  explicit SimClock(Scene& scene) : scene_(scene) {}
  double now_s() override { return scene_.time_s(); }
  // Throws std::invalid_argument for a non-finite time.
  void sleep_until(double t_s) override;

 private:
  Scene& scene_;
};

}  // namespace fingerbench::sim
