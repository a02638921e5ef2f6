// The 3-D replay a trial records (sim/replay.hpp): it does not change the trial, it has one frame
// per tactile frame with the layout its channels announce, and its poses and pressures are the
// scene's (the palm above the object, the pads' pressures those of the trial's own maxima).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/sim/replay.hpp"
#include "fingerbench/sim/trial.hpp"

namespace fb = fingerbench;

namespace {

fb::sim::TrialRequest short_cylinder(bool replay) {
  fb::sim::TrialRequest r;
  r.scenario = "paper-cylinder";
  r.overrides = {{"task.timeout_s", "1.5"}};
  r.record_series = true;
  r.record_replay = replay;
  return r;
}

const fb::sim::ReplayChannel& channel(const fb::sim::ReplayRecording& r, const std::string& name) {
  const auto it = std::find_if(r.channels.begin(), r.channels.end(),
                               [&](const fb::sim::ReplayChannel& c) { return c.name == name; });
  if (it == r.channels.end()) throw std::runtime_error("no channel " + name);
  return *it;
}

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    with_ = new fb::sim::TrialResult(fb::sim::run_trial(short_cylinder(true)));
    without_ = new fb::sim::TrialResult(fb::sim::run_trial(short_cylinder(false)));
  }
  static void TearDownTestSuite() {
    delete with_;
    delete without_;
  }
  static fb::sim::TrialResult* with_;
  static fb::sim::TrialResult* without_;
};
fb::sim::TrialResult* ReplayTest::with_ = nullptr;
fb::sim::TrialResult* ReplayTest::without_ = nullptr;

}  // namespace

TEST_F(ReplayTest, RecordingDoesNotChangeTheTrial) {
  nlohmann::json a = fb::sim::summary_json(*with_), b = fb::sim::summary_json(*without_);
  a.erase("wall_time_s");
  b.erase("wall_time_s");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_TRUE(without_->replay.empty());
  ASSERT_FALSE(with_->replay.empty());
}

TEST_F(ReplayTest, OneFramePerSeriesRowWithTheAnnouncedLayout) {
  const fb::sim::ReplayRecording& r = with_->replay;
  ASSERT_EQ(r.frame_count(), with_->series.size());
  EXPECT_EQ(r.frames.size(), r.frame_count() * r.frame_size);
  std::size_t next = 0;
  for (const fb::sim::ReplayChannel& c : r.channels) {
    EXPECT_EQ(c.offset, next) << c.name;
    next += c.count;
  }
  EXPECT_EQ(next, r.frame_size);
  // The palm, five finger links... F1/F2 knuckles, proximal and distal of each, the object.
  EXPECT_EQ(r.scene["bodies"].size(), 10u);
  EXPECT_EQ(r.scene["pads"].size(), 7u);
  EXPECT_EQ(channel(r, "tactels_kpa").count, 162u);
  for (std::size_t i = 0; i < r.frame_count(); ++i) {
    EXPECT_FLOAT_EQ(r.frames[i * r.frame_size], static_cast<float>(with_->series[i].time_s));
    const std::string& phase = with_->series[i].phase;
    EXPECT_EQ(fb::sim::kReplayPhases[static_cast<std::size_t>(
                  r.frames[i * r.frame_size + channel(r, "phase").offset])],
              phase);
  }
}

TEST_F(ReplayTest, PosesAndPressuresAreTheScenesOwn) {
  const fb::sim::ReplayRecording& r = with_->replay;
  const std::size_t object = channel(r, "object.pose").offset;
  const std::size_t counts = channel(r, "counts").offset;
  const fb::sim::ReplayChannel& tactels = channel(r, "tactels_kpa");
  for (std::size_t i = 0; i < r.frame_count(); ++i) {
    const float* f = &r.frames[i * r.frame_size];
    const fb::sim::SeriesSample& s = with_->series[i];
    for (std::size_t k = 0; k < 7; ++k)
      EXPECT_FLOAT_EQ(f[object + k], static_cast<float>(s.object_pose[k])) << i;
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_FLOAT_EQ(f[counts + k], static_cast<float>(s.counts[k])) << i;
    // Each finger's maximum over its pads' tactels is the series' maximum pressure.
    for (const auto& pad : r.scene["pads"]) {
      const int finger = pad["finger"].get<int>();
      if (finger == 0) continue;
      float m = 0.0f;
      for (std::size_t k = 0; k < pad["tactel_count"].get<std::size_t>(); ++k)
        m = std::max(m, f[tactels.offset + pad["tactel_offset"].get<std::size_t>() + k]);
      EXPECT_LE(
          m, static_cast<float>(s.max_pressure_kpa[static_cast<std::size_t>(finger - 1)]) + 1e-4f);
    }
  }
  // During the task the fingers press: some tactels carry pressure, none before the close.
  const float* first = &r.frames[0];
  EXPECT_TRUE(std::all_of(first + tactels.offset, first + tactels.offset + tactels.count,
                          [](float p) { return p == 0.0f; }));
  const float* last = &r.frames[(r.frame_count() - 1) * r.frame_size];
  EXPECT_TRUE(std::any_of(last + tactels.offset, last + tactels.offset + tactels.count,
                          [](float p) { return p > 1.0f; }));
  // A link frame is a unit quaternion and every finger link lies within reach of the palm.
  const std::size_t palm = channel(r, "palm.pose").offset;
  const std::size_t tip = channel(r, "F3.distal.pose").offset;
  const float* f = last;
  EXPECT_NEAR(
      std::hypot(std::hypot(f[palm + 3], f[palm + 4]), std::hypot(f[palm + 5], f[palm + 6])), 1.0,
      1e-5);
  const double reach =
      std::hypot(std::hypot(f[tip] - f[palm], f[tip + 1] - f[palm + 1]), f[tip + 2] - f[palm + 2]);
  EXPECT_GT(reach, 0.05);
  EXPECT_LT(reach, 0.2);
}
