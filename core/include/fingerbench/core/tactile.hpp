#pragma once
// Tactile layouts as data (which pads a hand has, on which finger, how many tactels of which
// area), tactile frames, sensor quantisation helpers and the per-finger maximum the paper uses.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fingerbench/core/types.hpp"

namespace fingerbench::core {

// Where a pad sits. Inner = proximal phalanx, Outer = distal phalanx (the paper's naming).
enum class PadSite : std::uint8_t { Inner, Outer, Fingertip, Palm };

struct PadSpec {
  std::string name;  // e.g. "F1-inner"
  int finger = 0;    // 1..3, or 0 for the palm
  PadSite site = PadSite::Inner;
  int rows = 0;  // tactel grid (rows along the link, cols across); rows*cols = count
  int cols = 0;
  double tactel_area_mm2 = 0.0;
  int tactel_count() const { return rows * cols; }
};

// Range of the tactel vector [begin, end).
struct TactelRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};

// An ordered set of pads. A frame's pressure vector is the concatenation of the pads' tactels
// in this order. Immutable after construction; construction validates the specs.
class TactileLayout {
 public:
  explicit TactileLayout(std::vector<PadSpec> pads);

  // The paper's seven PPS RoboTouch pads: per finger an inner pad (24 tactels, 25 mm^2) and an
  // outer pad (22 tactels, 36 mm^2), and a palm pad (24 tactels, 100 mm^2): 162 tactels.
  static TactileLayout pps_robotouch();
  // The BH8-280's own tactile option: 3 fingertip pads and a palm pad of 24 cells each.
  static TactileLayout bh8_280();

  std::span<const PadSpec> pads() const { return pads_; }
  std::size_t tactel_count() const { return tactel_count_; }
  TactelRange pad_range(std::size_t pad) const { return pad_ranges_[pad]; }
  // Ranges of every pad that belongs to finger f (1..3); empty for the palm.
  std::span<const TactelRange> finger_ranges(int finger) const;
  // Index of the pad named `name`, or pads().size() when there is none.
  std::size_t find_pad(const std::string& name) const;

 private:
  std::vector<PadSpec> pads_;
  std::vector<TactelRange> pad_ranges_;
  std::array<std::vector<TactelRange>, kFingerCount> finger_ranges_;
  std::size_t tactel_count_ = 0;
};

// One tactile sample of every tactel in a layout. Hands keep one frame and overwrite it in place,
// so reading a frame never allocates.
struct TactileFrame {
  double time_s = 0.0;
  std::uint64_t seq = 0;
  std::vector<double> pressures_kpa;  // layout order

  explicit TactileFrame(std::size_t tactels = 0) : pressures_kpa(tactels, 0.0) {}
};

// Sensor characteristics of the PPS pads (paper section 3): 0-140 kPa, 0.7 kPa sensitivity.
struct SensorRange {
  double min_kpa = 0.0;
  double max_kpa = 140.0;
  double step_kpa = 0.7;
};

double clamp_pressure(double kpa, const SensorRange& range = {});
// Rounds to the nearest multiple of the step, after clamping.
double quantise_pressure(double kpa, const SensorRange& range = {});

// Maximum pressure over all tactels of each finger's pads (paper section 3). Palm excluded.
FingerValues finger_max_pressure(const TactileLayout& layout,
                                 std::span<const double> pressures_kpa);

}  // namespace fingerbench::core
