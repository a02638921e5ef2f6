#pragma once
// The tactile pad model: turns the geometry of the pads against the object, and the normal force
// Bullet computed on each link, into a pressure map per tactel; then the sensor (sensor_model.hpp:
// 0-140 kPa, 0.7 kPa steps, seeded noise, offset drift and dead tactels). Evaluated at the sensor
// rate (30 Hz, the caller's clock), never at every physics step.
//
// Why geometry: Bullet reports 1-4 contact points per pair, which lights one or two tactels
// (bullet-fcl-notes.md section 2). Here every tactel is a small FCL sphere at its cell centre on
// the pad surface; its signed distance to the object's primitives (FCL primitive-primitive, with
// FCL's exact sphere-box/sphere/cylinder/capsule algorithms, no GJK/EPA) feeds a compliant-layer
// law that gives the SHAPE of the pad's pressure profile, and the profile is scaled so that the
// pad's total force sum(p * A) equals Bullet's normal force on the pad's link. Culling: pads
// with no Bullet force make no query; tactels whose gap to a primitive's bounding box exceeds the
// layer make none either.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "fingerbench/core/kinematics.hpp"
#include "fingerbench/core/tactile.hpp"
#include "fingerbench/objects/object_spec.hpp"
#include "fingerbench/sim/sensor_model.hpp"

namespace fingerbench::sim {

// The tactel grid of one pad in its pad frame (core::kinematics::pad_pose: z = outward normal,
// x along the link towards the tip). Tactel i = row * cols + col; row 0 at the pad's -x end,
// col 0 at its -y end.
struct PadGrid {
  int rows = 0;
  int cols = 0;
  double pitch_along_m = 0.0;   // centre spacing along x
  double pitch_across_m = 0.0;  // centre spacing along y
  double cell_along_m = 0.0;    // sensing cell; cell_along * cell_across = tactel area
  double cell_across_m = 0.0;
  double tactel_area_m2 = 0.0;
  int tactel_count() const { return rows * cols; }
  // Centre of tactel i on the pad surface (z = 0), in the pad frame.
  Eigen::Vector3d tactel_centre(int i) const;
};

// Cells are square (side sqrt(area)) where the link face has room; along the link the pitch is
// shortened to fit 90 % of the link (the PPS outer pad: 11 x 6 mm does not fit a 50 mm distal
// link), and the cell widened across to keep its area. Throws when the pad cannot fit at all.
PadGrid pad_grid(const core::kinematics::HandGeometry& geometry, const core::PadSpec& pad);

// Winkler (bed-of-springs) compliant layer of the given thickness on the link face: the object's
// surface at signed distance d from a tactel compresses the layer by u = thickness - d, and the
// raw pressure is proportional to u^exponent (0 where u <= 0). Only the shape matters: the pad's
// profile is then scaled to Bullet's force. Defaults are estimates (PPS does not publish them).
struct CompliantLayer {
  double thickness_m = 0.001;
  double exponent = 1.0;
  // When Bullet reports force on the link but no tactel is within the layer (Bullet's contact
  // margins), the force is spread with a Gaussian kernel of this std centred on the tactel
  // nearest to the object, if that tactel is within fallback_max_gap_m; beyond, the contact is
  // taken to be off the pad (elsewhere on the link) and the pad reads 0.
  double fallback_sigma_m = 0.004;
  double fallback_max_gap_m = 0.004;
};

// How a pad's map was made in one frame (diagnostics, tests and benchmark counters).
enum class PadMapKind : std::uint8_t { NoForce, Geometric, Kernel, OffPad };
struct PadMapInfo {
  PadMapKind kind = PadMapKind::NoForce;
  int distance_queries = 0;     // FCL signed-distance calls made
  double min_distance_m = 0.0;  // smallest tactel signed distance found (+inf if none queried)
};

// The object's primitives as FCL geometry, and the per-pad pressure law. Not thread-safe (scratch
// buffers); one per trial.
class PadPressureModel {
 public:
  PadPressureModel(const objects::ObjectSpec& object, const CompliantLayer& layer);
  ~PadPressureModel();
  PadPressureModel(PadPressureModel&&) noexcept;
  PadPressureModel& operator=(PadPressureModel&&) noexcept;

  // Pressures (kPa, ideal: unclamped, noiseless) of one pad, written into pressures_kpa (size =
  // grid.tactel_count(), checked). normal_force_n <= 0 gives zeros without any geometry query.
  PadMapInfo compute(const PadGrid& grid, const Eigen::Isometry3d& pad_in_world,
                     const Eigen::Isometry3d& object_in_world, double normal_force_n,
                     std::span<double> pressures_kpa);

  // Signed distance (m, < 0 inside) from the centre of tactel i to the object: the minimum over
  // its primitives (FCL). For tests and tools; not the hot path.
  double tactel_signed_distance(const PadGrid& grid, int tactel,
                                const Eigen::Isometry3d& pad_in_world,
                                const Eigen::Isometry3d& object_in_world) const;

  const CompliantLayer& layer() const { return layer_; }

 private:
  struct Geometry;
  CompliantLayer layer_;
  std::unique_ptr<Geometry> geometry_;
  std::vector<double> distance_m_;  // scratch, one per tactel of the largest pad
};

struct TactileModelConfig {
  CompliantLayer layer{};
  SensorModelConfig sensor{};
};

// The normal force on each pad's link and the poses needed to place the pads, for one frame.
struct ContactState {
  core::kinematics::JointAngles joints;  // hand configuration (the joints Bullet is at)
  // The kinematics' palm frame (origin at the palm base, core/kinematics.hpp) in world; if the
  // Bullet palm body's frame is its centre of mass, compose the offset first.
  Eigen::Isometry3d palm_pose = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d object_pose = Eigen::Isometry3d::Identity();  // ObjectSpec frame in world
  // Total normal force (N) Bullet applied between the object and the link carrying pad i, in
  // layout pad order (the same link may appear for several pads, e.g. a fingertip pad and the
  // outer pad both sit on the distal link). Size = layout pad count (checked).
  std::span<const double> pad_link_normal_force_n;
};

// Bullet's per-link normal forces (vs the object) to the per-pad list ContactState wants: Inner
// pads take their finger's proximal link force, Outer and Fingertip pads the distal link's, the
// palm pad the palm's. out has one entry per layout pad (checked).
void pad_link_forces(const core::TactileLayout& layout, const core::FingerValues& proximal_n,
                     const core::FingerValues& distal_n, double palm_n, std::span<double> out);

class TactileModel {
 public:
  TactileModel(const core::TactileLayout& layout, const core::kinematics::HandGeometry& geometry,
               const objects::ObjectSpec& object, const TactileModelConfig& config);
  // Writes pressures (kPa) of every tactel into frame.pressures_kpa (resized to the layout if
  // needed), and stamps time and seq. Our code allocates nothing after the first call (FCL's
  // GJK allocates internally per query).
  void sample(const ContactState& state, double time_s, std::uint64_t seq,
              core::TactileFrame& frame);
  // The noiseless, unquantised pressure map of the last sample (for tests and plots).
  std::span<const double> ideal_pressures_kpa() const { return ideal_; }
  // Per-pad diagnostics of the last sample, in layout pad order.
  std::span<const PadMapInfo> last_pad_info() const { return pad_info_; }

  const core::TactileLayout& layout() const { return layout_; }
  std::span<const PadGrid> grids() const { return grids_; }
  const SensorModel& sensor() const { return sensor_; }

 private:
  core::TactileLayout layout_;
  core::kinematics::HandGeometry geometry_;
  std::vector<PadGrid> grids_;
  PadPressureModel pressure_;
  SensorModel sensor_;
  std::vector<double> ideal_;
  std::vector<PadMapInfo> pad_info_;
};

}  // namespace fingerbench::sim
