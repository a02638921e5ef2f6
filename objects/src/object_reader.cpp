#include "object_reader.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/objects/hollow.hpp"
#include "fingerbench/objects/mass_properties.hpp"

namespace fingerbench::objects::detail {
namespace {

enum class ShapeChoice { Box, Sphere, Cylinder, Capsule, Compound };

ShapeChoice read_shape_choice(const io::ConfigMap& map) {
  return map.enumeration<ShapeChoice>("shape", {{"box", ShapeChoice::Box},
                                                {"sphere", ShapeChoice::Sphere},
                                                {"cylinder", ShapeChoice::Cylinder},
                                                {"capsule", ShapeChoice::Capsule},
                                                {"compound", ShapeChoice::Compound}});
}

ShapeKind to_kind(ShapeChoice c) {
  switch (c) {
    case ShapeChoice::Box:
      return ShapeKind::Box;
    case ShapeChoice::Sphere:
      return ShapeKind::Sphere;
    case ShapeChoice::Cylinder:
      return ShapeKind::Cylinder;
    case ShapeChoice::Capsule:
      return ShapeKind::Capsule;
    case ShapeChoice::Compound:
      break;
  }
  throw std::logic_error("to_kind: compound is not a primitive");
}

// size: box {x, y, z}; sphere {radius}; cylinder {radius, height}; capsule {radius,
// cylinder_length} (the straight part, caps excluded, may be 0).
Eigen::Vector3d read_size(const io::ConfigMap& map, ShapeKind kind) {
  const io::ConfigMap size = map.mapping("size");
  switch (kind) {
    case ShapeKind::Box:
      return {size.positive("x"), size.positive("y"), size.positive("z")};
    case ShapeKind::Sphere: {
      const double r = size.positive("radius");
      return {r, r, r};
    }
    case ShapeKind::Cylinder: {
      const double r = size.positive("radius");
      return {r, r, size.positive("height")};
    }
    case ShapeKind::Capsule: {
      const double r = size.positive("radius");
      return {r, r, size.non_negative("cylinder_length")};
    }
  }
  throw std::logic_error("read_size: unknown kind");
}

// pose: {xyz: [x, y, z] in m, rpy: [roll, pitch, yaw] in rad}: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d read_pose(const io::ConfigMap& part) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const std::optional<io::ConfigMap> map = part.optional_mapping("pose");
  if (!map) return pose;
  const Eigen::Vector3d xyz = map->vector3("xyz", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = map->vector3("rpy", Eigen::Vector3d::Zero());
  pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

// Either `mass` (kg) or `density` (kg/m³), exactly one. Returns the density for `volume_m3`.
double read_density(const io::ConfigMap& map, double volume, const char* what) {
  const bool has_mass = map.has("mass");
  const bool has_density = map.has("density");
  if (has_mass && has_density) map.get("density").fail("give mass or density, not both");
  if (has_mass) return map.positive("mass") / volume;
  if (has_density) return map.positive("density");
  map.value().fail(std::string(what) + " needs 'mass' (kg) or 'density' (kg/m^3)");
}

struct Parts {
  std::vector<Primitive> primitives;
  std::vector<double> densities_kg_m3;  // per part, or empty: one density for the whole object
};

// A compound's parts. Either every part gives its own `mass` or `density` (then an object `mass`,
// if any, scales them to that total, e.g. for a --set) or none does (then the object's mass or
// density is spread uniformly by volume).
Parts read_parts(const io::ConfigMap& root) {
  Parts parts;
  const std::vector<io::ConfigValue> items = root.sequence("parts", /*required=*/true);
  if (items.empty()) root.get("parts").fail("a compound needs at least one part");
  std::size_t with_mass = 0;
  for (const io::ConfigValue& item : items) {
    const io::ConfigMap part = item.as_mapping();
    const ShapeChoice choice = read_shape_choice(part);
    if (choice == ShapeChoice::Compound) part.get("shape").fail("parts cannot be compounds");
    Primitive p;
    p.kind = to_kind(choice);
    p.size = read_size(part, p.kind);
    p.pose = read_pose(part);
    parts.primitives.push_back(p);
    const bool own_mass = part.has("mass") || part.has("density");
    if (own_mass) {
      parts.densities_kg_m3.push_back(read_density(part, volume_m3(p), "a part"));
      ++with_mass;
    }
    if (with_mass > 0 && with_mass != parts.primitives.size()) {
      item.fail("give every part a mass or density, or none");
    }
  }
  if (with_mass > 0 && root.has("density")) {
    root.get("density").fail("the parts give their own masses; remove the object's density");
  }
  if (with_mass > 0 && root.has("mass")) {  // the parts' masses become weights of the total
    double total = 0.0;
    for (std::size_t i = 0; i < parts.primitives.size(); ++i) {
      total += parts.densities_kg_m3[i] * volume_m3(parts.primitives[i]);
    }
    const double factor = root.positive("mass") / total;
    for (double& density : parts.densities_kg_m3) density *= factor;
  }
  return parts;
}

std::string describe(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string describe(const Eigen::Vector3d& v) {
  return "[" + describe(v.x()) + ", " + describe(v.y()) + ", " + describe(v.z()) + "]";
}

struct Shell {
  std::vector<Primitive> outer;     // nominal geometry
  std::vector<Primitive> solid;     // what collides
  std::optional<Primitive> cavity;  // hollow only
  double wall_m = 0.0;
  std::vector<double> part_densities_kg_m3;  // compound parts with their own masses
};

Shell read_shell(const io::ConfigMap& root) {
  Shell shell;
  const ShapeChoice choice = read_shape_choice(root);
  if (choice == ShapeChoice::Compound) {
    Parts parts = read_parts(root);
    shell.outer = std::move(parts.primitives);
    shell.part_densities_kg_m3 = std::move(parts.densities_kg_m3);
  } else {
    Primitive p;
    p.kind = to_kind(choice);
    p.size = read_size(root, p.kind);
    shell.outer = {p};
  }
  const std::optional<io::ConfigMap> hollow = root.optional_mapping("hollow");
  if (!hollow) {
    shell.solid = shell.outer;
    return shell;
  }
  if (choice == ShapeChoice::Compound || !can_be_hollow(shell.outer.front().kind)) {
    hollow->value().fail("only a box or a cylinder can be hollow");
  }
  shell.wall_m = hollow->positive("wall_thickness");
  // Only a cylinder has segments; for a box the key stays unread and finish() reports it.
  const int segments =
      shell.outer.front().kind == ShapeKind::Cylinder
          ? static_cast<int>(hollow->integer("segments", kDefaultCylinderSegments, 3, 1024))
          : 0;
  try {
    shell.cavity = cavity_of(shell.outer.front(), shell.wall_m);
    shell.solid = shell_primitives(shell.outer.front(), shell.wall_m, segments);
  } catch (const std::invalid_argument& e) {
    hollow->get("wall_thickness").fail(e.what());
  }
  return shell;
}

void read_inner_masses(const io::ConfigMap& root, ObjectSpec& spec) {
  const std::vector<io::ConfigValue> items = root.sequence("inner_masses");
  if (!items.empty() && !spec.hollow) {
    root.get("inner_masses").fail("inner masses need a hollow object (add 'hollow')");
  }
  for (const io::ConfigValue& item : items) {
    const io::ConfigMap map = item.as_mapping();
    InnerMass m;
    m.radius_m = map.positive("radius");
    Primitive ball;
    ball.kind = ShapeKind::Sphere;
    ball.size = Eigen::Vector3d::Constant(m.radius_m);
    m.mass_kg = read_density(map, volume_m3(ball), "an inner mass") * volume_m3(ball);
    m.friction = map.non_negative("friction", m.friction);
    m.rolling_friction = map.non_negative("rolling_friction", m.rolling_friction);
    m.restitution = map.number("restitution", m.restitution, {.min = 0.0, .max = 1.0});
    if (clearance_m(spec.cavity, spec.cavity.pose.translation(), m.radius_m) < 0.0) {
      map.get("radius").fail("a ball of radius " + describe(m.radius_m) +
                             " m cannot fit anywhere inside the cavity " +
                             describe(spec.cavity.size) + " (" + to_string(spec.cavity.kind) + ")");
    }
    const std::optional<io::ConfigValue> start = map.find("start_position");
    m.start_position_m = start ? start->as_vector3() : spec.cavity.pose.translation();
    const double clearance = clearance_m(spec.cavity, m.start_position_m, m.radius_m);
    if (clearance < -1e-9) {
      const std::string what = "a ball of radius " + describe(m.radius_m) + " m at " +
                               describe(m.start_position_m) +
                               " does not fit inside the cavity (overlaps a wall by " +
                               describe(-clearance * 1e3) + " mm)";
      if (start) start->fail(what);
      map.value().fail(what + "; give a start_position");
    }
    for (const InnerMass& other : spec.inner_masses) {
      if ((other.start_position_m - m.start_position_m).norm() < other.radius_m + m.radius_m) {
        item.fail("inner mass overlaps an earlier inner mass");
      }
    }
    spec.inner_masses.push_back(m);
  }
}

void assign_mass_properties(const io::ConfigMap& root, const Shell& shell, ObjectSpec& spec) {
  std::vector<MassProperties> parts;
  if (!shell.part_densities_kg_m3.empty()) {
    for (std::size_t i = 0; i < shell.outer.size(); ++i) {
      parts.push_back(solid_mass_properties(shell.outer[i], shell.part_densities_kg_m3[i]));
    }
  } else {
    double volume = 0.0;
    for (const Primitive& p : shell.outer) volume += volume_m3(p);
    if (shell.cavity) volume -= volume_m3(*shell.cavity);
    const double density = read_density(root, volume, "an object");
    for (const Primitive& p : shell.outer) parts.push_back(solid_mass_properties(p, density));
    if (shell.cavity) parts.push_back(scaled(solid_mass_properties(*shell.cavity, density), -1.0));
  }
  const MassProperties total = combine(parts);
  spec.mass_kg = total.mass_kg;
  spec.com_m = total.com_m;
  const std::optional<io::ConfigValue> given = root.find("inertia");
  if (given) {  // principal moments about the COM, along the object axes
    spec.inertia_diag_kgm2 = given->as_vector3();
    if (!satisfies_triangle_inequality(spec.inertia_diag_kgm2)) {
      given->fail("principal moments must be positive and satisfy Ia + Ib >= Ic");
    }
    return;
  }
  const PrincipalInertia principal = principal_inertia(total.inertia_kgm2);
  spec.inertia_diag_kgm2 = principal.moments_kgm2;
  spec.inertia_axes = principal.axes;
}

}  // namespace

ObjectSpec read_object(const io::ConfigMap& root, const std::string& source_file) {
  ObjectSpec spec;
  spec.source_file = source_file;
  spec.name = root.string("name");
  if (spec.name.empty()) root.get("name").fail("must not be empty");
  spec.description = root.string("description");
  const Shell shell = read_shell(root);
  spec.shapes = shell.solid;
  spec.outer_shapes = shell.outer;
  spec.hollow = shell.cavity.has_value();
  if (shell.cavity) spec.cavity = *shell.cavity;
  spec.wall_thickness_m = shell.wall_m;
  assign_mass_properties(root, shell, spec);
  spec.friction = root.non_negative("friction");
  spec.rolling_friction = root.non_negative("rolling_friction", 0.0);
  spec.spinning_friction = root.non_negative("spinning_friction", 0.0);
  spec.restitution = root.number("restitution", 0.0, {.min = 0.0, .max = 1.0});
  read_inner_masses(root, spec);
  root.finish();
  return spec;
}

}  // namespace fingerbench::objects::detail
