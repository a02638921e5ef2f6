// The series' fingertip positions (what figure6.py draws the object's displacement against): they
// close on the tin, carry it up by the lift height, and hold it within a few mm of its place
// between them.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/sim/trial.hpp"

namespace fb = fingerbench;

namespace {

using Point = std::array<double, 3>;

double distance(const Point& a, const Point& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

Point centroid(const fb::sim::SeriesSample& s) {
  Point c{};
  for (const auto& tip : s.fingertip_m)
    for (std::size_t i = 0; i < 3; ++i) c[i] += tip[i] / 3.0;
  return c;
}

Point object_position(const fb::sim::SeriesSample& s) {
  return {s.object_pose[0], s.object_pose[1], s.object_pose[2]};
}

// The first sample of a phase.
const fb::sim::SeriesSample& first_of(const fb::sim::TrialResult& r, const std::string& phase) {
  for (const auto& s : r.series)
    if (s.phase == phase) return s;
  throw std::runtime_error("no " + phase + " sample");
}

}  // namespace

TEST(SeriesFingertips, CloseOnTheObjectAndCarryItThroughTheLift) {
  fb::sim::TrialRequest r;
  r.scenario = "paper-cylinder";
  r.seed = 1;
  r.overrides = {{"task.timeout_s", "1.0"}};
  r.record_series = true;
  const auto result = fb::sim::run_trial(r);
  ASSERT_FALSE(result.series.empty());
  for (const auto& s : result.series) {
    for (const auto& tip : s.fingertip_m)
      for (double v : tip) ASSERT_TRUE(std::isfinite(v)) << s.time_s;
    // Three distinct fingertips.
    EXPECT_GT(distance(s.fingertip_m[0], s.fingertip_m[2]), 0.01) << s.time_s;
    EXPECT_GT(distance(s.fingertip_m[1], s.fingertip_m[2]), 0.01) << s.time_s;
  }
  const auto& open = result.series.front();
  const auto& lift = first_of(result, "lift");
  const auto& task = first_of(result, "task");
  // Closing brings every fingertip nearer the tin.
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_LT(distance(lift.fingertip_m[f], object_position(lift)),
              distance(open.fingertip_m[f], object_position(open)) - 0.005)
        << "F" << f + 1;
  }
  // The lift (50 mm) raises the fingertips, and the tin with them: its place relative to their
  // centroid changes by far less than the lift.
  const double tips_rise = centroid(task)[2] - centroid(lift)[2];
  EXPECT_NEAR(tips_rise, 0.05, 0.01);
  Point before{}, after{};
  for (std::size_t i = 0; i < 3; ++i) {
    before[i] = object_position(lift)[i] - centroid(lift)[i];
    after[i] = object_position(task)[i] - centroid(task)[i];
  }
  EXPECT_LT(distance(before, after), 0.005);
}
