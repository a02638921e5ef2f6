#include "fingerbench/objects/object_spec.hpp"

namespace fingerbench::objects {

const char* to_string(ShapeKind k) {
  switch (k) {
    case ShapeKind::Box:
      return "box";
    case ShapeKind::Sphere:
      return "sphere";
    case ShapeKind::Cylinder:
      return "cylinder";
    case ShapeKind::Capsule:
      return "capsule";
  }
  return "?";
}

const std::vector<Primitive>& ObjectSpec::outer_surface() const {
  return outer_shapes.empty() ? shapes : outer_shapes;
}

double ObjectSpec::total_mass_kg() const {
  double total = mass_kg;
  for (const InnerMass& m : inner_masses) total += m.mass_kg;
  return total;
}

}  // namespace fingerbench::objects
