// replay.bin (bench/replay_file.hpp) and the replay page (bench/replay_page.hpp): the file reads
// back what was written, a damaged file is refused with its name and what is wrong, and the page
// is self-contained (three.js inlined, nothing loaded from elsewhere).
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/bench/replay_file.hpp"
#include "fingerbench/bench/replay_page.hpp"
#include "fingerbench/bench/trial_folder.hpp"
#include "fingerbench/io/files.hpp"

namespace fb = fingerbench;

namespace {

// A two-frame replay of three channels, with one decision worth marking and one that is not.
fb::sim::TrialResult small_trial() {
  fb::sim::TrialResult r;
  r.scenario = "made-up";
  r.outcome = fb::sim::TrialOutcome::WeakContactStop;
  r.stop_finger = 2;
  r.params = {{"timeline", {{"task_start_s", 0.5}, {"task_end_s", 1.0}}}};
  r.replay.rate_hz = 30.0;
  r.replay.scene = {{"bodies", nlohmann::json::array()}, {"pads", nlohmann::json::array()}};
  r.replay.channels = {{"time_s", 0, 1}, {"phase", 1, 1}, {"tactels_kpa", 2, 1}};
  r.replay.frame_size = 3;
  r.replay.frames = {0.0f, 0.0f, 0.0f, 1.0f / 30.0f, 2.0f, 12.5f};
  fb::core::Event stop;
  stop.action = fb::core::Action::Stop;
  stop.reason = fb::core::Reason::WeakContact;
  stop.finger = 2;
  stop.time_s = 0.9;
  fb::core::Event advance;
  advance.action = fb::core::Action::Advance;
  r.events = {advance, stop};
  return r;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("fb-replay-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_error(const std::filesystem::path& file) {
  try {
    fb::bench::read_replay(file);
  } catch (const fb::io::FileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ReplayFile, ReadsBackTheFramesAndTheHeader) {
  const auto dir = temp_dir("roundtrip");
  const fb::sim::TrialResult r = small_trial();
  fb::bench::write_trial_folder(dir, r);
  const fb::bench::ReplayFile f = fb::bench::read_replay(dir / "replay.bin");
  EXPECT_EQ(f.header["frame_count"], 2);
  EXPECT_EQ(f.header["frame_size"], 3);
  EXPECT_EQ(f.header["channels"][2]["name"], "tactels_kpa");
  EXPECT_EQ(f.header["trial"]["outcome"], "weak_contact_stop");
  EXPECT_EQ(f.header["trial"]["stop_finger"], 2);
  EXPECT_EQ(f.header["trial"]["timeline"]["task_start_s"], 0.5);
  // The advance is bookkeeping; the stop is a mark.
  ASSERT_EQ(f.header["events"].size(), 1u);
  EXPECT_EQ(f.header["events"][0]["action"], "stop");
  EXPECT_EQ(f.header["events"][0]["reason"], "weak_contact");
  ASSERT_EQ(f.frames.size(), 6 * sizeof(float));
  float back[6];
  std::memcpy(back, f.frames.data(), sizeof back);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(back[i], r.replay.frames[i]) << i;
}

TEST(ReplayFile, AFolderWrittenWithoutAReplayLosesTheOldOne) {
  const auto dir = temp_dir("stale");
  fb::bench::write_trial_folder(dir, small_trial());
  ASSERT_TRUE(std::filesystem::exists(dir / "replay.bin"));
  fb::sim::TrialResult no_replay = small_trial();
  no_replay.replay = {};
  fb::bench::write_trial_folder(dir, no_replay);
  EXPECT_FALSE(std::filesystem::exists(dir / "replay.bin"));
  EXPECT_THROW(fb::bench::encode_replay(no_replay), std::invalid_argument);
}

TEST(ReplayFile, ADamagedFileIsRefusedWithItsNameAndWhy) {
  const auto dir = temp_dir("damaged");
  const std::string good = fb::bench::encode_replay(small_trial());
  const auto write = [&](const std::string& name, const std::string& bytes) {
    fb::io::write_text_file_atomically(dir / name, bytes);
    return dir / name;
  };
  EXPECT_NE(read_error(write("magic.bin", "FBREPLAX" + good.substr(8))).find("no FBREPLAY magic"),
            std::string::npos);
  std::string version = good;
  version[8] = 9;
  EXPECT_NE(read_error(write("version.bin", version)).find("version 9"), std::string::npos);
  const std::string cut = read_error(write("cut.bin", good.substr(0, good.size() - 4)));
  EXPECT_NE(cut.find("cut.bin"), std::string::npos);
  EXPECT_NE(cut.find("announces 2 frames of 3 floats"), std::string::npos);
  EXPECT_NE(read_error(dir / "missing.bin").find("missing.bin"), std::string::npos);
}

TEST(ReplayPage, IsOneSelfContainedFile) {
  const auto dir = temp_dir("page");
  fb::bench::write_trial_folder(dir, small_trial());
  const auto page = fb::bench::write_replay_page(dir);
  EXPECT_EQ(page, dir / "replay.html");
  const std::string html = fb::io::read_text_file(page);
  // three.js and its OrbitControls are inlined, and nothing is fetched: no script or stylesheet
  // comes from a file or a server.
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  EXPECT_NE(html.find("WebGLRenderer"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@@"), std::string::npos);  // every placeholder filled
  // The frames as base64: 24 bytes, 32 digits.
  const std::string marker = "id=\"replay-frames\">";
  const std::size_t at = html.find(marker);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(html.substr(at + marker.size(), 32).find('<'), std::string::npos);
  EXPECT_EQ(html[at + marker.size() + 32], '<');
}

TEST(ReplayPage, NamesAMissingThreeJs) {
  const auto dir = temp_dir("no-three");
  fb::bench::write_trial_folder(dir, small_trial());
  setenv("FINGERBENCH_THREE_DIR", (dir / "nowhere").c_str(), 1);
  try {
    fb::bench::write_replay_page(dir);
    ADD_FAILURE() << "no error without three.js";
  } catch (const fb::io::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("three.min.js"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos);
  }
  unsetenv("FINGERBENCH_THREE_DIR");
  EXPECT_FALSE(std::filesystem::exists(dir / "replay.html"));
}

TEST(ReplayPage, TheReportsHookWritesThePageOnlyForAFolderWithAReplay) {
  const auto with = temp_dir("hook-with");
  fb::bench::write_trial_folder(with, small_trial());
  EXPECT_NE(fb::bench::write_figure_replay(with).find("replay.html"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(with / "replay.html"));
  const auto without = temp_dir("hook-without");
  fb::sim::TrialResult no_replay = small_trial();
  no_replay.replay = {};
  fb::bench::write_trial_folder(without, no_replay);
  EXPECT_EQ(fb::bench::write_figure_replay(without), "");
  EXPECT_FALSE(std::filesystem::exists(without / "replay.html"));
}
