// Pad geometry (tactel grid) and the per-pad pressure law: FCL signed distance per tactel after a
// cheap bounding-volume cull, Winkler compliant layer, scaling to Bullet's force, kernel fallback.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "fingerbench/sim/tactile_model.hpp"

namespace fingerbench::sim {

namespace {

// A tactel is a small FCL sphere at its cell centre on the pad surface: FCL's exact sphere-box,
// -sphere, -cylinder and -capsule algorithms then give its signed distance in ~0.5 us. (A box
// cell through GJK/EPA costs ~3 us when apart and ~30 us when penetrating, measured here.) The
// radius is added back, so the result is the signed distance of the cell centre.
constexpr double kTactelRadius_m = 1e-4;
// Fraction of the link face (length and width) a pad may cover.
constexpr double kPadCoverage = 0.9;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct FaceSize {
  double along_m;
  double across_m;
};

FaceSize link_face(const core::kinematics::HandGeometry& g, const core::PadSpec& pad) {
  switch (pad.site) {
    case core::PadSite::Inner:
      return {g.a2_m, g.link_width_m};
    case core::PadSite::Outer:
    case core::PadSite::Fingertip:
      return {g.a3_m, g.link_width_m};
    case core::PadSite::Palm:
      break;
  }
  return {2.0 * g.palm_half_extent_m, 2.0 * g.palm_half_extent_m};
}

}  // namespace

Eigen::Vector3d PadGrid::tactel_centre(int i) const {
  const int row = i / cols;
  const int col = i % cols;
  return {(row - 0.5 * (rows - 1)) * pitch_along_m, (col - 0.5 * (cols - 1)) * pitch_across_m, 0.0};
}

PadGrid pad_grid(const core::kinematics::HandGeometry& geometry, const core::PadSpec& pad) {
  if (pad.rows <= 0 || pad.cols <= 0 || !(pad.tactel_area_mm2 > 0.0))
    throw std::invalid_argument("tactile model: pad '" + pad.name + "' has no tactels or no area");
  const FaceSize face = link_face(geometry, pad);
  PadGrid grid;
  grid.rows = pad.rows;
  grid.cols = pad.cols;
  grid.tactel_area_m2 = pad.tactel_area_mm2 * 1e-6;
  const double side = std::sqrt(grid.tactel_area_m2);
  grid.cell_along_m = std::min(side, kPadCoverage * face.along_m / pad.rows);
  grid.cell_across_m = grid.tactel_area_m2 / grid.cell_along_m;
  grid.pitch_along_m = grid.cell_along_m;
  grid.pitch_across_m = grid.cell_across_m;
  if (grid.cell_across_m * pad.cols > face.across_m)
    throw std::invalid_argument("tactile model: pad '" + pad.name + "' (" +
                                std::to_string(pad.rows) + " x " + std::to_string(pad.cols) +
                                " tactels of " + std::to_string(pad.tactel_area_mm2) +
                                " mm^2) does not fit its link face");
  return grid;
}

// One primitive of the object as FCL geometry, with the half extents of its local bounding box.
struct PadPressureModel::Geometry {
  struct Part {
    std::shared_ptr<fcl::CollisionGeometryd> shape;
    Eigen::Isometry3d pose_in_object;
    Eigen::Vector3d half_extent_m;
  };
  std::vector<Part> parts;
  std::vector<Eigen::Isometry3d> part_in_world;  // scratch, per compute()
  std::vector<Eigen::Isometry3d> world_in_part;

  static Part make_part(const objects::Primitive& p, const std::string& object_name) {
    const double r = p.size.x();
    const auto bad = [&](const char* what) {
      return std::invalid_argument("tactile model: object '" + object_name + "' has a " +
                                   objects::to_string(p.kind) + " with " + what);
    };
    switch (p.kind) {
      case objects::ShapeKind::Box:
        if (!(p.size.minCoeff() > 0.0)) throw bad("a side <= 0");
        // fcl::Box takes FULL side lengths (btBoxShape takes half extents).
        return {std::make_shared<fcl::Boxd>(p.size.x(), p.size.y(), p.size.z()), p.pose,
                0.5 * p.size};
      case objects::ShapeKind::Sphere:
        if (!(r > 0.0)) throw bad("radius <= 0");
        return {std::make_shared<fcl::Sphered>(r), p.pose, Eigen::Vector3d::Constant(r)};
      case objects::ShapeKind::Cylinder:
        if (!(r > 0.0) || !(p.size.z() > 0.0)) throw bad("radius or length <= 0");
        return {std::make_shared<fcl::Cylinderd>(r, p.size.z()), p.pose,
                Eigen::Vector3d(r, r, 0.5 * p.size.z())};
      case objects::ShapeKind::Capsule:
        if (!(r > 0.0) || !(p.size.z() >= 0.0)) throw bad("radius <= 0 or length < 0");
        // fcl::Capsule's length is the cylindrical part, as in ObjectSpec.
        return {std::make_shared<fcl::Capsuled>(r, p.size.z()), p.pose,
                Eigen::Vector3d(r, r, 0.5 * p.size.z() + r)};
    }
    throw bad("an unknown shape kind");
  }

  void place(const Eigen::Isometry3d& object_in_world) {
    part_in_world.resize(parts.size());
    world_in_part.resize(parts.size());
    for (std::size_t j = 0; j < parts.size(); ++j) {
      part_in_world[j] = object_in_world * parts[j].pose_in_object;
      world_in_part[j] = part_in_world[j].inverse();
    }
  }

  // Lower bound on the signed distance of a point to part j: its gap to the part's local bounding
  // box. Cheap; used to skip FCL queries that cannot be within range.
  double lower_bound(std::size_t j, const Eigen::Vector3d& point_world) const {
    const Eigen::Vector3d p = world_in_part[j] * point_world;
    const Eigen::Vector3d outside = (p.cwiseAbs() - parts[j].half_extent_m).cwiseMax(0.0);
    return outside.norm();
  }

  // Signed distance of a tactel (sphere `tactel` at `centre`) to part j, of the sphere's centre.
  // Penetration depth from FCL collide (exact for sphere-primitive), else the unsigned distance:
  // neither needs GJK/EPA. Fresh request results per query (a reused DistanceResult keeps the
  // minimum of earlier queries; bullet-fcl-notes section 3).
  double signed_distance(std::size_t j, const fcl::Sphered& tactel,
                         const Eigen::Vector3d& centre) const {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = centre;
    fcl::CollisionRequestd contact_request(1, /*enable_contact=*/true);
    contact_request.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::CollisionResultd contact;
    fcl::collide(&tactel, pose, parts[j].shape.get(), part_in_world[j], contact_request, contact);
    if (contact.isCollision()) return tactel.radius - contact.getContact(0).penetration_depth;
    fcl::DistanceRequestd request(/*enable_nearest_points=*/false);
    request.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd result;
    fcl::distance(&tactel, pose, parts[j].shape.get(), part_in_world[j], request, result);
    // At exactly touching, collide says apart and distance says -1: that is a zero gap.
    return tactel.radius + std::max(result.min_distance, 0.0);
  }
};

namespace {

Eigen::Vector3d tactel_in_world(const PadGrid& grid, int i, const Eigen::Isometry3d& pad_in_world) {
  return pad_in_world * grid.tactel_centre(i);
}

}  // namespace

PadPressureModel::PadPressureModel(const objects::ObjectSpec& object, const CompliantLayer& layer)
    : layer_(layer), geometry_(std::make_unique<Geometry>()) {
  if (!(layer_.thickness_m > 0.0) || !std::isfinite(layer_.thickness_m))
    throw std::invalid_argument("tactile model: layer thickness_m must be finite and > 0");
  if (!(layer_.exponent > 0.0) || !std::isfinite(layer_.exponent))
    throw std::invalid_argument("tactile model: layer exponent must be finite and > 0");
  if (!(layer_.fallback_sigma_m > 0.0))
    throw std::invalid_argument("tactile model: layer fallback_sigma_m must be > 0");
  if (!(layer_.fallback_max_gap_m >= layer_.thickness_m))
    throw std::invalid_argument("tactile model: layer fallback_max_gap_m must be >= thickness_m");
  if (object.outer_surface().empty())
    throw std::invalid_argument("tactile model: object '" + object.name + "' has no shapes");
  for (const objects::Primitive& p : object.outer_surface())
    geometry_->parts.push_back(Geometry::make_part(p, object.name));
}

PadPressureModel::~PadPressureModel() = default;
PadPressureModel::PadPressureModel(PadPressureModel&&) noexcept = default;
PadPressureModel& PadPressureModel::operator=(PadPressureModel&&) noexcept = default;

double PadPressureModel::tactel_signed_distance(const PadGrid& grid, int tactel,
                                                const Eigen::Isometry3d& pad_in_world,
                                                const Eigen::Isometry3d& object_in_world) const {
  Geometry g = *geometry_;  // const query: place a copy (tests and tools only, not the hot path)
  g.place(object_in_world);
  const fcl::Sphered sphere(kTactelRadius_m);
  const Eigen::Vector3d centre = tactel_in_world(grid, tactel, pad_in_world);
  double d = kInfinity;
  for (std::size_t j = 0; j < g.parts.size(); ++j)
    d = std::min(d, g.signed_distance(j, sphere, centre));
  return d;
}

PadMapInfo PadPressureModel::compute(const PadGrid& grid, const Eigen::Isometry3d& pad_in_world,
                                     const Eigen::Isometry3d& object_in_world,
                                     double normal_force_n, std::span<double> pressures_kpa) {
  const int n = grid.tactel_count();
  if (pressures_kpa.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("tactile model: pad output has " +
                                std::to_string(pressures_kpa.size()) + " tactels, grid has " +
                                std::to_string(n));
  if (!std::isfinite(normal_force_n))
    throw std::invalid_argument("tactile model: normal force is not finite");
  std::fill(pressures_kpa.begin(), pressures_kpa.end(), 0.0);
  PadMapInfo info;
  info.min_distance_m = kInfinity;
  if (!(normal_force_n > 0.0)) return info;  // cull: no Bullet force on this link

  Geometry& g = *geometry_;
  g.place(object_in_world);
  if (distance_m_.size() < static_cast<std::size_t>(n))
    distance_m_.resize(static_cast<std::size_t>(n));
  const std::span<double> distance(distance_m_.data(), static_cast<std::size_t>(n));
  std::fill(distance.begin(), distance.end(), kInfinity);
  const fcl::Sphered sphere(kTactelRadius_m);

  // Queries the (tactel, part) pairs whose cheap lower bound lies in (lo, hi]; the two passes
  // therefore never repeat a query.
  const auto query_pass = [&](double lo, double hi) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d centre = tactel_in_world(grid, i, pad_in_world);
      for (std::size_t j = 0; j < g.parts.size(); ++j) {
        const double bound = g.lower_bound(j, centre);
        if (bound <= lo || bound > hi) continue;
        const double d = g.signed_distance(j, sphere, centre);
        ++info.distance_queries;
        double& di = distance[static_cast<std::size_t>(i)];
        di = std::min(di, d);
      }
    }
  };

  // Scales raw weights so that sum(p * A) equals the force; p in kPa.
  const auto scale_to_force = [&](double weight_sum) {
    const double kpa_per_weight = normal_force_n / (weight_sum * grid.tactel_area_m2) * 1e-3;
    for (double& p : pressures_kpa) p *= kpa_per_weight;
  };

  query_pass(-kInfinity, layer_.thickness_m);
  double weight_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double compression = layer_.thickness_m - distance[static_cast<std::size_t>(i)];
    if (compression <= 0.0) continue;
    const double w = layer_.exponent == 1.0 ? compression : std::pow(compression, layer_.exponent);
    pressures_kpa[static_cast<std::size_t>(i)] = w;
    weight_sum += w;
  }
  if (weight_sum > 0.0) {
    info.kind = PadMapKind::Geometric;
    info.min_distance_m = *std::min_element(distance.begin(), distance.end());
    scale_to_force(weight_sum);
    return info;
  }

  // Bullet sees a contact that the geometry puts just outside the layer: kernel fallback.
  query_pass(layer_.thickness_m, layer_.fallback_max_gap_m);
  const auto nearest = std::min_element(distance.begin(), distance.end());
  info.min_distance_m = *nearest;
  if (!(*nearest <= layer_.fallback_max_gap_m)) {
    info.kind = PadMapKind::OffPad;
    return info;
  }
  info.kind = PadMapKind::Kernel;
  const Eigen::Vector3d centre = grid.tactel_centre(static_cast<int>(nearest - distance.begin()));
  const double inv_two_sigma2 = 1.0 / (2.0 * layer_.fallback_sigma_m * layer_.fallback_sigma_m);
  for (int i = 0; i < n; ++i) {
    const double w = std::exp(-(grid.tactel_centre(i) - centre).squaredNorm() * inv_two_sigma2);
    pressures_kpa[static_cast<std::size_t>(i)] = w;
    weight_sum += w;
  }
  scale_to_force(weight_sum);
  return info;
}

}  // namespace fingerbench::sim
