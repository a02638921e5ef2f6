// Tactile layouts (paper section 3 and the BH8-280 option), the per-finger maximum and the sensor
// quantisation helpers.
#include "fingerbench/core/tactile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace fingerbench::core {
namespace {

std::size_t tactels_of_finger(const TactileLayout& layout, int finger) {
  std::size_t n = 0;
  for (const TactelRange& r : layout.finger_ranges(finger)) n += r.end - r.begin;
  return n;
}

TEST(TactileLayout, PpsRoboTouchHasSevenPadsAnd162Tactels) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  ASSERT_EQ(layout.pads().size(), 7u);
  // 3 * (24 + 22) + 24 = 162 (paper section 3).
  EXPECT_EQ(layout.tactel_count(), 162u);
  for (int f = 1; f <= 3; ++f) {
    EXPECT_EQ(layout.finger_ranges(f).size(), 2u) << f;
    EXPECT_EQ(tactels_of_finger(layout, f), 46u) << f;
  }
  EXPECT_TRUE(layout.finger_ranges(0).empty());
  EXPECT_TRUE(layout.finger_ranges(4).empty());
  int inner = 0, outer = 0, palm = 0;
  for (const PadSpec& p : layout.pads()) {
    if (p.site == PadSite::Inner) {
      ++inner;
      EXPECT_EQ(p.tactel_count(), 24) << p.name;
      EXPECT_EQ(p.tactel_area_mm2, 25.0) << p.name;
    } else if (p.site == PadSite::Outer) {
      ++outer;
      EXPECT_EQ(p.tactel_count(), 22) << p.name;
      EXPECT_EQ(p.tactel_area_mm2, 36.0) << p.name;
    } else if (p.site == PadSite::Palm) {
      ++palm;
      EXPECT_EQ(p.tactel_count(), 24);
      EXPECT_EQ(p.tactel_area_mm2, 100.0);
      EXPECT_EQ(p.finger, 0);
    }
  }
  EXPECT_EQ(inner, 3);
  EXPECT_EQ(outer, 3);
  EXPECT_EQ(palm, 1);
}

TEST(TactileLayout, PadRangesTileTheFrameInOrder) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  std::size_t next = 0;
  for (std::size_t i = 0; i < layout.pads().size(); ++i) {
    const TactelRange r = layout.pad_range(i);
    EXPECT_EQ(r.begin, next) << i;
    EXPECT_EQ(r.end - r.begin, static_cast<std::size_t>(layout.pads()[i].tactel_count())) << i;
    next = r.end;
  }
  EXPECT_EQ(next, layout.tactel_count());
}

TEST(TactileLayout, Bh8280HasFourPadsOf24Cells) {
  const TactileLayout layout = TactileLayout::bh8_280();
  ASSERT_EQ(layout.pads().size(), 4u);
  EXPECT_EQ(layout.tactel_count(), 96u);
  for (const PadSpec& p : layout.pads()) EXPECT_EQ(p.tactel_count(), 24) << p.name;
  for (int f = 1; f <= 3; ++f) ASSERT_EQ(layout.finger_ranges(f).size(), 1u) << f;
  for (const char* name : {"F1-tip", "F2-tip", "F3-tip"}) {
    const std::size_t i = layout.find_pad(name);
    ASSERT_LT(i, layout.pads().size()) << name;
    EXPECT_EQ(layout.pads()[i].site, PadSite::Fingertip) << name;
  }
}

TEST(TactileLayout, FindPadByName) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  const std::size_t i = layout.find_pad("F2-outer");
  ASSERT_LT(i, layout.pads().size());
  EXPECT_EQ(layout.pads()[i].finger, 2);
  EXPECT_EQ(layout.pads()[i].site, PadSite::Outer);
  EXPECT_EQ(layout.find_pad("F4-inner"), layout.pads().size());
}

TEST(TactileLayout, RejectsBadPads) {
  EXPECT_THROW(TactileLayout(std::vector<PadSpec>{}), std::invalid_argument);
  EXPECT_THROW(TactileLayout({{"empty", 1, PadSite::Inner, 0, 4, 25.0}}), std::invalid_argument);
  EXPECT_THROW(TactileLayout({{"no-area", 1, PadSite::Inner, 2, 2, 0.0}}), std::invalid_argument);
  EXPECT_THROW(TactileLayout({{"F5", 5, PadSite::Inner, 2, 2, 1.0}}), std::invalid_argument);
  // The palm is finger 0 and finger 0 is the palm.
  EXPECT_THROW(TactileLayout({{"odd", 0, PadSite::Inner, 2, 2, 1.0}}), std::invalid_argument);
  EXPECT_THROW(TactileLayout({{"odd", 2, PadSite::Palm, 2, 2, 1.0}}), std::invalid_argument);
  try {
    TactileLayout({{"F1-broken", 1, PadSite::Inner, 0, 4, 25.0}});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("F1-broken"), std::string::npos) << e.what();
  }
}

TEST(FingerMaxPressure, TakesTheMaximumOverBothPadsOfEachFingerAndIgnoresThePalm) {
  const TactileLayout layout = TactileLayout::pps_robotouch();
  std::vector<double> p(layout.tactel_count(), 0.7);
  // F1: maximum on its inner pad; F2: on its outer pad; F3: nothing but the base level.
  p[layout.pad_range(layout.find_pad("F1-inner")).begin + 5] = 31.5;
  p[layout.pad_range(layout.find_pad("F1-outer")).begin] = 12.0;
  p[layout.pad_range(layout.find_pad("F2-outer")).end - 1] = 44.8;
  const TactelRange palm = layout.pad_range(layout.find_pad("palm"));
  for (std::size_t i = palm.begin; i < palm.end; ++i) p[i] = 139.3;
  const FingerValues m = finger_max_pressure(layout, p);
  EXPECT_EQ(m, (FingerValues{31.5, 44.8, 0.7}));
}

TEST(FingerMaxPressure, AnUntouchedFrameIsZero) {
  const TactileLayout layout = TactileLayout::bh8_280();
  const std::vector<double> p(layout.tactel_count(), 0.0);
  EXPECT_EQ(finger_max_pressure(layout, p), FingerValues{});
}

TEST(SensorRange, ClampsToZeroTo140Kpa) {
  EXPECT_EQ(clamp_pressure(-3.0), 0.0);
  EXPECT_EQ(clamp_pressure(150.0), 140.0);
  EXPECT_EQ(clamp_pressure(70.3), 70.3);
  EXPECT_EQ(clamp_pressure(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(clamp_pressure(std::numeric_limits<double>::infinity()), 140.0);
}

TEST(SensorRange, QuantisesToSteps0p7Kpa) {
  const struct {
    double in, out;
  } cases[] = {{0.34, 0.0},    {0.36, 0.7},    {10.0, 9.8}, {10.6, 10.5},
               {139.9, 140.0}, {200.0, 140.0}, {-1.0, 0.0}, {21.0, 21.0}};
  for (const auto& c : cases) {
    const double q = quantise_pressure(c.in);
    EXPECT_NEAR(q, c.out, 1e-9) << c.in;
    const double steps = q / 0.7;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << c.in;
    EXPECT_LE(q, 140.0) << c.in;
  }
}

TEST(SensorRange, QuantisationIsIdempotent) {
  for (double kpa = 0.0; kpa < 141.0; kpa += 0.37) {
    const double q = quantise_pressure(kpa);
    EXPECT_EQ(quantise_pressure(q), q) << kpa;
    EXPECT_LE(std::abs(q - clamp_pressure(kpa)), 0.35 + 1e-9) << kpa;
  }
}

TEST(SensorRange, CustomRangeIsHonoured) {
  const SensorRange r{.min_kpa = 10.0, .max_kpa = 20.0, .step_kpa = 2.0};
  EXPECT_NEAR(quantise_pressure(13.1, r), 14.0, 1e-12);
  EXPECT_EQ(quantise_pressure(5.0, r), 10.0);
  EXPECT_EQ(quantise_pressure(25.0, r), 20.0);
}

}  // namespace
}  // namespace fingerbench::core
