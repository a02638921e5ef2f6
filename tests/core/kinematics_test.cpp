// Kinematics: counts <-> angles against the fact sheet's constants (section 1.4) and geometric
// properties of the D-H model that a sign or frame mistake would break (section 1.5).
#include "fingerbench/core/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace fingerbench::core::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

JointAngles flexed(double proximal, double spread = 0.0) {
  JointAngles q;
  q.spread_rad = spread;
  q.proximal_rad.fill(proximal);
  q.distal_rad.fill(proximal / 3.0);
  return q;
}

double horizontal_distance_to_palm_axis(const Eigen::Vector3d& p) {
  return std::hypot(p.x(), p.y());
}

TEST(KinematicsCounts, ProximalFullRangeIs199111Counts) {
  EXPECT_NEAR(proximal_rad(199111), 140.0 * kDeg, 1e-5);
  EXPECT_EQ(proximal_counts(140.0 * kDeg), 199111);
  EXPECT_EQ(proximal_counts(kProximalMaxRad), 199111);
}

TEST(KinematicsCounts, SpreadHalfTurnIs35840Counts) {
  EXPECT_NEAR(spread_rad(35840), kPi, 1e-12);
  EXPECT_EQ(spread_counts(kPi), 35840);
  EXPECT_EQ(spread_counts(kSpreadMaxRad), 35840);
}

TEST(KinematicsCounts, OneMotorTurnMovesProximalBy1Over125Turn) {
  EXPECT_NEAR(proximal_rad(4096), 2.0 * kPi / 125.0, 1e-15);
  EXPECT_NEAR(spread_rad(4096), 2.0 * kPi / 17.5, 1e-15);
}

TEST(KinematicsCounts, DistalIsOneThirdOfProximalBeforeBreakaway) {
  for (std::int32_t c : {0, 1000, 97531, 199111, -5000}) {
    EXPECT_NEAR(distal_coupled_rad(c), proximal_rad(c) / 3.0, 1e-12) << c;
  }
  // At full flexion the coupled distal reaches about its 48 deg limit (46.7 deg).
  EXPECT_NEAR(distal_coupled_rad(199111), 140.0 / 3.0 * kDeg, 1e-5);
  EXPECT_LT(distal_coupled_rad(199111), kDistalMaxRad);
}

TEST(KinematicsCounts, CountsRoundTripExactly) {
  for (std::int32_t c : {0, 1, -1, 12345, 195000, 199111, -42}) {
    EXPECT_EQ(proximal_counts(proximal_rad(c)), c);
    EXPECT_EQ(spread_counts(spread_rad(c)), c);
  }
}

TEST(KinematicsCounts, AnglesRoundToTheNearestCount) {
  const double half_count = 0.5 * proximal_rad(1);
  EXPECT_EQ(proximal_counts(proximal_rad(100) + 0.9 * half_count), 100);
  EXPECT_EQ(proximal_counts(proximal_rad(100) + 1.1 * half_count), 101);
  EXPECT_EQ(proximal_counts(-proximal_rad(100) - 1.1 * half_count), -101);
}

TEST(KinematicsCounts, WildAnglesSaturateAndNaNThrows) {
  EXPECT_EQ(proximal_counts(1e12), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(spread_counts(-1e12), std::numeric_limits<std::int32_t>::min());
  EXPECT_THROW(proximal_counts(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(KinematicsCounts, JointAnglesAndMotorCountsRoundTrip) {
  const MotorCounts counts{150000, 20000, 199111, 17920};
  const JointAngles q = joint_angles(counts);
  EXPECT_NEAR(q.spread_rad, kPi / 2.0, 1e-12);
  EXPECT_NEAR(q.proximal_rad[2], 140.0 * kDeg, 1e-5);
  for (std::size_t k = 0; k < kFingerCount; ++k) {
    EXPECT_NEAR(q.distal_rad[k], q.proximal_rad[k] / 3.0, 1e-12);
  }
  EXPECT_EQ(motor_counts(q), counts);
}

class KinematicsGeometry : public ::testing::Test {
 protected:
  HandGeometry g;
};

TEST_F(KinematicsGeometry, F3ProximalAxisSitsAt5cmOnPlusY) {
  for (double spread : {0.0, 1.0, kPi}) {  // F3 does not spread
    const Eigen::Vector3d knuckle =
        link_pose(g, 3, Link::Proximal, flexed(0.3, spread)).translation();
    EXPECT_NEAR(knuckle.x(), 0.0, 1e-12);
    EXPECT_NEAR(knuckle.y(), 0.05, 1e-12);
    EXPECT_NEAR(knuckle.z(), g.dw_m, 1e-12);
  }
  // Its knuckle frame (frame 1) is on the palm axis at the height of the proximal axes.
  EXPECT_TRUE(link_pose(g, 3, Link::Knuckle, flexed(0.0))
                  .translation()
                  .isApprox(Eigen::Vector3d(0.0, 0.0, g.dw_m)));
}

TEST_F(KinematicsGeometry, F1AndF2KnucklesOnTheSpreadAxesOppositeF3AtZeroSpread) {
  const JointAngles q = flexed(0.0);
  EXPECT_TRUE(link_pose(g, 1, Link::Knuckle, q)
                  .translation()
                  .isApprox(Eigen::Vector3d(-g.aw_m, 0.0, g.dw_m)));
  EXPECT_TRUE(link_pose(g, 2, Link::Knuckle, q)
                  .translation()
                  .isApprox(Eigen::Vector3d(g.aw_m, 0.0, g.dw_m)));
  EXPECT_TRUE(link_pose(g, 1, Link::Proximal, q)
                  .translation()
                  .isApprox(Eigen::Vector3d(-g.aw_m, -g.a1_m, g.dw_m)));
  EXPECT_TRUE(link_pose(g, 2, Link::Proximal, q)
                  .translation()
                  .isApprox(Eigen::Vector3d(g.aw_m, -g.a1_m, g.dw_m)));
}

TEST_F(KinematicsGeometry, ProximalAxesAreHorizontalAndPerpendicularToTheFinger) {
  for (int f = 1; f <= 3; ++f) {
    const Eigen::Isometry3d t = link_pose(g, f, Link::Proximal, flexed(0.7, 0.4));
    const Eigen::Vector3d axis = t.linear().col(2);
    EXPECT_NEAR(axis.z(), 0.0, 1e-12) << f;
    const Eigen::Vector3d knuckle_dir =
        link_pose(g, f, Link::Knuckle, flexed(0.7, 0.4)).linear().col(0);
    EXPECT_NEAR(axis.dot(knuckle_dir), 0.0, 1e-12) << f;
  }
}

TEST_F(KinematicsGeometry, AtZeroFlexionFingersPointRadiallyOutwardInThePalmPlane) {
  const JointAngles q = flexed(0.0);
  // Radial outward directions at zero spread: F1, F2 along -y, F3 along +y.
  const std::array<Eigen::Vector3d, 3> outward{-Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY(),
                                               Eigen::Vector3d::UnitY()};
  for (int f = 1; f <= 3; ++f) {
    const Eigen::Vector3d dir = outward[static_cast<std::size_t>(f - 1)];
    const Eigen::Isometry3d prox = link_pose(g, f, Link::Proximal, q);
    // The proximal link is flat but for the small Phi2 offset, and points outward.
    EXPECT_NEAR(prox.linear().col(0).dot(dir), std::cos(g.phi2_rad), 1e-12) << f;
    EXPECT_NEAR(prox.linear().col(0).z(), std::sin(g.phi2_rad), 1e-12) << f;
    // The fingertip lies in the finger's vertical plane, beyond the distal joint.
    const Eigen::Vector3d tip = fingertip_pose(g, f, q).translation();
    const Eigen::Vector3d distal = link_pose(g, f, Link::Distal, q).translation();
    const Eigen::Vector3d knuckle = prox.translation();
    EXPECT_NEAR((tip - knuckle).cross(dir).z(), 0.0, 1e-12) << f;
    EXPECT_GT((distal - knuckle).dot(dir), 0.99 * g.a2_m) << f;
    EXPECT_GT((tip - knuckle).dot(dir), (distal - knuckle).dot(dir)) << f;
    EXPECT_GT(horizontal_distance_to_palm_axis(tip), horizontal_distance_to_palm_axis(knuckle));
  }
}

TEST_F(KinematicsGeometry, LinkLengthsMatchTheDHTable) {
  const JointAngles q = flexed(0.9, 0.6);
  for (int f = 1; f <= 3; ++f) {
    const Eigen::Vector3d prox = link_pose(g, f, Link::Proximal, q).translation();
    const Eigen::Vector3d dist = link_pose(g, f, Link::Distal, q).translation();
    const Eigen::Vector3d tip = fingertip_pose(g, f, q).translation();
    EXPECT_NEAR((dist - prox).norm(), g.a2_m, 1e-12);
    EXPECT_NEAR((tip - dist).norm(), std::hypot(g.a3_m, g.d3_m), 1e-12);
  }
}

TEST_F(KinematicsGeometry, ClosingMovesTheFingertipUpAndTowardsThePalmCentre) {
  for (int f = 1; f <= 3; ++f) {
    const Eigen::Vector3d open = fingertip_pose(g, f, flexed(0.0)).translation();
    const Eigen::Vector3d part = fingertip_pose(g, f, flexed(40.0 * kDeg)).translation();
    const Eigen::Vector3d more = fingertip_pose(g, f, flexed(90.0 * kDeg)).translation();
    EXPECT_GT(part.z(), open.z() + 0.01) << f;
    EXPECT_LT(horizontal_distance_to_palm_axis(part), horizontal_distance_to_palm_axis(open)) << f;
    EXPECT_LT(horizontal_distance_to_palm_axis(more), horizontal_distance_to_palm_axis(part)) << f;
  }
}

TEST_F(KinematicsGeometry, FullyClosedProximalLeans50DegreesOverThePalm) {
  const Eigen::Isometry3d prox = link_pose(g, 3, Link::Proximal, flexed(140.0 * kDeg));
  const Eigen::Vector3d x = prox.linear().col(0);
  // The link points back over the palm (towards -y for F3) and up.
  EXPECT_LT(x.y(), 0.0);
  EXPECT_NEAR(std::atan2(-x.y(), x.z()), 50.0 * kDeg + g.phi2_rad, 1e-9);  // from vertical
}

TEST_F(KinematicsGeometry, F1AndF2MirrorEachOtherInX) {
  const Eigen::Vector3d mirror(-1.0, 1.0, 1.0);
  for (double spread : {0.0, 0.5, kPi / 2.0, 2.5}) {
    for (double flex : {0.0, 0.8, 2.0}) {
      const JointAngles q = flexed(flex, spread);
      for (Link link : {Link::Knuckle, Link::Proximal, Link::Distal}) {
        const Eigen::Vector3d p1 = link_pose(g, 1, link, q).translation();
        const Eigen::Vector3d p2 = link_pose(g, 2, link, q).translation();
        EXPECT_TRUE(p1.isApprox(p2.cwiseProduct(mirror), 1e-12)) << spread << " " << flex;
      }
      const Eigen::Vector3d t1 = fingertip_pose(g, 1, q).translation();
      const Eigen::Vector3d t2 = fingertip_pose(g, 2, q).translation();
      EXPECT_TRUE(t1.isApprox(t2.cwiseProduct(mirror), 1e-12)) << spread << " " << flex;
    }
  }
}

TEST_F(KinematicsGeometry, SpreadRotatesF1AndF2InOppositeSensesAboutTheirAxes) {
  // At 90 deg spread F1 points along -x and F2 along +x; at 180 deg both point at +y, beside F3.
  const Eigen::Vector3d f1_90 =
      link_pose(g, 1, Link::Knuckle, flexed(0.0, kPi / 2)).linear().col(0);
  const Eigen::Vector3d f2_90 =
      link_pose(g, 2, Link::Knuckle, flexed(0.0, kPi / 2)).linear().col(0);
  EXPECT_TRUE(f1_90.isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(f2_90.isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  const Eigen::Vector3d f1_180 = link_pose(g, 1, Link::Knuckle, flexed(0.0, kPi)).linear().col(0);
  EXPECT_TRUE(f1_180.isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST_F(KinematicsGeometry, DistalFrameCarriesTheCoupledAngleAndPhi3) {
  const JointAngles q = flexed(0.6);
  const Eigen::Matrix3d rel = link_pose(g, 2, Link::Proximal, q).linear().transpose() *
                              link_pose(g, 2, Link::Distal, q).linear();
  EXPECT_NEAR(std::atan2(rel(1, 0), rel(0, 0)), 0.2 + g.phi3_rad, 1e-12);
  EXPECT_NEAR(rel(2, 2), 1.0, 1e-12);  // same joint-axis direction
}

TEST_F(KinematicsGeometry, InvalidFingerThrows) {
  EXPECT_THROW(link_pose(g, 0, Link::Proximal, flexed(0.0)), std::out_of_range);
  EXPECT_THROW(fingertip_pose(g, 4, flexed(0.0)), std::out_of_range);
}

PadSpec pad(int finger, PadSite site) {
  PadSpec p;
  p.name = "test";
  p.finger = finger;
  p.site = site;
  p.rows = 1;
  p.cols = 1;
  p.tactel_area_mm2 = 1.0;
  return p;
}

TEST_F(KinematicsGeometry, PadNormalsPointTowardsThePalmAxisWhenHalfClosed) {
  const JointAngles q = flexed(70.0 * kDeg, 0.3);
  for (int f = 1; f <= 3; ++f) {
    for (PadSite site : {PadSite::Inner, PadSite::Outer, PadSite::Fingertip}) {
      const Eigen::Isometry3d t = pad_pose(g, pad(f, site), q);
      const Eigen::Vector3d centre = t.translation();
      const Eigen::Vector3d normal = t.linear().col(2);
      const Eigen::Vector3d to_axis(-centre.x(), -centre.y(), 0.0);
      EXPECT_GT(normal.dot(to_axis.normalized()), 0.3) << f << " " << static_cast<int>(site);
    }
  }
}

TEST_F(KinematicsGeometry, InnerPadAtMidProximalOnItsPlusYFace) {
  const JointAngles q = flexed(0.5, 0.2);
  for (int f = 1; f <= 3; ++f) {
    const Eigen::Isometry3d link = link_pose(g, f, Link::Proximal, q);
    const Eigen::Isometry3d t = pad_pose(g, pad(f, PadSite::Inner), q);
    const Eigen::Vector3d local = link.inverse() * t.translation();
    EXPECT_TRUE(
        local.isApprox(Eigen::Vector3d(g.a2_m / 2, g.proximal_thickness_m / 2, 0.0), 1e-12));
    EXPECT_TRUE(t.linear().col(2).isApprox(link.linear().col(1), 1e-12));  // normal = link +y
    EXPECT_TRUE(t.linear().col(0).isApprox(link.linear().col(0), 1e-12));  // x along the link
    EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
  }
}

TEST_F(KinematicsGeometry, OuterPadOnTheDistalPlusYFace) {
  const JointAngles q = flexed(0.5);
  const Eigen::Isometry3d link = link_pose(g, 1, Link::Distal, q);
  const Eigen::Isometry3d t = pad_pose(g, pad(1, PadSite::Outer), q);
  const Eigen::Vector3d local = link.inverse() * t.translation();
  EXPECT_TRUE(local.isApprox(Eigen::Vector3d(g.a3_m / 2, g.distal_thickness_m / 2, 0.0), 1e-12));
  EXPECT_TRUE(t.linear().col(2).isApprox(link.linear().col(1), 1e-12));
}

TEST_F(KinematicsGeometry, PalmPadFacesUpOnThePalmSurface) {
  const Eigen::Isometry3d t = pad_pose(g, pad(0, PadSite::Palm), flexed(1.0, 1.0));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.0, 0.0, g.palm_surface_z_m)));
  EXPECT_TRUE(t.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
  // Below the proximal axes, so the fingers close over it.
  EXPECT_LT(t.translation().z(), g.dw_m);
}

TEST_F(KinematicsGeometry, PresetPadsAllHavePoses) {
  const JointAngles q = flexed(0.5);
  for (const TactileLayout& layout : {TactileLayout::pps_robotouch(), TactileLayout::bh8_280()}) {
    for (const PadSpec& p : layout.pads()) {
      const Eigen::Isometry3d t = pad_pose(g, p, q);
      EXPECT_TRUE(t.translation().allFinite()) << p.name;
      EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12) << p.name;
    }
  }
}

}  // namespace
}  // namespace fingerbench::core::kinematics
