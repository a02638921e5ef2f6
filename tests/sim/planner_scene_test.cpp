// The planner's distance scene: link boxes sit where kinematics puts the links (inner face = +y
// at half the thickness), object primitives keep the catalogue's size conventions, and signed
// distances are exact for known gaps and penetrations.
#include <cmath>
#include <random>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>

#include <gtest/gtest.h>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/sim/planner.hpp"
#include "planner_test_objects.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

kin::JointAngles some_angles() {
  kin::JointAngles q;
  q.spread_rad = 0.3;
  q.proximal_rad = {0.4, 0.9, 1.2};
  q.distal_rad = {0.1, 0.3, 0.4};
  return q;
}

// A pose `gap_m` beyond the inner (+y) face of a link, half-way along it, offset by `extra_y_m`
// (the object's own half-size towards the face).
Eigen::Isometry3d beyond_inner_face(const kin::HandGeometry& g, int finger, kin::Link link,
                                    double gap_m, double extra_y_m) {
  const double length = link == kin::Link::Distal ? g.a3_m : g.a2_m;
  const double half_thickness =
      0.5 * (link == kin::Link::Distal ? g.distal_thickness_m : g.proximal_thickness_m);
  Eigen::Isometry3d pose = kin::link_pose(g, finger, link, some_angles());
  pose.translate(Eigen::Vector3d(0.5 * length, half_thickness + gap_m + extra_y_m, 0.0));
  return pose;
}

struct Case {
  objects::ObjectSpec object;
  double half_size_y_m;  // the object's extent from its origin towards the face
  Eigen::Matrix3d rotation;
};

std::vector<Case> cases() {
  const Eigen::Matrix3d axis_along_link =
      Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitY()).matrix();
  return {
      {test::ball(), 0.0425, Eigen::Matrix3d::Identity()},
      {test::block(), 0.035, Eigen::Matrix3d::Identity()},  // full side y 0.07
      {test::tin(), 0.0381, Eigen::Matrix3d::Identity()},   // axis across the link
      {test::tin(), 0.0381, axis_along_link},               // axis along the link
  };
}

TEST(PlannerScene, SignedDistanceToEachLinkMatchesAKnownGap) {
  const kin::HandGeometry g;
  for (const Case& c : cases()) {
    const ContactScene scene(c.object, g);
    for (int finger = 1; finger <= 3; ++finger) {
      for (kin::Link link : {kin::Link::Proximal, kin::Link::Distal}) {
        // Penetrations exercise each depth measure: the 0.25, 1 and 4 mm shrunk boxes and MPR.
        for (double gap : {0.003, 0.0005, -0.0002, -0.0005, -0.003, -0.006}) {
          Eigen::Isometry3d pose = beyond_inner_face(g, finger, link, gap, c.half_size_y_m);
          pose.linear() = pose.linear() * c.rotation;
          const double d = scene.link_distance(finger, link, some_angles(), pose);
          EXPECT_NEAR(d, gap, 2e-6) << c.object.name << " finger " << finger << " link "
                                    << static_cast<int>(link) << " gap " << gap;
        }
      }
    }
  }
}

TEST(PlannerScene, FingerContactReportsTheNearestLinkAndWhereAlongIt) {
  const kin::HandGeometry g;
  // A small ball near the distal link's inner face, clear of the proximal link.
  const auto small_ball =
      test::single_primitive("small", objects::ShapeKind::Sphere, {0.005, 0, 0});
  const ContactScene scene(small_ball, g);
  const Eigen::Isometry3d pose = beyond_inner_face(g, 3, kin::Link::Distal, 0.001, 0.005);
  const FingerContact c = scene.finger_contact(3, some_angles(), pose);
  EXPECT_EQ(c.link, kin::Link::Distal);
  EXPECT_NEAR(c.along_link_m, 0.5 * g.a3_m, 1e-6);
  EXPECT_NEAR(c.distance_m, 0.001, 1e-6);
}

// The rolling planner's solver probes deep, tilted penetrations; libccd's EPA aborted the process
// on some (signed distance of a penetrating box and cylinder). Over random poses around a link,
// every distance is finite and its sign agrees with FCL's collision test.
TEST(PlannerScene, PenetrationsAreMeasuredWithoutAbortAndAgreeWithCollision) {
  const kin::HandGeometry g;
  const std::vector<objects::ObjectSpec> objects = {
      test::tin(), test::block(),
      test::single_primitive("capsule", objects::ShapeKind::Capsule, {0.02, 0.0, 0.06}),
      test::single_primitive("disc", objects::ShapeKind::Cylinder, {0.03, 0.0, 0.004})};
  const fcl::Boxd link_box(g.a2_m, g.proximal_thickness_m, g.link_width_m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int penetrating = 0;
  for (const objects::ObjectSpec& object : objects) {
    const ContactScene scene(object, g);
    const objects::Primitive& p = object.shapes.front();
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    if (p.kind == objects::ShapeKind::Box) {
      geometry = std::make_shared<fcl::Boxd>(p.size.x(), p.size.y(), p.size.z());
    } else if (p.kind == objects::ShapeKind::Capsule) {
      geometry = std::make_shared<fcl::Capsuled>(p.size.x(), p.size.z());
    } else {
      geometry = std::make_shared<fcl::Cylinderd>(p.size.x(), p.size.z());
    }
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Quaterniond turn =
          Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
      const Eigen::Isometry3d link = kin::link_pose(g, 1, kin::Link::Proximal, some_angles());
      const Eigen::Vector3d inward = link.linear() * Eigen::Vector3d::UnitY();
      Eigen::Isometry3d pose = beyond_inner_face(g, 1, kin::Link::Proximal, 0.0, 0.0);
      pose.translate(Eigen::Vector3d(0.02 * unit(rng), 0.0, 0.01 * unit(rng)));
      pose.linear() = turn.matrix();
      const double reach = 0.5 * p.size.maxCoeff();
      for (double shift = reach + 0.002; shift > reach - 0.012; shift -= 0.0005) {
        Eigen::Isometry3d at = pose;
        at.translation() += shift * inward;
        const double d = scene.link_distance(1, kin::Link::Proximal, some_angles(), at);
        ASSERT_TRUE(std::isfinite(d)) << object.name << " trial " << trial << " shift " << shift;
        Eigen::Isometry3d box_pose = link;
        box_pose.translate(Eigen::Vector3d(0.5 * g.a2_m, 0.0, 0.0));
        fcl::CollisionRequestd request;
        fcl::CollisionResultd result;
        fcl::collide(&link_box, box_pose, geometry.get(), at, request, result);
        // GJK's tolerance decides exact touching either way.
        if (result.isCollision()) {
          EXPECT_LE(d, 1e-6) << object.name << " trial " << trial << " shift " << shift;
        } else {
          EXPECT_GE(d, -1e-6) << object.name << " trial " << trial << " shift " << shift;
        }
        penetrating += d < -0.004 ? 1 : 0;  // past the largest shrink radius: MPR's depth
      }
    }
  }
  EXPECT_GT(penetrating, 100);  // the sweep did reach beyond every shrink radius
}

TEST(PlannerScene, SizeScaleGrowsTheObjectAboutItsOrigin) {
  const kin::HandGeometry g;
  const double gap = 0.004;
  // A ball 4 mm beyond the face touches it when believed (0.0425 + 0.004) / 0.0425 as large.
  const ContactScene scene(test::ball(), g, (0.0425 + gap) / 0.0425);
  const Eigen::Isometry3d pose = beyond_inner_face(g, 1, kin::Link::Proximal, gap, 0.0425);
  EXPECT_NEAR(scene.link_distance(1, kin::Link::Proximal, some_angles(), pose), 0.0, 2e-6);
}

TEST(PlannerScene, RejectsInvalidObjects) {
  const kin::HandGeometry g;
  objects::ObjectSpec empty;
  empty.name = "nothing";
  EXPECT_THROW(ContactScene(empty, g), std::invalid_argument);
  const auto flat = test::single_primitive("flat", objects::ShapeKind::Box, {0.05, 0.0, 0.05});
  try {
    ContactScene scene(flat, g);
    FAIL() << "a zero-size box was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shapes[0]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ContactScene(test::ball(), g, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace fingerbench::sim
