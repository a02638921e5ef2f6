#include "fingerbench/sim/replay.hpp"

#include <cmath>
#include <limits>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/sim/hand_shapes.hpp"
#include "fingerbench/sim/scene.hpp"
#include "fingerbench/sim/sim_hand.hpp"

namespace fingerbench::sim {
namespace {

namespace kin = core::kinematics;

// A drawn body: a hand link (finger 0 = the palm) or the object.
struct Body {
  std::string name;
  int finger = 0;
  kin::Link link = kin::Link::Proximal;
  bool palm = false;
};

std::vector<Body> make_hand_bodies() {
  std::vector<Body> b{{"palm", 0, kin::Link::Proximal, true}};
  for (int f = 1; f <= core::kFingerCount; ++f) {
    const std::string F = "F" + std::to_string(f);
    if (HandBody::knuckle_link(f) >= 0) b.push_back({F + ".knuckle", f, kin::Link::Knuckle});
    b.push_back({F + ".proximal", f, kin::Link::Proximal});
    b.push_back({F + ".distal", f, kin::Link::Distal});
  }
  return b;
}
const std::vector<Body>& hand_bodies() {
  static const std::vector<Body> bodies = make_hand_bodies();
  return bodies;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json pose7(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
}

nlohmann::json box_json(const LinkBox& b) {
  return {{"size", vec(b.size)}, {"centre", vec(b.centre)}, {"collides", b.collides}};
}

LinkBox box_of(const kin::HandGeometry& g, const Body& b) {
  if (b.palm) return palm_box(g);
  switch (b.link) {
    case kin::Link::Knuckle:
      return knuckle_box(g);
    case kin::Link::Proximal:
      return proximal_box(g);
    case kin::Link::Distal:
      return distal_box(g);
  }
  return {};
}

const char* site_name(core::PadSite s) {
  switch (s) {
    case core::PadSite::Inner:
      return "inner";
    case core::PadSite::Outer:
      return "outer";
    case core::PadSite::Fingertip:
      return "fingertip";
    case core::PadSite::Palm:
      return "palm";
  }
  return "?";
}

// Each pad on the body that carries it, in that body's frame (constant: the pads are rigid on
// their links), with its tactel grid as the tactile model samples it.
nlohmann::json pads_json(const kin::HandGeometry& g, const core::TactileLayout& layout,
                         std::span<const PadGrid> grids) {
  const kin::JointAngles q0{};
  nlohmann::json pads = nlohmann::json::array();
  for (std::size_t i = 0; i < layout.pads().size(); ++i) {
    const core::PadSpec& pad = layout.pads()[i];
    const PadGrid& grid = grids[i];
    std::string body = "palm";
    Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
    if (pad.site != core::PadSite::Palm) {
      const kin::Link l =
          pad.site == core::PadSite::Inner ? kin::Link::Proximal : kin::Link::Distal;
      body =
          "F" + std::to_string(pad.finger) + (l == kin::Link::Proximal ? ".proximal" : ".distal");
      link = kin::link_pose(g, pad.finger, l, q0);
    }
    nlohmann::json centres = nlohmann::json::array();
    for (int t = 0; t < grid.tactel_count(); ++t) {
      const Eigen::Vector3d c = grid.tactel_centre(t);
      centres.push_back({c.x(), c.y()});
    }
    const core::TactelRange range = layout.pad_range(i);
    pads.push_back({{"name", pad.name},
                    {"finger", pad.finger},
                    {"site", site_name(pad.site)},
                    {"body", body},
                    {"pose", pose7(link.inverse() * kin::pad_pose(g, pad, q0))},
                    {"rows", grid.rows},
                    {"cols", grid.cols},
                    {"cell_m", {grid.cell_along_m, grid.cell_across_m}},
                    {"pitch_m", {grid.pitch_along_m, grid.pitch_across_m}},
                    {"tactel_offset", range.begin},
                    {"tactel_count", range.end - range.begin},
                    {"tactels_m", centres}});
  }
  return pads;
}

nlohmann::json object_json(const objects::ObjectSpec& o) {
  nlohmann::json shapes = nlohmann::json::array();
  for (const objects::Primitive& p : o.shapes)
    shapes.push_back(
        {{"kind", objects::to_string(p.kind)}, {"size", vec(p.size)}, {"pose", pose7(p.pose)}});
  nlohmann::json inner = nlohmann::json::array();
  for (const objects::InnerMass& m : o.inner_masses) inner.push_back({{"radius_m", m.radius_m}});
  return {{"name", o.name},        {"description", o.description}, {"hollow", o.hollow},
          {"shapes", shapes},      {"inner_masses", inner},        {"mass_kg", o.mass_kg},
          {"friction", o.friction}};
}

nlohmann::json scene_json(const Scene& scene, const SimHand& hand) {
  const kin::HandGeometry& g = scene.hand().config().geometry;
  nlohmann::json bodies = nlohmann::json::array();
  for (const Body& b : hand_bodies())
    bodies.push_back({{"name", b.name}, {"finger", b.finger}, {"box", box_json(box_of(g, b))}});
  bodies.push_back({{"name", "object"}});
  const TableConfig& t = scene.config().table;
  return {{"bodies", bodies},
          {"pads", pads_json(g, hand.tactile_layout(), hand.tactile_model().grids())},
          {"object", object_json(scene.object().spec())},
          {"table",
           {{"enabled", t.enabled},
            {"top_z_m", t.top_z_m},
            {"centre_m", {t.centre_x_m, t.centre_y_m}},
            {"half_extent_m", t.half_extent_m},
            {"thickness_m", t.thickness_m}}},
          {"gravity_mps2", vec(scene.config().physics.gravity_mps2)},
          {"pressure_range_kpa", {0.0, 140.0}}};
}

void push_pose(std::vector<float>& out, const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()})
    out.push_back(static_cast<float>(v));
}

}  // namespace

ReplayRecorder::ReplayRecorder(const Scene& scene, SimHand& hand, double rate_hz)
    : scene_(scene), hand_(hand) {
  recording_.rate_hz = rate_hz;
  recording_.scene = scene_json(scene, hand);
  std::size_t offset = 0;
  auto add = [&](std::string name, std::size_t count) {
    recording_.channels.push_back({std::move(name), offset, count});
    offset += count;
  };
  add("time_s", 1);
  add("phase", 1);
  for (const auto& b : recording_.scene["bodies"]) add(b["name"].get<std::string>() + ".pose", 7);
  for (std::size_t i = 0; i < scene.object().inner_mass_count(); ++i)
    add("inner" + std::to_string(i) + ".position", 3);
  add("counts", static_cast<std::size_t>(core::kMotorCount));
  add("tactels_kpa", hand.tactile_layout().tactel_count());
  recording_.frame_size = offset;
  recording_.frames.reserve(offset * 2048);
}

void ReplayRecorder::sample(double time_s, std::size_t phase_index) {
  std::vector<float>& out = recording_.frames;
  out.push_back(static_cast<float>(time_s));
  out.push_back(static_cast<float>(phase_index));
  const HandBody& h = scene_.hand();
  const bool finite = h.state_finite();
  const Eigen::Isometry3d palm = h.palm_pose();
  push_pose(out, palm);
  const kin::JointAngles q = h.joint_angles();
  for (const Body& b : hand_bodies()) {
    if (b.palm) continue;
    push_pose(out, palm * kin::link_pose(h.config().geometry, b.finger, b.link, q));
  }
  push_pose(out, scene_.object_pose());
  for (std::size_t i = 0; i < scene_.object().inner_mass_count(); ++i) {
    const Eigen::Vector3d p = scene_.object().inner_mass_position(i);
    for (double v : {p.x(), p.y(), p.z()}) out.push_back(static_cast<float>(v));
  }
  if (finite) {
    for (std::int32_t c : h.motor_counts()) out.push_back(static_cast<float>(c));
  } else {
    out.insert(out.end(), static_cast<std::size_t>(core::kMotorCount),
               std::numeric_limits<float>::quiet_NaN());
  }
  for (double p : hand_.tactile().pressures_kpa) out.push_back(static_cast<float>(p));
}

}  // namespace fingerbench::sim
