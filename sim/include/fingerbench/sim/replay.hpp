#pragma once
// The 3-D replay of a trial: at the tactile rate, the poses of the palm and of every finger link,
// of the object and its inner masses, every tactel's pressure, the motor counts and the phase, as
// float32 frames; and the scene as the simulator built it (link boxes, pads and their tactel
// grids, the object's primitives, the table) to draw them with. bench/replay_file.hpp writes it
// to a trial folder, `fingerbench view` draws it.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace fingerbench::sim {

class Scene;
class SimHand;

// The phases of a trial, in order; a frame's "phase" channel is the index into this list.
inline constexpr std::array<std::string_view, 4> kReplayPhases = {"close", "lift", "task", "hold"};

// One channel group of a frame: `count` consecutive floats starting at `offset`.
struct ReplayChannel {
  std::string name;
  std::size_t offset = 0;
  std::size_t count = 0;
};

struct ReplayRecording {
  nlohmann::json scene;                 // see ReplayRecorder::scene_json
  std::vector<ReplayChannel> channels;  // the layout of one frame
  std::size_t frame_size = 0;           // floats per frame
  std::vector<float> frames;            // frame-major, frame_count() * frame_size floats
  double rate_hz = 0.0;
  std::size_t frame_count() const { return frame_size == 0 ? 0 : frames.size() / frame_size; }
  bool empty() const { return frames.empty(); }
};

// Samples the scene into a ReplayRecording. Channels, in order: time_s (1), phase (1), one
// pose per body of scene_json()["bodies"] (7 each: x y z in m, qw qx qy qz; world frame), the
// inner masses' centres (3 each, world, m), motor counts F1 F2 F3 SPREAD (4), every tactel's
// pressure in the hand's layout order (kPa).
class ReplayRecorder {
 public:
  ReplayRecorder(const Scene& scene, SimHand& hand, double rate_hz);
  // Appends one frame of the scene as it is now.
  void sample(double time_s, std::size_t phase_index);
  ReplayRecording take() { return std::move(recording_); }

 private:
  const Scene& scene_;
  SimHand& hand_;
  ReplayRecording recording_;
};

}  // namespace fingerbench::sim
