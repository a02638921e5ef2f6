// TactileModel: places every pad with the hand's kinematics, maps each pad's pressure from the
// geometry and Bullet's link force (tactile_model_pad.cpp), then applies the sensor model.
#include "fingerbench/sim/tactile_model.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace fingerbench::sim {

namespace {

std::vector<PadGrid> make_grids(const core::TactileLayout& layout,
                                const core::kinematics::HandGeometry& geometry) {
  std::vector<PadGrid> grids;
  for (const core::PadSpec& pad : layout.pads()) grids.push_back(pad_grid(geometry, pad));
  return grids;
}

}  // namespace

void pad_link_forces(const core::TactileLayout& layout, const core::FingerValues& proximal_n,
                     const core::FingerValues& distal_n, double palm_n, std::span<double> out) {
  const std::span<const core::PadSpec> pads = layout.pads();
  if (out.size() != pads.size())
    throw std::invalid_argument("tactile model: pad force list has " + std::to_string(out.size()) +
                                " entries, the layout has " + std::to_string(pads.size()) +
                                " pads");
  for (std::size_t k = 0; k < pads.size(); ++k) {
    const auto finger = static_cast<std::size_t>(pads[k].finger - 1);
    switch (pads[k].site) {
      case core::PadSite::Inner:
        out[k] = proximal_n[finger];
        break;
      case core::PadSite::Outer:
      case core::PadSite::Fingertip:
        out[k] = distal_n[finger];
        break;
      case core::PadSite::Palm:
        out[k] = palm_n;
        break;
    }
  }
}

TactileModel::TactileModel(const core::TactileLayout& layout,
                           const core::kinematics::HandGeometry& geometry,
                           const objects::ObjectSpec& object, const TactileModelConfig& config)
    : layout_(layout),
      geometry_(geometry),
      grids_(make_grids(layout_, geometry_)),
      pressure_(object, config.layer),
      sensor_(layout_.tactel_count(), config.sensor),
      ideal_(layout_.tactel_count(), 0.0),
      pad_info_(layout_.pads().size()) {}

void TactileModel::sample(const ContactState& state, double time_s, std::uint64_t seq,
                          core::TactileFrame& frame) {
  const std::span<const core::PadSpec> pads = layout_.pads();
  if (state.pad_link_normal_force_n.size() != pads.size())
    throw std::invalid_argument(
        "tactile model: contact state has " + std::to_string(state.pad_link_normal_force_n.size()) +
        " pad forces, the layout has " + std::to_string(pads.size()) + " pads");
  for (std::size_t k = 0; k < pads.size(); ++k) {
    const core::TactelRange range = layout_.pad_range(k);
    const std::span<double> out(ideal_.data() + range.begin, range.end - range.begin);
    const double force = state.pad_link_normal_force_n[k];
    if (!(force > 0.0)) {  // cull before any kinematics
      std::fill(out.begin(), out.end(), 0.0);
      pad_info_[k] = PadMapInfo{PadMapKind::NoForce, 0, std::numeric_limits<double>::infinity()};
      continue;
    }
    const Eigen::Isometry3d pad_in_world =
        state.palm_pose * core::kinematics::pad_pose(geometry_, pads[k], state.joints);
    pad_info_[k] = pressure_.compute(grids_[k], pad_in_world, state.object_pose, force, out);
  }
  if (frame.pressures_kpa.size() != ideal_.size()) frame.pressures_kpa.resize(ideal_.size());
  sensor_.apply(ideal_, time_s, frame.pressures_kpa);
  frame.time_s = time_s;
  frame.seq = seq;
}

}  // namespace fingerbench::sim
