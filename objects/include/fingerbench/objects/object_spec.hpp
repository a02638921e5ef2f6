#pragma once
// An object of the catalogue as plain data: its collision geometry as primitives in the object
// frame, mass properties, surface properties and optional loose inner masses. Loaded from
// objects/data/NAME.yaml by catalogue.hpp; used by sim/ (bodies), the tactile model and the
// planner.
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace fingerbench::objects {

enum class ShapeKind { Box, Sphere, Cylinder, Capsule };
const char* to_string(ShapeKind k);

// One primitive of the object's geometry, in the object frame (origin = the object's reference
// point, usually the geometric centre; z up when the object stands on the table).
struct Primitive {
  ShapeKind kind = ShapeKind::Box;
  // Box: full side lengths (x, y, z). Sphere: radius in x. Cylinder and capsule: radius in x,
  // length along the primitive's own z in z (capsule: the cylindrical part, caps excluded).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// A ball loose inside a hollow object (e.g. the lead ball of the paper's box).
struct InnerMass {
  double radius_m = 0.0;
  double mass_kg = 0.0;
  double friction = 0.5;
  double rolling_friction = 0.001;
  double restitution = 0.1;
  Eigen::Vector3d start_position_m = Eigen::Vector3d::Zero();  // object frame
};

struct ObjectSpec {
  std::string name;
  std::string description;
  std::string source_file;        // where it was loaded from (for errors and provenance)
  std::vector<Primitive> shapes;  // the rigid shell; a hollow object is expanded into plates
  bool hollow = false;
  double wall_thickness_m = 0.0;  // hollow only
  Primitive cavity;      // hollow only: the empty inside (the outer shape shrunk by the wall)
  double mass_kg = 0.0;  // of the shell, inner masses excluded
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();              // object frame
  Eigen::Vector3d inertia_diag_kgm2 = Eigen::Vector3d::Zero();  // principal, about the COM
  // Columns: the principal axes in the object frame (rotation principal -> object). Identity
  // unless the compound is asymmetric enough to have products of inertia (e.g. a tilted part).
  Eigen::Matrix3d inertia_axes = Eigen::Matrix3d::Identity();
  double friction = 0.5;  // lateral Coulomb coefficient against the finger pads
  double rolling_friction = 0.0;
  double spinning_friction = 0.0;
  double restitution = 0.0;
  std::vector<InnerMass> inner_masses;
  // Nominal geometry the planner believes in (same as shapes unless a size error is applied).
  // For a hollow object: the unexpanded outer box or cylinder (exact for FCL), not the plates.
  std::vector<Primitive> outer_shapes;
  double total_mass_kg() const;  // shell + inner masses
  // What touches the fingers: outer_shapes when given, else shapes. Geometry queries (planner,
  // tactile pads, placement) use it, so a hollow object's plates never show their inner faces or
  // the seams between them.
  const std::vector<Primitive>& outer_surface() const;
};

}  // namespace fingerbench::objects
