#include "fingerbench/hw/task_log_replay.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>

#include "cycle_decoder.hpp"
#include "fingerbench/core/waypoints.hpp"
#include "fingerbench/hw/can_log_replay.hpp"
#include "fingerbench/hw/host_marks.hpp"

namespace fingerbench::hw {
namespace {

// The hand as the live run's policy saw it, rebuilt from the log; commands are only recorded,
// with BarrettHand's torque rules (ceiling and NaN latch a fault, as live).
class LoggedHand final : public core::Hand {
 public:
  explicit LoggedHand(const TaskMark& task)
      : layout_(core::TactileLayout::bh8_280()),
        frame_(layout_.tactel_count()),
        ceiling_nm_(task.torque_ceiling_nm),
        torque_nm_(task.initial_torque_nm) {}

  const core::TactileLayout& tactile_layout() const override { return layout_; }
  core::MotorCounts positions() override { return positions_; }
  const core::TactileFrame& tactile() override { return frame_; }
  void command_positions(const core::MotorCounts&) override {}
  void set_torque_limit(int finger, double torque_nm) override {
    if (finger < 1 || finger > core::kFingerCount) return;
    if (std::isnan(torque_nm)) {
      latch({core::HandFault::ValueOutOfRange, finger - 1});
      return;
    }
    if (torque_nm > ceiling_nm_) {
      latch({core::HandFault::TorqueOverLimit, finger - 1});
      torque_nm = ceiling_nm_;
    }
    torque_nm_[static_cast<std::size_t>(finger - 1)] = std::max(0.0, torque_nm);
  }
  double torque_limit(int finger) const override {
    if (finger < 1 || finger > core::kFingerCount) return 0.0;
    return torque_nm_[static_cast<std::size_t>(finger - 1)];
  }
  core::FaultStatus fault() const override { return fault_; }
  void make_safe() override {}

  void latch(const core::FaultStatus& f) {
    if (!fault_) fault_ = f;
  }
  void set_positions(const core::MotorCounts& p) { positions_ = p; }
  core::TactileFrame& frame() { return frame_; }

 private:
  core::TactileLayout layout_;
  core::TactileFrame frame_;
  core::MotorCounts positions_{};
  double ceiling_nm_;
  core::FingerValues torque_nm_;
  core::FaultStatus fault_{};
};

// The waypoints as their marks arrive (a live lazy source's are marked before the tick that
// first sees them); references stay valid as the deque grows.
class MarkedWaypoints final : public core::Waypoints {
 public:
  void add(const core::MotorCounts& w) { waypoints_.push_back(w); }
  bool has(std::size_t i) override { return i < waypoints_.size(); }
  const core::MotorCounts& at(std::size_t i) const override { return waypoints_.at(i); }
  std::size_t known_count() const override { return waypoints_.size(); }

 private:
  std::deque<core::MotorCounts> waypoints_;
};

[[noreturn]] void fail_at(std::string_view source, std::size_t line, const std::string& what) {
  throw CandumpError(std::string(source) + ":" + std::to_string(line) + ":1: " + what);
}

}  // namespace

bool has_task_marks(const CandumpLog& log) {
  return std::any_of(log.marks.begin(), log.marks.end(),
                     [](const HostMark& m) { return m.text.rfind("task ", 0) == 0; });
}

TaskLogReplay replay_task_log(const CandumpLog& log, std::string_view source, core::Policy& policy,
                              core::EventSink& events) {
  TaskLogReplay out;
  std::optional<TaskMark> task;
  std::unique_ptr<LoggedHand> hand;
  std::unique_ptr<core::TaskLoop> loop;
  MarkedWaypoints waypoints;
  detail::CycleDecoder cycle;
  bool in_window = false;
  double window_t = 0.0;
  std::size_t window_line = 0;
  std::size_t mark = 0, rec = 0;
  while (mark < log.marks.size() || rec < log.records.size()) {
    const bool take_mark =
        rec == log.records.size() ||
        (mark < log.marks.size() && log.marks[mark].line < log.records[rec].line);
    if (!take_mark) {
      const CandumpRecord& r = log.records[rec++];
      if (!in_window) continue;  // start-up traffic, late replies, the host's commands
      DecodeError e{};
      cycle.add(r, e);
      if (e.code != DecodeErrc::None) ++out.decode_errors;
      continue;
    }
    const HostMark& hm = log.marks[mark++];
    const ParsedMark m = parse_mark(hm, source);
    const bool after_start = loop != nullptr;
    switch (m.kind) {
      case MarkKind::Task:
        if (task) fail_at(source, hm.line, "a second task mark (one task per log)");
        task = m.task;
        cycle.set_position_range(m.task.min_counts, m.task.max_counts);
        hand = std::make_unique<LoggedHand>(*task);
        break;
      case MarkKind::Waypoint:
        if (!task) fail_at(source, hm.line, "waypoint mark before the task mark");
        waypoints.add(m.counts);
        out.waypoints.push_back(m.counts);
        break;
      case MarkKind::Read:
        if (!task) break;  // the start-up's and the approach's cycles are not the task's
        if (in_window) fail_at(source, window_line, "read window never closed");
        in_window = true;
        window_t = m.t;
        window_line = hm.line;
        cycle.begin();
        break;
      case MarkKind::WindowEnd: {
        if (!task) break;
        if (!in_window) fail_at(source, hm.line, "window-end without a read");
        in_window = false;
        ++out.cycles;
        hand->set_positions(cycle.positions());  // live: applied as the replies arrived
        if (m.bus_off) break;                    // live: nothing of this cycle is published
        bool all = true;
        for (std::size_t p = 0; p < task->pads.size(); ++p)
          if (task->pads[p] && !cycle.pad_complete(p)) all = false;
        if (!all) {
          ++out.incomplete_cycles;
          break;
        }
        core::TactileFrame& f = hand->frame();
        cycle.write_pads(task->pads, f.pressures_kpa);
        f.time_s = window_t;
        ++f.seq;
        ++out.tactile_frames;
        break;
      }
      case MarkKind::Fault:
        if (hand) hand->latch(m.fault);
        break;
      case MarkKind::Start:
        if (!task || after_start) fail_at(source, hm.line, "start mark out of place");
        loop = std::make_unique<core::TaskLoop>(*hand, policy, waypoints, events, task->task);
        loop->start(m.t);
        break;
      case MarkKind::Tick:
        if (!after_start) fail_at(source, hm.line, "tick mark before the start mark");
        if (loop->finished()) fail_at(source, hm.line, "tick mark after the task ended");
        loop->tick(m.t);
        out.final_positions = hand->positions();
        break;
      case MarkKind::Other:
        break;
    }
  }
  if (!loop) throw CandumpError(std::string(source) + ": the task never started (no start mark)");
  // Gaps between read cycles, as decode_can_log warns about them.
  const CandumpRecord* previous = nullptr;
  detail::CycleDecoder probe;
  for (const CandumpRecord& r : log.records) {
    DecodeError e{};
    if (probe.add(r, e) != detail::CycleDecoder::Kind::HostReadStart) continue;
    if (previous) {
      std::string w = cycle_gap_warning(*previous, r, task->task.tactile_rate_hz, source);
      if (!w.empty()) out.warnings.push_back(std::move(w));
    }
    previous = &r;
  }
  out.outcome = loop->outcome();
  return out;
}

}  // namespace fingerbench::hw
