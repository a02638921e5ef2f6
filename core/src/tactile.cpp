#include "fingerbench/core/tactile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace fingerbench::core {

TactileLayout::TactileLayout(std::vector<PadSpec> pads) : pads_(std::move(pads)) {
  if (pads_.empty()) throw std::invalid_argument("tactile layout: no pads");
  for (const PadSpec& p : pads_) {
    if (p.rows <= 0 || p.cols <= 0)
      throw std::invalid_argument("tactile layout: pad '" + p.name + "' has no tactels");
    if (!(p.tactel_area_mm2 > 0.0) || !std::isfinite(p.tactel_area_mm2))
      throw std::invalid_argument("tactile layout: pad '" + p.name + "' tactel area must be > 0");
    if (p.finger < 0 || p.finger > kFingerCount)
      throw std::invalid_argument("tactile layout: pad '" + p.name + "' finger must be 0..3");
    if ((p.finger == 0) != (p.site == PadSite::Palm))
      throw std::invalid_argument("tactile layout: pad '" + p.name +
                                  "' must be on the palm exactly when finger is 0");
    const TactelRange range{tactel_count_,
                            tactel_count_ + static_cast<std::size_t>(p.tactel_count())};
    pad_ranges_.push_back(range);
    if (p.finger > 0) finger_ranges_[static_cast<std::size_t>(p.finger - 1)].push_back(range);
    tactel_count_ = range.end;
  }
}

TactileLayout TactileLayout::pps_robotouch() {
  std::vector<PadSpec> pads;
  for (int f = 1; f <= kFingerCount; ++f) {
    const std::string prefix = "F" + std::to_string(f);
    pads.push_back({prefix + "-inner", f, PadSite::Inner, 6, 4, 25.0});   // 24 x 25 mm^2
    pads.push_back({prefix + "-outer", f, PadSite::Outer, 11, 2, 36.0});  // 22 x 36 mm^2
  }
  pads.push_back({"palm", 0, PadSite::Palm, 6, 4, 100.0});  // 24 x 100 mm^2
  return TactileLayout(std::move(pads));
}

TactileLayout TactileLayout::bh8_280() {
  // 24 cells per pad (fact sheet section 3). Cell areas are not published (fact sheet section 7);
  // 8 x 3 cells over a ~40 x 15 mm fingertip pad and ~60 x 40 mm palm are our estimates.
  std::vector<PadSpec> pads;
  for (int f = 1; f <= kFingerCount; ++f)
    pads.push_back({"F" + std::to_string(f) + "-tip", f, PadSite::Fingertip, 8, 3, 25.0});
  pads.push_back({"palm", 0, PadSite::Palm, 6, 4, 100.0});
  return TactileLayout(std::move(pads));
}

std::span<const TactelRange> TactileLayout::finger_ranges(int finger) const {
  if (finger < 1 || finger > kFingerCount) return {};
  return finger_ranges_[static_cast<std::size_t>(finger - 1)];
}

std::size_t TactileLayout::find_pad(const std::string& name) const {
  const auto it =
      std::find_if(pads_.begin(), pads_.end(), [&](const PadSpec& p) { return p.name == name; });
  return static_cast<std::size_t>(it - pads_.begin());
}

double clamp_pressure(double kpa, const SensorRange& range) {
  if (std::isnan(kpa)) return range.min_kpa;
  return std::clamp(kpa, range.min_kpa, range.max_kpa);
}

double quantise_pressure(double kpa, const SensorRange& range) {
  const double clamped = clamp_pressure(kpa, range);
  if (!(range.step_kpa > 0.0)) return clamped;
  const double q = std::round((clamped - range.min_kpa) / range.step_kpa) * range.step_kpa;
  return std::min(range.min_kpa + q, range.max_kpa);
}

FingerValues finger_max_pressure(const TactileLayout& layout,
                                 std::span<const double> pressures_kpa) {
  FingerValues out{};
  for (int f = 1; f <= kFingerCount; ++f) {
    double m = 0.0;
    for (const TactelRange& r : layout.finger_ranges(f)) {
      for (std::size_t i = r.begin; i < r.end && i < pressures_kpa.size(); ++i)
        m = std::max(m, pressures_kpa[i]);
    }
    out[static_cast<std::size_t>(f - 1)] = m;
  }
  return out;
}

}  // namespace fingerbench::core
