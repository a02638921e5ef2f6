// One physics step (Scene::step: hand drives, Bullet stepSimulation, contact sweep, TorqueSwitch)
// with the hand holding the catalogue's tin, plastic ball and box with lead ball, lifted 30 mm,
// at 240 Hz. Reports us per step and, separately, the share spent inside stepSimulation.
//   cmake --build BUILD --target bench_sim_step && BUILD/bench/bench_sim_step
#include <benchmark/benchmark.h>

#include <string>

#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/scene.hpp"

namespace {

using fingerbench::sim::Scene;
using fingerbench::sim::SceneConfig;
namespace kin = fingerbench::core::kinematics;
namespace objects = fingerbench::objects;

// Half height (z) and half width (x) of the object's outer shape.
Eigen::Vector2d half_size(const objects::ObjectSpec& spec) {
  const objects::Primitive& p =
      spec.outer_shapes.empty() ? spec.shapes.front() : spec.outer_shapes.front();
  switch (p.kind) {
    case objects::ShapeKind::Box:
      return {0.5 * p.size.z(), 0.5 * p.size.x()};
    case objects::ShapeKind::Sphere:
      return {p.size.x(), p.size.x()};
    case objects::ShapeKind::Cylinder:
      return {0.5 * p.size.z(), p.size.x()};
    case objects::ShapeKind::Capsule:
      return {0.5 * p.size.z() + p.size.x(), p.size.x()};
  }
  return {0.05, 0.05};
}

// The object on the table; the palm faces +x at 5 mm from its side (a power grasp, palm axes in
// world: x = -z, y = +y, z = +x).
SceneConfig grasp_scene(const std::string& object) {
  SceneConfig c;
  c.object = objects::load_object(object);
  const Eigen::Vector2d h = half_size(c.object);
  c.object_pose = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, h.x()));
  c.hand.mount = Eigen::Isometry3d::Identity();
  c.hand.mount.linear() << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  c.hand.mount.translation() =
      Eigen::Vector3d(-(h.y() + 0.005 + c.hand.geometry.palm_surface_z_m), 0.0, h.x());
  return c;
}

void BM_PhysicsStepHolding(benchmark::State& state, const std::string& object) {
  Scene scene(grasp_scene(object));
  for (int f = 1; f <= 3; ++f) scene.hand().set_torque_limit(f, 0.6);
  const std::int32_t close = kin::proximal_counts(2.2);
  scene.hand().command_counts({close, close, close, 0});
  scene.step_until(1.0);
  scene.hand().move_wrist_by(Eigen::Vector3d(0.0, 0.0, 0.03), 0.05);
  scene.step_until(2.0);
  const double bullet_before = scene.stepping_wall_s();
  const std::uint64_t steps_before = scene.steps();
  for (auto _ : state) {
    scene.step();
    benchmark::DoNotOptimize(scene.contacts());
  }
  const double steps = static_cast<double>(scene.steps() - steps_before);
  state.counters["bullet_us"] = 1e6 * (scene.stepping_wall_s() - bullet_before) / steps;
  state.counters["touching"] = scene.any_finger_touching() ? 1.0 : 0.0;
  state.counters["rtf"] = benchmark::Counter(steps * scene.dt_s(), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_PhysicsStepHolding, tin, std::string("tin"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepHolding, plastic_ball, std::string("plastic-ball"))
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepHolding, box_lead_ball, std::string("box-lead-ball"))
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
