// The whole tactile model: pads placed by the hand's kinematics, per-pad force scaling, culling
// of pads without force, the sensor stage, both layouts, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fingerbench/sim/tactile_model.hpp"

namespace fb = fingerbench;
namespace kin = fb::core::kinematics;
using fb::sim::PadMapKind;
using fb::sim::TactileModel;

namespace {

fb::objects::ObjectSpec flat_box() {
  fb::objects::ObjectSpec spec;
  spec.name = "flat-box";
  fb::objects::Primitive p;
  p.kind = fb::objects::ShapeKind::Box;
  p.size = {0.12, 0.1, 0.02};
  spec.shapes.push_back(p);
  return spec;
}

kin::JointAngles some_joints() {
  kin::JointAngles q;
  q.spread_rad = 0.3;
  q.proximal_rad = {0.6, 0.9, 1.1};
  for (std::size_t k = 0; k < q.distal_rad.size(); ++k) q.distal_rad[k] = q.proximal_rad[k] / 3.0;
  return q;
}

Eigen::Isometry3d some_palm_pose() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(0.2, 0.1, 0.4));
  t.rotate(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.3, -1.0, 0.2).normalized()));
  return t;
}

// The flat box's bottom face pressed 0.3 mm into the pad `pad` at the given joints.
Eigen::Isometry3d box_on_pad(const fb::core::TactileLayout& layout, std::size_t pad,
                             const kin::JointAngles& q) {
  Eigen::Isometry3d t = some_palm_pose() * kin::pad_pose({}, layout.pads()[pad], q);
  t.translate(Eigen::Vector3d(0.0, 0.0, 0.01 - 0.0003));
  return t;
}

double pad_force_n(const TactileModel& model, std::size_t pad, std::span<const double> kpa) {
  const fb::core::TactelRange r = model.layout().pad_range(pad);
  double f = 0.0;
  for (std::size_t i = r.begin; i < r.end; ++i)
    f += kpa[i] * 1e3 * model.grids()[pad].tactel_area_m2;
  return f;
}

}  // namespace

TEST(TactileModel, PressedPadCarriesItsLinkForceAndTheOthersReadZero) {
  const auto layout = fb::core::TactileLayout::pps_robotouch();
  TactileModel model(layout, {}, flat_box(), {});
  const kin::JointAngles q = some_joints();
  for (const char* name : {"F1-inner", "F2-outer", "F3-inner", "palm"}) {
    const std::size_t pad = layout.find_pad(name);
    ASSERT_LT(pad, layout.pads().size());
    std::vector<double> forces(layout.pads().size(), 0.0);
    forces[pad] = 3.5;
    fb::core::TactileFrame frame(layout.tactel_count());
    model.sample({q, some_palm_pose(), box_on_pad(layout, pad, q), forces}, 1.25, 38, frame);
    EXPECT_EQ(frame.time_s, 1.25);
    EXPECT_EQ(frame.seq, 38u);
    const auto ideal = model.ideal_pressures_kpa();
    EXPECT_NEAR(pad_force_n(model, pad, ideal), 3.5, 1e-9) << name;
    const fb::core::TactelRange r = layout.pad_range(pad);
    const double uniform_kpa =
        3.5 / (layout.pads()[pad].tactel_count() * layout.pads()[pad].tactel_area_mm2 * 1e-6) *
        1e-3;
    for (std::size_t i = 0; i < ideal.size(); ++i) {
      if (i >= r.begin && i < r.end) {
        EXPECT_NEAR(ideal[i], uniform_kpa, 1e-6 * uniform_kpa) << name << " tactel " << i;
        EXPECT_NEAR(frame.pressures_kpa[i], uniform_kpa, 0.35 + 1e-9);  // quantised
      } else {
        EXPECT_EQ(ideal[i], 0.0) << name << " tactel " << i;
        EXPECT_EQ(frame.pressures_kpa[i], 0.0);
      }
    }
    for (std::size_t k = 0; k < layout.pads().size(); ++k) {
      const auto& info = model.last_pad_info()[k];
      EXPECT_EQ(info.kind, k == pad ? PadMapKind::Geometric : PadMapKind::NoForce);
      if (k != pad) {
        EXPECT_EQ(info.distance_queries, 0);
      }
    }
  }
}

TEST(TactileModel, ZeroForceEverywhereGivesAnAllZeroFrame) {
  const auto layout = fb::core::TactileLayout::pps_robotouch();
  TactileModel model(layout, {}, flat_box(), {});
  const kin::JointAngles q = some_joints();
  const std::vector<double> forces(layout.pads().size(), 0.0);
  fb::core::TactileFrame frame(layout.tactel_count());
  std::fill(frame.pressures_kpa.begin(), frame.pressures_kpa.end(), 7.0);
  model.sample({q, some_palm_pose(), box_on_pad(layout, 0, q), forces}, 0.0, 0, frame);
  for (double p : frame.pressures_kpa) EXPECT_EQ(p, 0.0);
  EXPECT_EQ(frame.pressures_kpa.size(), 162u);
}

TEST(TactileModel, Bh8LayoutFingertipPadsWork) {
  const auto layout = fb::core::TactileLayout::bh8_280();
  ASSERT_EQ(layout.tactel_count(), 96u);
  fb::objects::ObjectSpec ball;
  ball.name = "ball";
  fb::objects::Primitive p;
  p.kind = fb::objects::ShapeKind::Sphere;
  p.size = {0.03, 0.0, 0.0};
  ball.shapes.push_back(p);
  TactileModel model(layout, {}, ball, {});
  const kin::JointAngles q = some_joints();
  const std::size_t pad = layout.find_pad("F2-tip");
  ASSERT_LT(pad, layout.pads().size());
  const fb::sim::PadGrid& grid = model.grids()[pad];
  const int target = 5 * grid.cols + 1;  // row 5, middle column
  Eigen::Isometry3d object = some_palm_pose() * kin::pad_pose({}, layout.pads()[pad], q);
  object.translate(grid.tactel_centre(target) + Eigen::Vector3d(0.0, 0.0, 0.03 - 0.0004));
  std::vector<double> forces(layout.pads().size(), 0.0);
  forces[pad] = 2.0;
  fb::core::TactileFrame frame(layout.tactel_count());
  model.sample({q, some_palm_pose(), object, forces}, 0.0, 0, frame);
  const auto ideal = model.ideal_pressures_kpa();
  EXPECT_NEAR(pad_force_n(model, pad, ideal), 2.0, 1e-9);
  const auto peak = std::max_element(ideal.begin(), ideal.end()) - ideal.begin();
  EXPECT_EQ(static_cast<std::size_t>(peak), layout.pad_range(pad).begin + target);
  const fb::core::FingerValues max_kpa = fb::core::finger_max_pressure(layout, frame.pressures_kpa);
  EXPECT_EQ(max_kpa[0], 0.0);
  EXPECT_GT(max_kpa[1], 0.0);
  EXPECT_EQ(max_kpa[2], 0.0);
}

TEST(TactileModel, SameSeedIdenticalFramesDifferentSeedDifferent) {
  const auto layout = fb::core::TactileLayout::pps_robotouch();
  const kin::JointAngles q = some_joints();
  const std::size_t pad = layout.find_pad("F3-inner");
  std::vector<double> forces(layout.pads().size(), 0.0);
  forces[pad] = 4.0;
  const auto run = [&](std::uint64_t seed) {
    fb::sim::TactileModelConfig config;
    config.sensor.noise_std_kpa = 1.0;
    config.sensor.drift_kpa_per_sqrt_s = 0.2;
    config.sensor.dead_fraction = 0.05;
    config.sensor.seed = seed;
    TactileModel model(layout, {}, flat_box(), config);
    fb::core::TactileFrame frame(layout.tactel_count());
    std::vector<double> all;
    for (int f = 0; f < 4; ++f) {
      model.sample({q, some_palm_pose(), box_on_pad(layout, pad, q), forces}, f / 30.0,
                   static_cast<std::uint64_t>(f), frame);
      all.insert(all.end(), frame.pressures_kpa.begin(), frame.pressures_kpa.end());
    }
    return all;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(TactileModel, RejectsAForceListOfTheWrongSize) {
  const auto layout = fb::core::TactileLayout::pps_robotouch();
  TactileModel model(layout, {}, flat_box(), {});
  const std::vector<double> forces(3, 1.0);
  fb::core::TactileFrame frame(layout.tactel_count());
  EXPECT_THROW(model.sample({some_joints(), {}, {}, forces}, 0.0, 0, frame), std::invalid_argument);
}

TEST(TactileModel, LinkForcesMapToTheirPads) {
  const auto layout = fb::core::TactileLayout::pps_robotouch();
  std::vector<double> out(layout.pads().size(), -1.0);
  fb::sim::pad_link_forces(layout, {1.0, 2.0, 3.0}, {10.0, 20.0, 30.0}, 99.0, out);
  EXPECT_EQ(out[layout.find_pad("F1-inner")], 1.0);
  EXPECT_EQ(out[layout.find_pad("F2-outer")], 20.0);
  EXPECT_EQ(out[layout.find_pad("F3-inner")], 3.0);
  EXPECT_EQ(out[layout.find_pad("F3-outer")], 30.0);
  EXPECT_EQ(out[layout.find_pad("palm")], 99.0);
  const auto bh8 = fb::core::TactileLayout::bh8_280();
  std::vector<double> tips(bh8.pads().size());
  fb::sim::pad_link_forces(bh8, {1.0, 2.0, 3.0}, {10.0, 20.0, 30.0}, 99.0, tips);
  EXPECT_EQ(tips[bh8.find_pad("F2-tip")], 20.0);
  std::vector<double> wrong(3);
  EXPECT_THROW(fb::sim::pad_link_forces(layout, {}, {}, 0.0, wrong), std::invalid_argument);
}
