#pragma once
// can-utils candump log format, one frame per line: `(SEC.USEC) IFACE ID#DATA`, readable by
// canplayer. SEC is printed with 10 digits, USEC with 6 (candump -N writes 9: accepted too).
// ID is 3 hex digits (standard) or 8 (extended, error frames have 0x20000000 set); DATA is up to
// 8 hex byte pairs, optionally '.'-separated; `#R[len]` is a remote frame. A trailing ` R` / ` T`
// (candump -x direction) is accepted. CAN FD (`##`) is rejected. Lines starting with `#` are
// comments (canplayer skips them too); `# fingerbench ...` comments are the host's marks (see
// HostMark). Timestamps must not go backwards, and must stay exact to 1 us as doubles. Errors
// read SOURCE:LINE:COLUMN: what.
#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fingerbench/hw/can_bus.hpp"

namespace fingerbench::hw {

struct CandumpRecord {
  std::int64_t sec = 0;
  std::int64_t nsec = 0;
  std::string iface;
  std::uint32_t raw_id = 0;  // as written (with 0x20000000 for error frames)
  bool extended = false;
  bool rtr = false;
  bool error_frame = false;
  CanFrame frame;             // id = raw_id & 0x7FF for standard frames
  std::size_t line = 0;       // line number in the source (parse_candump)
  std::size_t id_column = 0;  // column of ID#DATA in that line (parse_candump_line)
  double time_s() const { return static_cast<double>(sec) + static_cast<double>(nsec) * 1e-9; }
};

class CandumpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "(0000000012.345678) can0 583#8186A0809C40" (microseconds, as candump without -N).
std::string format_candump(const CandumpRecord& r);
CandumpRecord parse_candump_line(std::string_view line, std::string_view source,
                                 std::size_t line_no);
// A comment line `# fingerbench TEXT` the host wrote into its own log: where its read cycles,
// loop ticks and waypoints are (can_log_replay.hpp lists them). Other tools skip it.
struct HostMark {
  std::size_t line = 0;
  std::string text;  // TEXT, without the prefix
};

struct CandumpLog {
  std::vector<CandumpRecord> records;
  std::vector<HostMark> marks;  // in line order, interleaved with the records by `line`
};

// Every frame line of `text` and the host's marks; blank lines and other comments are skipped.
CandumpLog parse_candump_log(std::string_view text, std::string_view source);
// The frame lines only.
std::vector<CandumpRecord> parse_candump(std::string_view text, std::string_view source);

// Writes every frame sent and received through it to `out` in candump format, time-stamped with
// the wall clock (as candump does) or `wall_clock` when given. The stream write is the only
// extra cost per frame; use a buffered stream.
class LoggingBus final : public CanBus {
 public:
  using WallClock = std::function<std::chrono::nanoseconds()>;
  LoggingBus(CanBus& inner, std::ostream& out, WallClock wall_clock = {});

  bool send(const CanFrame& frame) override;
  RecvStatus receive(CanFrame& out, std::chrono::microseconds timeout) override;
  void set_filters(std::span<const CanFilter> filters) override { inner_.set_filters(filters); }
  BusState state() const override { return inner_.state(); }
  std::uint64_t error_frames() const override { return inner_.error_frames(); }
  const std::string& name() const override { return inner_.name(); }
  // Writes `# fingerbench MARK` (one line, no newline in `mark`).
  void annotate(std::string_view mark) override;
  bool takes_marks() const override { return true; }

 private:
  void log(const CanFrame& f);
  CanBus& inner_;
  std::ostream& out_;
  WallClock wall_clock_;
};

}  // namespace fingerbench::hw
