// Mass-property formulas against textbook values and against independent computations
// (numerical integration, plate sums).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "fingerbench/objects/hollow.hpp"
#include "fingerbench/objects/mass_properties.hpp"

namespace fo = fingerbench::objects;
using fo::Primitive;
using fo::ShapeKind;

namespace {

constexpr double kPi = std::numbers::pi;

Primitive make(ShapeKind kind, const Eigen::Vector3d& size,
               const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
  Primitive p;
  p.kind = kind;
  p.size = size;
  p.pose.translation() = at;
  return p;
}

void expect_matrix_near(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a(i, j), b(i, j), tol) << "(" << i << "," << j << ")";
  }
}

// Midpoint-rule integration of a uniform body given by an inside() test over its bounding box.
template <class Inside>
fo::MassProperties integrate(Inside inside, const Eigen::Vector3d& half, double density, int n) {
  const Eigen::Vector3d step = 2.0 * half / n;
  const double dv = step.prod();
  double mass = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // Σ m p pᵀ
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d p =
            -half + step.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
        if (!inside(p)) continue;
        const double m = density * dv;
        mass += m;
        first += m * p;
        second += m * p * p.transpose();
      }
    }
  }
  fo::MassProperties out;
  out.mass_kg = mass;
  out.com_m = first / mass;
  const Eigen::Matrix3d central = second - mass * out.com_m * out.com_m.transpose();
  out.inertia_kgm2 = central.trace() * Eigen::Matrix3d::Identity() - central;
  return out;
}

}  // namespace

TEST(MassProperties, SolidSphereIsTwoFifthsMR2) {
  const double r = 0.04;
  const double rho = 1000;
  const auto m = fo::solid_mass_properties(make(ShapeKind::Sphere, {r, r, r}), rho);
  const double mass = rho * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(m.mass_kg, mass, 1e-12);
  expect_matrix_near(m.inertia_kgm2, Eigen::Matrix3d::Identity() * 0.4 * mass * r * r, 1e-15);
}

TEST(MassProperties, SolidCylinderTextbook) {
  const double r = 0.038;
  const double h = 0.11;
  const auto i = fo::solid_inertia_kgm2(make(ShapeKind::Cylinder, {r, r, h}), 2.0);
  EXPECT_NEAR(i(2, 2), 0.5 * 2.0 * r * r, 1e-15);
  EXPECT_NEAR(i(0, 0), 2.0 * (3 * r * r + h * h) / 12.0, 1e-15);
  EXPECT_NEAR(i(1, 1), i(0, 0), 1e-18);
  EXPECT_NEAR(fo::volume_m3(make(ShapeKind::Cylinder, {r, r, h})), kPi * r * r * h, 1e-15);
}

TEST(MassProperties, SolidBoxTextbook) {
  const double a = 0.05, b = 0.07, c = 0.1;
  const auto i = fo::solid_inertia_kgm2(make(ShapeKind::Box, {a, b, c}), 3.0);
  EXPECT_NEAR(i(0, 0), 3.0 * (b * b + c * c) / 12, 1e-15);
  EXPECT_NEAR(i(1, 1), 3.0 * (a * a + c * c) / 12, 1e-15);
  EXPECT_NEAR(i(2, 2), 3.0 * (a * a + b * b) / 12, 1e-15);
}

TEST(MassProperties, CapsuleMatchesNumericalIntegration) {
  const double r = 0.01;
  const double h = 0.03;
  const Primitive capsule = make(ShapeKind::Capsule, {r, r, h});
  const auto computed = fo::solid_mass_properties(capsule, 1000);
  const auto numeric = integrate(
      [&](const Eigen::Vector3d& p) {
        const double z = std::clamp(p.z(), -h / 2, h / 2);
        return (p - Eigen::Vector3d(0, 0, z)).norm() <= r;
      },
      Eigen::Vector3d(r, r, h / 2 + r), 1000, 120);
  EXPECT_NEAR(computed.mass_kg, numeric.mass_kg, 0.01 * computed.mass_kg);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(computed.inertia_kgm2(k, k), numeric.inertia_kgm2(k, k),
                0.01 * computed.inertia_kgm2(k, k));
  }
}

TEST(MassProperties, CapsuleWithoutCylinderIsASphere) {
  const auto i = fo::solid_inertia_kgm2(make(ShapeKind::Capsule, {0.02, 0.02, 0.0}), 1.5);
  expect_matrix_near(i, Eigen::Matrix3d::Identity() * 0.4 * 1.5 * 0.02 * 0.02, 1e-15);
}

TEST(MassProperties, ParallelAxisForTwoSpheres) {
  const double r = 0.01, d = 0.05, rho = 2000;
  const std::vector<fo::MassProperties> parts = {
      fo::solid_mass_properties(make(ShapeKind::Sphere, {r, r, r}, {d, 0, 0}), rho),
      fo::solid_mass_properties(make(ShapeKind::Sphere, {r, r, r}, {-d, 0, 0}), rho)};
  const auto total = fo::combine(parts);
  const double m = parts[0].mass_kg;
  EXPECT_NEAR(total.com_m.norm(), 0.0, 1e-15);
  EXPECT_NEAR(total.inertia_kgm2(0, 0), 2 * 0.4 * m * r * r, 1e-15);
  EXPECT_NEAR(total.inertia_kgm2(1, 1), 2 * (0.4 * m * r * r + m * d * d), 1e-15);
  EXPECT_NEAR(total.inertia_kgm2(2, 2), total.inertia_kgm2(1, 1), 1e-15);
}

TEST(MassProperties, OffsetComIsTheWeightedMean) {
  const std::vector<fo::MassProperties> parts = {
      fo::solid_mass_properties(make(ShapeKind::Box, {0.1, 0.1, 0.1}), 1000),  // 1 kg
      fo::solid_mass_properties(make(ShapeKind::Box, {0.1, 0.1, 0.1}, {0.3, 0, 0}), 3000)};
  EXPECT_NEAR(fo::combine(parts).com_m.x(), 0.3 * 3.0 / 4.0, 1e-12);
}

TEST(MassProperties, HollowBoxByPlatesEqualsOuterMinusCavity) {
  const Primitive outer = make(ShapeKind::Box, {0.08, 0.08, 0.1});
  const double t = 0.008, rho = 600;
  // Textbook: Ixx = rho/12 [X Y Z (Y² + Z²) − x y z (y² + z²)], cavity x = X − 2t, ...
  const double X = 0.08, Y = 0.08, Z = 0.1, x = X - 2 * t, y = Y - 2 * t, z = Z - 2 * t;
  const double mass = rho * (X * Y * Z - x * y * z);
  const double ixx = rho / 12 * (X * Y * Z * (Y * Y + Z * Z) - x * y * z * (y * y + z * z));
  const double izz = rho / 12 * (X * Y * Z * (X * X + Y * Y) - x * y * z * (x * x + y * y));

  const std::vector<fo::MassProperties> subtracted = {
      fo::solid_mass_properties(outer, rho),
      fo::scaled(fo::solid_mass_properties(fo::cavity_of(outer, t), rho), -1.0)};
  const auto by_subtraction = fo::combine(subtracted);
  std::vector<fo::MassProperties> plates;
  for (const Primitive& p : fo::shell_primitives(outer, t)) {
    plates.push_back(fo::solid_mass_properties(p, rho));
  }
  const auto by_plates = fo::combine(plates);
  EXPECT_EQ(plates.size(), 6u);
  for (const auto* m : {&by_subtraction, &by_plates}) {
    EXPECT_NEAR(m->mass_kg, mass, 1e-12);
    EXPECT_NEAR(m->com_m.norm(), 0.0, 1e-15);
    EXPECT_NEAR(m->inertia_kgm2(0, 0), ixx, 1e-12);
    EXPECT_NEAR(m->inertia_kgm2(1, 1), ixx, 1e-12);
    EXPECT_NEAR(m->inertia_kgm2(2, 2), izz, 1e-12);
  }
}

TEST(MassProperties, HollowCylinderSegmentsApproximateTheShell) {
  const Primitive outer = make(ShapeKind::Cylinder, {0.04, 0.04, 0.12});
  const double t = 0.004;
  const auto parts = fo::shell_primitives(outer, t, 32);
  ASSERT_EQ(parts.size(), 34u);
  double volume = 0;
  std::vector<Eigen::Vector3d> left_corners, right_corners;  // outer face, seen from outside
  for (const Primitive& p : parts) {
    volume += fo::volume_m3(p);
    if (p.kind != ShapeKind::Box) continue;
    // Each side segment: outer face centre on the nominal circle, inner face at r − t.
    const Eigen::Vector3d centre = p.pose.translation();
    EXPECT_NEAR(centre.head<2>().norm(), 0.04 - t / 2, 1e-12);
    const Eigen::Vector3d outward = p.pose.linear() * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d along = p.pose.linear() * Eigen::Vector3d::UnitY();
    const Eigen::Vector3d face = centre + outward * t / 2;
    EXPECT_NEAR(face.head<2>().norm(), 0.04, 1e-12);
    left_corners.push_back(face - along * p.size.y() / 2);
    right_corners.push_back(face + along * p.size.y() / 2);
  }
  // No gaps: each segment's outer corner is its neighbour's (a closed circumscribed polygon).
  for (std::size_t k = 0; k < right_corners.size(); ++k) {
    EXPECT_NEAR((right_corners[k] - left_corners[(k + 1) % left_corners.size()]).norm(), 0, 1e-12);
  }
  // Overlapping inner corners and the polygon only add material, a few percent at most.
  const double exact = fo::volume_m3(outer) - fo::volume_m3(fo::cavity_of(outer, t));
  EXPECT_GT(volume, exact);
  EXPECT_LT(volume, 1.07 * exact);
}

TEST(MassProperties, PrincipalAxesOfARotatedBox) {
  Primitive box = make(ShapeKind::Box, {0.2, 0.1, 0.05});
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.pose.linear() = rot;
  const auto m = fo::solid_mass_properties(box, 100);
  const auto principal = fo::principal_inertia(m.inertia_kgm2);
  const Eigen::Matrix3d own = fo::solid_inertia_kgm2(box, m.mass_kg);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(principal.moments_kgm2(k), own(k, k), 1e-14);
  expect_matrix_near(principal.axes, rot, 1e-9);
  EXPECT_NEAR(principal.axes.determinant(), 1.0, 1e-12);
}

TEST(MassProperties, DiagonalTensorKeepsObjectAxes) {
  const auto principal = fo::principal_inertia(Eigen::Vector3d(3, 1, 2).asDiagonal());
  EXPECT_EQ(principal.moments_kgm2, Eigen::Vector3d(3, 1, 2));
  EXPECT_EQ(principal.axes, Eigen::Matrix3d::Identity());
}

TEST(MassProperties, TriangleInequality) {
  EXPECT_TRUE(fo::satisfies_triangle_inequality({1, 1, 2}));  // thin plate limit
  EXPECT_TRUE(fo::satisfies_triangle_inequality({0.4, 0.4, 0.4}));
  EXPECT_FALSE(fo::satisfies_triangle_inequality({1, 1, 2.1}));
  EXPECT_FALSE(fo::satisfies_triangle_inequality({-1, 1, 1}));
}

TEST(Hollow, ClearanceOfABallInACavity) {
  const Primitive cavity = make(ShapeKind::Box, {0.064, 0.064, 0.084});
  EXPECT_NEAR(fo::clearance_m(cavity, {0, 0, 0}, 0.015), 0.032 - 0.015, 1e-15);
  EXPECT_NEAR(fo::clearance_m(cavity, {0.02, 0, 0}, 0.015), -0.003, 1e-15);
  const Primitive can = make(ShapeKind::Cylinder, {0.034, 0.034, 0.1});
  EXPECT_NEAR(fo::clearance_m(can, {0.01, 0, 0.04}, 0.005), 0.05 - 0.04 - 0.005, 1e-15);
  EXPECT_NEAR(fo::clearance_m(can, {0.02, 0, 0}, 0.02), 0.034 - 0.04, 1e-15);
}

TEST(Hollow, RejectsWallsThatLeaveNoCavity) {
  EXPECT_THROW(fo::cavity_of(make(ShapeKind::Box, {0.05, 0.05, 0.05}), 0.025),
               std::invalid_argument);
  EXPECT_THROW(fo::cavity_of(make(ShapeKind::Sphere, {0.05, 0.05, 0.05}), 0.01),
               std::invalid_argument);
  EXPECT_THROW(fo::shell_primitives(make(ShapeKind::Cylinder, {0.05, 0.05, 0.1}), 0.01, 2),
               std::invalid_argument);
}

TEST(MassProperties, HollowCylinderByOuterMinusCavityIsTextbook) {
  const double R = 0.0381, H = 0.1127, t = 0.004, rho = 500;
  const Primitive outer = make(ShapeKind::Cylinder, {R, R, H});
  const std::vector<fo::MassProperties> parts = {
      fo::solid_mass_properties(outer, rho),
      fo::scaled(fo::solid_mass_properties(fo::cavity_of(outer, t), rho), -1.0)};
  const auto shell = fo::combine(parts);
  const double r = R - t, h = H - 2 * t;
  // Closed tube: Izz = rho pi / 2 (R⁴ H − r⁴ h); Ixx = rho pi / 12 (R² H (3R² + H²) − r² h (3r² +
  // h²)).
  EXPECT_NEAR(shell.mass_kg, rho * kPi * (R * R * H - r * r * h), 1e-12);
  EXPECT_NEAR(shell.inertia_kgm2(2, 2), rho * kPi / 2 * (std::pow(R, 4) * H - std::pow(r, 4) * h),
              1e-15);
  EXPECT_NEAR(shell.inertia_kgm2(0, 0),
              rho * kPi / 12 * (R * R * H * (3 * R * R + H * H) - r * r * h * (3 * r * r + h * h)),
              1e-15);
}
