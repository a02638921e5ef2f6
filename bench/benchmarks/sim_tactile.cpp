// One sensor frame of the tactile model (PPS layout, 162 tactels) with the hand closed on the tin
// (the paper's cylinder) by the planner's nominal grasp, so all three fingers touch it; and the
// sensor model alone. Counters: pads in contact, FCL queries per frame.
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <vector>

#include "fingerbench/objects/catalogue.hpp"
#include "fingerbench/sim/planner.hpp"
#include "fingerbench/sim/tactile_model.hpp"

namespace fb = fingerbench;

namespace {

constexpr double kSqueeze_m = 0.0003;
constexpr double kLinkForce_n = 5.0;

struct CylinderGrasp {
  fb::objects::ObjectSpec object;
  fb::core::TactileLayout layout = fb::core::TactileLayout::pps_robotouch();
  fb::core::kinematics::HandGeometry hand;
  fb::core::kinematics::JointAngles joints;
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // palm = world
  std::vector<double> forces;
};

// The tin in the planner's default pose, fingers closed until they press kSqueeze_m into it;
// Bullet's force is stood in for by kLinkForce_n on every pad whose geometry touches the tin.
CylinderGrasp make_grasp(const fb::sim::TactileModelConfig& config) {
  CylinderGrasp g;
  g.object = fb::objects::load_object("tin");
  const fb::sim::PlanSetup setup = fb::sim::default_setup(g.object, g.hand);
  g.object_pose = setup.object_pose;
  fb::sim::PlannerOptions options;
  options.hand = g.hand;
  options.squeeze_m = kSqueeze_m;
  const fb::core::MotorCounts counts =
      fb::sim::nominal_grasp(g.object, setup.object_pose, setup.spread_rad, options);
  g.joints = fb::core::kinematics::joint_angles(counts);
  g.joints.spread_rad = setup.spread_rad;

  // Probe: force on every finger pad, keep it where the pad geometry is in contact.
  g.forces.assign(g.layout.pads().size(), 0.0);
  for (std::size_t k = 0; k < g.forces.size(); ++k)
    if (g.layout.pads()[k].finger > 0) g.forces[k] = kLinkForce_n;
  fb::sim::TactileModel probe(g.layout, g.hand, g.object, config);
  fb::core::TactileFrame frame(g.layout.tactel_count());
  probe.sample({g.joints, Eigen::Isometry3d::Identity(), g.object_pose, g.forces}, 0.0, 0, frame);
  for (std::size_t k = 0; k < g.forces.size(); ++k)
    if (probe.last_pad_info()[k].kind != fb::sim::PadMapKind::Geometric) g.forces[k] = 0.0;
  return g;
}

fb::sim::TactileModelConfig noisy_config() {
  fb::sim::TactileModelConfig config;
  config.sensor.noise_std_kpa = 0.5;
  config.sensor.drift_kpa_per_sqrt_s = 0.05;
  config.sensor.dead_fraction = 0.02;
  config.sensor.seed = 1;
  return config;
}

void BM_TactileFrameCylinder(benchmark::State& state) {
  const fb::sim::TactileModelConfig config = noisy_config();
  const CylinderGrasp g = make_grasp(config);
  fb::sim::TactileModel model(g.layout, g.hand, g.object, config);
  fb::core::TactileFrame frame(g.layout.tactel_count());
  const fb::sim::ContactState contact{g.joints, Eigen::Isometry3d::Identity(), g.object_pose,
                                      g.forces};
  double t = 0.0;
  std::uint64_t seq = 0;
  for (auto _ : state) {
    model.sample(contact, t, seq++, frame);
    benchmark::DoNotOptimize(frame.pressures_kpa.data());
    t += 1.0 / 30.0;
  }
  int pads = 0;
  int queries = 0;
  for (const fb::sim::PadMapInfo& info : model.last_pad_info()) {
    pads += info.kind == fb::sim::PadMapKind::Geometric ? 1 : 0;
    queries += info.distance_queries;
  }
  const fb::core::FingerValues peak =
      fb::core::finger_max_pressure(g.layout, model.ideal_pressures_kpa());
  int fingers = 0;
  for (double p : peak) fingers += p > 0.0 ? 1 : 0;
  if (fingers < 3) state.SkipWithError("the grasp does not put all three fingers on the tin");
  state.counters["pads_in_contact"] = pads;
  state.counters["fingers_in_contact"] = fingers;
  state.counters["fcl_queries"] = queries;
}
BENCHMARK(BM_TactileFrameCylinder)->Unit(benchmark::kMicrosecond);

// Worst case: Bullet force on all seven pads, so the pads off the tin run the fallback pass too.
void BM_TactileFrameAllPadsForced(benchmark::State& state) {
  const fb::sim::TactileModelConfig config = noisy_config();
  const CylinderGrasp g = make_grasp(config);
  const std::vector<double> forces(g.layout.pads().size(), kLinkForce_n);
  fb::sim::TactileModel model(g.layout, g.hand, g.object, config);
  fb::core::TactileFrame frame(g.layout.tactel_count());
  const fb::sim::ContactState contact{g.joints, Eigen::Isometry3d::Identity(), g.object_pose,
                                      forces};
  double t = 0.0;
  std::uint64_t seq = 0;
  for (auto _ : state) {
    model.sample(contact, t, seq++, frame);
    benchmark::DoNotOptimize(frame.pressures_kpa.data());
    t += 1.0 / 30.0;
  }
  int queries = 0;
  for (const fb::sim::PadMapInfo& info : model.last_pad_info()) queries += info.distance_queries;
  state.counters["fcl_queries"] = queries;
}
BENCHMARK(BM_TactileFrameAllPadsForced)->Unit(benchmark::kMicrosecond);

void BM_SensorModelFrame(benchmark::State& state) {
  fb::sim::SensorModel sensor(162, noisy_config().sensor);
  std::vector<double> ideal(162);
  for (std::size_t i = 0; i < ideal.size(); ++i) ideal[i] = static_cast<double>(i % 50);
  std::vector<double> out(162);
  double t = 0.0;
  for (auto _ : state) {
    sensor.apply(ideal, t, out);
    benchmark::DoNotOptimize(out.data());
    t += 1.0 / 30.0;
  }
}
BENCHMARK(BM_SensorModelFrame)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
