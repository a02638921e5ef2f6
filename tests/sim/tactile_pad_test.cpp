// The per-pad pressure law on given pad poses (no hand kinematics): FCL signed distance per
// tactel, compliant layer, scaling to the link force, kernel fallback, culling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "fingerbench/sim/tactile_model.hpp"

namespace fb = fingerbench;
using fb::sim::PadGrid;
using fb::sim::PadMapKind;
using fb::sim::PadPressureModel;

namespace {

const fb::core::PadSpec kInner{"F1-inner", 1, fb::core::PadSite::Inner, 6, 4, 25.0};
const fb::core::PadSpec kOuter{"F1-outer", 1, fb::core::PadSite::Outer, 11, 2, 36.0};

fb::objects::ObjectSpec one_shape(fb::objects::ShapeKind kind, const Eigen::Vector3d& size) {
  fb::objects::ObjectSpec spec;
  spec.name = "test-object";
  fb::objects::Primitive p;
  p.kind = kind;
  p.size = size;
  spec.shapes.push_back(p);
  return spec;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(x, y, z));
  return t;
}

double total_force_n(const PadGrid& grid, const std::vector<double>& kpa) {
  double f = 0.0;
  for (double p : kpa) f += p * 1e3 * grid.tactel_area_m2;
  return f;
}

std::size_t argmax(const std::vector<double>& v) {
  return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());
}

// A pad frame tilted and shifted in the world, so that nothing depends on identity poses.
Eigen::Isometry3d some_pad_pose() {
  Eigen::Isometry3d t = translation(0.12, -0.05, 0.3);
  t.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()));
  return t;
}

constexpr double kPenetration_m = 0.0003;

}  // namespace

TEST(TactilePad, GridKeepsTactelAreaAndFitsTheLink) {
  const fb::core::kinematics::HandGeometry g;
  const PadGrid inner = fb::sim::pad_grid(g, kInner);
  EXPECT_NEAR(inner.cell_along_m * inner.cell_across_m, 25e-6, 1e-12);
  EXPECT_NEAR(inner.pitch_along_m, 0.005, 1e-12);  // square 5 mm cells fit the 70 mm link
  const PadGrid outer = fb::sim::pad_grid(g, kOuter);
  EXPECT_NEAR(outer.cell_along_m * outer.cell_across_m, 36e-6, 1e-12);
  EXPECT_LE(outer.rows * outer.pitch_along_m, g.a3_m);
  EXPECT_LE(outer.cols * outer.pitch_across_m, g.link_width_m);
  // Tactel order: row-major, row 0 at -x.
  EXPECT_LT(outer.tactel_centre(0).x(), outer.tactel_centre(2).x());
  EXPECT_LT(outer.tactel_centre(0).y(), outer.tactel_centre(1).y());
  EXPECT_NEAR(outer.tactel_centre(0).x(), -outer.tactel_centre(21).x(), 1e-12);
  fb::core::PadSpec huge = kInner;
  huge.tactel_area_mm2 = 400.0;
  EXPECT_THROW(fb::sim::pad_grid(g, huge), std::invalid_argument);
}

TEST(TactilePad, SignedDistanceOfACellMatchesTheGap) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  const PadPressureModel model(one_shape(fb::objects::ShapeKind::Box, {0.1, 0.1, 0.02}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  for (double gap : {0.0005, -0.0003}) {
    const Eigen::Isometry3d object = pad * translation(0.0, 0.0, 0.01 + gap);
    EXPECT_NEAR(model.tactel_signed_distance(grid, 5, pad, object), gap, 2e-6) << "gap " << gap;
  }
}

TEST(TactilePad, FlatBoxGivesAUniformMapCarryingTheForce) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Box, {0.1, 0.08, 0.02}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  const Eigen::Isometry3d object = pad * translation(0.002, -0.001, 0.01 - kPenetration_m);
  std::vector<double> kpa(24);
  const double force = 4.2;
  const auto info = model.compute(grid, pad, object, force, kpa);
  EXPECT_EQ(info.kind, PadMapKind::Geometric);
  EXPECT_NEAR(info.min_distance_m, -kPenetration_m, 2e-6);
  EXPECT_NEAR(total_force_n(grid, kpa), force, 1e-9);
  const double expected_kpa = force / (24 * 25e-6) * 1e-3;  // 7 kPa
  for (double p : kpa) EXPECT_NEAR(p, expected_kpa, 1e-3 * expected_kpa);
}

TEST(TactilePad, TiltedBoxGivesAGradientTowardsTheDeeperEnd) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Box, {0.1, 0.08, 0.02}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  // Tilted about the pad's y axis by 1 deg: deeper towards +x.
  Eigen::Isometry3d object = pad * translation(0.0, 0.0, -kPenetration_m);
  object.rotate(Eigen::AngleAxisd(0.0175, Eigen::Vector3d::UnitY()));
  object.translate(Eigen::Vector3d(0.0, 0.0, 0.01));
  std::vector<double> kpa(24);
  model.compute(grid, pad, object, 3.0, kpa);
  EXPECT_NEAR(total_force_n(grid, kpa), 3.0, 1e-9);
  const auto at = [&](int row) { return kpa[static_cast<std::size_t>(row * grid.cols)]; };
  for (int row = 1; row < grid.rows; ++row) {
    EXPECT_GT(at(row), at(row - 1));
    // Winkler layer: compression, hence pressure, is linear in x under a flat face.
    EXPECT_NEAR(at(row) - at(row - 1), at(1) - at(0), 0.01 * (at(1) - at(0)));
  }
}

TEST(TactilePad, SphereGivesAPeakUnderTheContactThatMovesWithIt) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  const double radius = 0.02;
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Sphere, {radius, 0.0, 0.0}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  std::vector<double> kpa(24);
  for (int row : {1, 2, 4}) {
    // Contact point above tactel (row, col 1), nudged towards col 2 so the peak is unique.
    const Eigen::Vector3d under = grid.tactel_centre(row * grid.cols + 1);
    const Eigen::Isometry3d object =
        pad * translation(under.x(), under.y() + 0.0005, radius - kPenetration_m);
    const auto info = model.compute(grid, pad, object, 2.5, kpa);
    EXPECT_EQ(info.kind, PadMapKind::Geometric);
    EXPECT_NEAR(total_force_n(grid, kpa), 2.5, 1e-9);
    EXPECT_EQ(argmax(kpa), static_cast<std::size_t>(row * grid.cols + 1)) << "row " << row;
    // Pressure falls off with the distance from the contact point (peaked, not flat).
    const Eigen::Vector3d contact(under.x(), under.y() + 0.0005, 0.0);
    for (int i = 0; i < grid.tactel_count(); ++i)
      for (int j = 0; j < grid.tactel_count(); ++j) {
        const double di = (grid.tactel_centre(i) - contact).norm();
        const double dj = (grid.tactel_centre(j) - contact).norm();
        if (di + 1e-4 < dj) {
          EXPECT_GE(kpa[static_cast<std::size_t>(i)], kpa[static_cast<std::size_t>(j)]);
        }
      }
    EXPECT_GT(kpa[argmax(kpa)], 3.0 * 2.5 / (24 * 25e-6) * 1e-3);  // well above the mean
  }
}

TEST(TactilePad, ZeroForceGivesZerosWithoutQueries) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Box, {0.1, 0.08, 0.02}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  std::vector<double> kpa(24, 9.0);
  const auto info = model.compute(grid, pad, pad * translation(0, 0, 0.0099), 0.0, kpa);
  EXPECT_EQ(info.kind, PadMapKind::NoForce);
  EXPECT_EQ(info.distance_queries, 0);
  for (double p : kpa) EXPECT_EQ(p, 0.0);
}

TEST(TactilePad, ForceJustOutsideTheLayerIsSpreadByTheKernel) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  const double radius = 0.015;
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Sphere, {radius, 0.0, 0.0}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  const Eigen::Vector3d above = grid.tactel_centre(9);
  std::vector<double> kpa(24);
  // 2 mm gap: beyond the 1 mm layer, within the 4 mm fallback gap.
  auto info =
      model.compute(grid, pad, pad * translation(above.x(), above.y(), radius + 0.002), 1.5, kpa);
  EXPECT_EQ(info.kind, PadMapKind::Kernel);
  EXPECT_NEAR(total_force_n(grid, kpa), 1.5, 1e-9);
  EXPECT_EQ(argmax(kpa), 9u);
  // 10 mm gap: the force is elsewhere on the link, the pad reads nothing.
  info = model.compute(grid, pad, pad * translation(above.x(), above.y(), radius + 0.01), 1.5, kpa);
  EXPECT_EQ(info.kind, PadMapKind::OffPad);
  for (double p : kpa) EXPECT_EQ(p, 0.0);
}

TEST(TactilePad, FarTactelsAreCulledBeforeAnyQuery) {
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  const double radius = 0.004;
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Sphere, {radius, 0.0, 0.0}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  const Eigen::Vector3d corner = grid.tactel_centre(0);
  std::vector<double> kpa(24);
  const auto info = model.compute(
      grid, pad, pad * translation(corner.x(), corner.y(), radius - kPenetration_m), 1.0, kpa);
  EXPECT_EQ(info.kind, PadMapKind::Geometric);
  EXPECT_GT(info.distance_queries, 0);
  EXPECT_LT(info.distance_queries, 8);  // only the corner's neighbourhood
  EXPECT_EQ(argmax(kpa), 0u);
  EXPECT_EQ(kpa[23], 0.0);
}

TEST(TactilePad, CylinderAcrossThePadLightsARowBand) {
  // The cylinder's axis along the pad's y (as when fingers wrap a tin): pressure varies along x
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  const double radius = 0.033;
  PadPressureModel model(one_shape(fb::objects::ShapeKind::Cylinder, {radius, 0.0, 0.12}), {});
  const Eigen::Isometry3d pad = some_pad_pose();
  const double x = grid.tactel_centre(3 * grid.cols).x() - 0.0004;
  Eigen::Isometry3d object = pad * translation(x, 0.0, radius - kPenetration_m);
  object.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));  // z axis -> pad y
  std::vector<double> kpa(24);
  model.compute(grid, pad, object, 6.0, kpa);
  EXPECT_NEAR(total_force_n(grid, kpa), 6.0, 1e-9);
  for (int row = 0; row < grid.rows; ++row)
    for (int col = 1; col < grid.cols; ++col)
      EXPECT_NEAR(kpa[static_cast<std::size_t>(row * grid.cols + col)],
                  kpa[static_cast<std::size_t>(row * grid.cols)], 1e-6 * kpa[argmax(kpa)]);
  EXPECT_EQ(argmax(kpa) / 4, 3u);
  EXPECT_GT(kpa[3 * 4], kpa[1 * 4]);
  EXPECT_GT(kpa[3 * 4], kpa[5 * 4]);
}

TEST(TactilePad, CompoundObjectsUseTheNearestPrimitive) {
  // Two half boxes side by side behave as the whole box.
  fb::objects::ObjectSpec halves = one_shape(fb::objects::ShapeKind::Box, {0.05, 0.08, 0.02});
  halves.shapes[0].pose = translation(-0.025, 0.0, 0.0);
  halves.shapes.push_back(halves.shapes[0]);
  halves.shapes[1].pose = translation(0.025, 0.0, 0.0);
  const PadGrid grid = fb::sim::pad_grid({}, kInner);
  PadPressureModel model(halves, {});
  const Eigen::Isometry3d pad = some_pad_pose();
  std::vector<double> kpa(24);
  model.compute(grid, pad, pad * translation(0.0011, 0.0, 0.01 - kPenetration_m), 2.0, kpa);
  for (double p : kpa) EXPECT_NEAR(p, kpa[0], 1e-3 * kpa[0]);
  EXPECT_NEAR(total_force_n(grid, kpa), 2.0, 1e-9);
}

TEST(TactilePad, SignedDistanceMatchesTheAnalyticPrimitives) {
  // Sizes follow ObjectSpec: radius in x, length (cylinder; capsule: straight part) in z.
  const double r = 0.02;
  const double len = 0.06;
  const fb::core::PadSpec one{"probe", 1, fb::core::PadSite::Inner, 1, 1, 25.0};
  const PadGrid probe = fb::sim::pad_grid({}, one);  // one tactel at the pad origin
  const auto cylinder = [&](const Eigen::Vector3d& p) {
    const double radial = std::hypot(p.x(), p.y()) - r;
    const double axial = std::abs(p.z()) - 0.5 * len;
    if (radial <= 0.0 && axial <= 0.0) return std::max(radial, axial);
    return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  };
  const auto capsule = [&](const Eigen::Vector3d& p) {
    const double z = std::clamp(p.z(), -0.5 * len, 0.5 * len);
    return (p - Eigen::Vector3d(0.0, 0.0, z)).norm() - r;
  };
  const auto sphere = [&](const Eigen::Vector3d& p) { return p.norm() - r; };
  const PadPressureModel cyl(one_shape(fb::objects::ShapeKind::Cylinder, {r, 0.0, len}), {});
  const PadPressureModel cap(one_shape(fb::objects::ShapeKind::Capsule, {r, 0.0, len}), {});
  const PadPressureModel sph(one_shape(fb::objects::ShapeKind::Sphere, {r, 0.0, 0.0}), {});
  Eigen::Isometry3d object = translation(0.01, 0.02, -0.03);
  object.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()));
  std::uint64_t state = 12345;  // a small LCG: points in a box around the object
  const auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d local(0.026 * next(), 0.026 * next(), 0.04 * next());
    const Eigen::Isometry3d pad = object * translation(local.x(), local.y(), local.z());
    EXPECT_NEAR(cyl.tactel_signed_distance(probe, 0, pad, object), cylinder(local), 1e-7);
    EXPECT_NEAR(cap.tactel_signed_distance(probe, 0, pad, object), capsule(local), 1e-7);
    EXPECT_NEAR(sph.tactel_signed_distance(probe, 0, pad, object), sphere(local), 1e-7);
  }
}
