#include "fingerbench/bench/replay_file.hpp"

#include <bit>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include "fingerbench/core/events.hpp"
#include "fingerbench/io/files.hpp"

namespace fingerbench::bench {

nlohmann::json event_json(const core::Event& e) {
  return {{"time_s", e.time_s},
          {"seq", e.seq},
          {"waypoint", e.waypoint},
          {"finger", e.finger},
          {"action", core::to_string(e.action)},
          {"reason", core::to_string(e.reason)},
          {"pressures_kpa", e.pressures_kpa},
          {"value", e.value}};
}
namespace {

static_assert(std::endian::native == std::endian::little,
              "replay.bin is little-endian; a big-endian host would need byte swaps");

constexpr std::string_view kMagic = "FBREPLAY";
constexpr std::size_t kPreamble = 16;  // magic, version, header length

void put_u32(std::string& out, std::uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  out.append(b, 4);
}

std::uint32_t get_u32(const std::string& in, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, in.data() + at, 4);
  return v;
}

std::size_t padded(std::size_t n) { return (n + 3) / 4 * 4; }

nlohmann::json events_json(const std::vector<core::Event>& events) {
  nlohmann::json out = nlohmann::json::array();
  for (const core::Event& e : events) {
    // The per-frame bookkeeping decisions would swamp the timeline.
    if (e.action == core::Action::Advance || e.action == core::Action::Accept ||
        e.action == core::Action::Skip)
      continue;
    out.push_back(event_json(e));
  }
  return out;
}

nlohmann::json trial_json(const sim::TrialResult& r) {
  const nlohmann::json& p = r.params;
  return {
      {"scenario", r.scenario},
      {"object", r.object},
      {"policy", r.policy},
      {"seed", r.seed},
      {"outcome", sim::to_string(r.outcome)},
      {"stop_finger", r.stop_finger == 0 ? nlohmann::json(nullptr) : nlohmann::json(r.stop_finger)},
      {"thresholds", p.contains("thresholds") ? p["thresholds"] : nlohmann::json(nullptr)},
      {"timeline", p.contains("timeline") ? p["timeline"] : nlohmann::json(nullptr)},
      {"sim_time_s", r.sim_time_s},
      {"slip_mm", r.metrics.slip_mm}};
}

}  // namespace

std::string encode_replay(const sim::TrialResult& r) {
  const sim::ReplayRecording& rec = r.replay;
  if (rec.empty()) throw std::invalid_argument("encode_replay: the trial recorded no replay");
  nlohmann::json channels = nlohmann::json::array();
  for (const sim::ReplayChannel& c : rec.channels)
    channels.push_back({{"name", c.name}, {"offset", c.offset}, {"count", c.count}});
  nlohmann::json phases = nlohmann::json::array();
  for (std::string_view ph : sim::kReplayPhases) phases.push_back(ph);
  const nlohmann::json header = {{"format", "fingerbench-replay"},
                                 {"version", kReplayFormatVersion},
                                 {"rate_hz", rec.rate_hz},
                                 {"frame_count", rec.frame_count()},
                                 {"frame_size", rec.frame_size},
                                 {"channels", channels},
                                 {"phases", phases},
                                 {"scene", rec.scene},
                                 {"events", events_json(r.events)},
                                 {"trial", trial_json(r)}};
  const std::string text = header.dump();
  std::string out(kMagic);
  put_u32(out, kReplayFormatVersion);
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  out += text;
  out.resize(padded(out.size()), '\0');
  const std::size_t bytes = rec.frame_count() * rec.frame_size * sizeof(float);
  out.append(reinterpret_cast<const char*>(rec.frames.data()), bytes);
  return out;
}

ReplayFile read_replay(const std::filesystem::path& path) {
  const std::string bytes = io::read_text_file(path);
  auto fail = [&](const std::string& what) { return io::FileError(path.string() + ": " + what); };
  if (bytes.size() < kPreamble || std::string_view(bytes).substr(0, kMagic.size()) != kMagic)
    throw fail("not a replay file (no FBREPLAY magic)");
  const std::uint32_t version = get_u32(bytes, 8);
  if (version != kReplayFormatVersion)
    throw fail("replay format version " + std::to_string(version) + ", this build reads " +
               std::to_string(kReplayFormatVersion));
  const std::size_t header_bytes = get_u32(bytes, 12);
  if (kPreamble + header_bytes > bytes.size()) throw fail("header runs past the end of the file");
  ReplayFile f;
  try {
    f.header = nlohmann::json::parse(bytes.substr(kPreamble, header_bytes));
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("header: ") + e.what());
  }
  const std::size_t start = padded(kPreamble + header_bytes);
  std::size_t frames = 0, size = 0;
  try {
    frames = f.header.at("frame_count").get<std::size_t>();
    size = f.header.at("frame_size").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("header: ") + e.what());
  }
  const std::size_t expected = frames * size * sizeof(float);
  if (start > bytes.size() || bytes.size() - start != expected)
    throw fail("the frame array holds " +
               std::to_string(start > bytes.size() ? 0 : bytes.size() - start) +
               " bytes, the header announces " + std::to_string(frames) + " frames of " +
               std::to_string(size) + " floats (" + std::to_string(expected) + " bytes)");
  f.frames = bytes.substr(start);
  return f;
}

}  // namespace fingerbench::bench
