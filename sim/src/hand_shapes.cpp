#include "fingerbench/sim/hand_shapes.hpp"

namespace fingerbench::sim {

namespace kin = core::kinematics;

LinkBox proximal_box(const kin::HandGeometry& g) {
  return {{g.a2_m, g.proximal_thickness_m, g.link_width_m}, {0.5 * g.a2_m, 0.0, 0.0}, true};
}
LinkBox distal_box(const kin::HandGeometry& g) {
  return {{g.a3_m, g.distal_thickness_m, g.link_width_m}, {0.5 * g.a3_m, 0.0, 0.0}, true};
}
LinkBox knuckle_box(const kin::HandGeometry& g) {
  return {{g.a1_m, g.link_width_m, g.link_width_m}, {0.5 * g.a1_m, 0.0, 0.0}, false};
}
LinkBox palm_box(const kin::HandGeometry& g) {
  return {{2.0 * g.palm_half_extent_m, 2.0 * g.palm_half_extent_m, g.palm_surface_z_m},
          {0.0, 0.0, 0.5 * g.palm_surface_z_m},
          true};
}

}  // namespace fingerbench::sim
