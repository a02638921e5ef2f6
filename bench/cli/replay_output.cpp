// The decision table and outcome of the replay commands (moved from cmd_replay.cpp).
#include "replay_output.hpp"

#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "fingerbench/bench/replay_file.hpp"

namespace fingerbench::cli {
namespace {

using core::Event;

std::string finger_label(int finger) { return finger == 0 ? "-" : "F" + std::to_string(finger); }

class TextEventPrinter final : public core::EventSink {
 public:
  TextEventPrinter() {
    std::printf("%9s %6s %5s %6s %-9s %-31s %7s %7s %7s %9s\n", "time_s", "seq", "wp", "finger",
                "action", "reason", "F1_kpa", "F2_kpa", "F3_kpa", "value");
  }
  void on_event(const Event& e) noexcept override {
    std::printf("%9.3f %6llu %5u %6s %-9s %-31s %7.2f %7.2f %7.2f %9.4g\n", e.time_s,
                static_cast<unsigned long long>(e.seq), e.waypoint, finger_label(e.finger).c_str(),
                core::to_string(e.action), core::to_string(e.reason), e.pressures_kpa[0],
                e.pressures_kpa[1], e.pressures_kpa[2], e.value);
  }
};

class JsonEventPrinter final : public core::EventSink {
 public:
  void on_event(const Event& e) noexcept override {
    std::cout << nlohmann::json{{"event", bench::event_json(e)}}.dump() << '\n';
  }
};

std::string end_label(const io::ReplayResult& r) {
  return r.log_ended() ? "log_ended" : core::to_string(r.outcome.end);
}

void print_outcome_text(const io::ReplayResult& r, std::size_t waypoint_count,
                        std::size_t log_frames) {
  const core::TaskOutcome& o = r.outcome;
  std::printf("outcome: %s", end_label(r).c_str());
  if (o.finger != 0) std::printf(" (finger %s)", finger_label(o.finger).c_str());
  if (r.log_ended())
    std::printf(" (the log ran out while the task was still running)");
  else
    std::printf(" at %.3f s", o.time_s);
  std::printf("\n  ticks %llu, frames used %zu of %zu, waypoints %zu of %zu\n",
              static_cast<unsigned long long>(o.ticks), r.frames_used, log_frames, o.waypoints_done,
              waypoint_count);
  std::printf("  readjustments F1 %u, F2 %u, F3 %u\n", o.readjustments[0], o.readjustments[1],
              o.readjustments[2]);
  std::printf("  final pressures F1 %.2f, F2 %.2f, F3 %.2f kPa\n", o.pressures_kpa[0],
              o.pressures_kpa[1], o.pressures_kpa[2]);
}

void print_outcome_json(const io::ReplayResult& r, std::size_t waypoint_count,
                        std::size_t log_frames) {
  const core::TaskOutcome& o = r.outcome;
  const nlohmann::json j = {{"end", end_label(r)},
                            {"finger", o.finger},
                            {"time_s", o.time_s},
                            {"ticks", o.ticks},
                            {"frames_used", r.frames_used},
                            {"log_frames", log_frames},
                            {"waypoints_done", o.waypoints_done},
                            {"waypoint_count", waypoint_count},
                            {"readjustments", o.readjustments},
                            {"pressures_kpa", o.pressures_kpa}};
  std::cout << nlohmann::json{{"outcome", j}}.dump() << '\n';
}

}  // namespace

std::unique_ptr<core::EventSink> make_event_printer(bool json) {
  if (json) return std::make_unique<JsonEventPrinter>();
  return std::make_unique<TextEventPrinter>();
}

void print_replay_outcome(const io::ReplayResult& r, std::size_t waypoint_count,
                          std::size_t log_frames, bool json) {
  if (json)
    print_outcome_json(r, waypoint_count, log_frames);
  else
    print_outcome_text(r, waypoint_count, log_frames);
}

}  // namespace fingerbench::cli
