#include "fingerbench/hw/host_marks.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace fingerbench::hw {
namespace {

// A mark line reads "# fingerbench TEXT": TEXT starts at this column.
constexpr std::size_t kTextColumn = 15;

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <typename T, std::size_t N>
std::string joined(const std::array<T, N>& values) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ',';
    if constexpr (std::is_floating_point_v<T>)
      s += exact(values[i]);
    else
      s += std::to_string(static_cast<long long>(values[i]));
  }
  return s;
}

class MarkReader {
 public:
  MarkReader(const HostMark& mark, std::string_view source) : mark_(mark), source_(source) {}

  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw CandumpError(std::string(source_) + ":" + std::to_string(mark_.line) + ":" +
                       std::to_string(kTextColumn + offset) + ": host mark '" + mark_.text +
                       "': " + what);
  }
  // The value of `key=` among the space-separated fields.
  std::pair<std::string_view, std::size_t> field(std::string_view key) const {
    const std::string_view text = mark_.text;
    const std::string needle = " " + std::string(key) + "=";
    const std::size_t at = text.find(needle);
    if (at == std::string_view::npos) fail(0, "missing " + std::string(key) + "=");
    const std::size_t begin = at + needle.size();
    const std::size_t end = text.find(' ', begin);
    return {text.substr(begin, end == std::string_view::npos ? end : end - begin), begin};
  }
  double number(std::string_view text, std::size_t offset) const {
    const std::string s(text);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
      fail(offset, "'" + s + "' is not a number");
    return v;
  }
  double number_field(std::string_view key) const {
    const auto [text, offset] = field(key);
    return number(text, offset);
  }
  template <typename T, std::size_t N>
  std::array<T, N> list(std::string_view text, std::size_t offset) const {
    std::array<T, N> out{};
    std::size_t i = 0, begin = 0;
    for (; i < N; ++i) {
      const std::size_t comma = text.find(',', begin);
      const std::string_view item =
          text.substr(begin, comma == std::string_view::npos ? comma : comma - begin);
      const double v = number(item, offset + begin);
      if constexpr (std::is_floating_point_v<T>) {
        out[i] = v;
      } else {
        if (v != static_cast<double>(static_cast<T>(v)))
          fail(offset + begin, "'" + std::string(item) + "' is not an integer");
        out[i] = static_cast<T>(v);
      }
      if (comma == std::string_view::npos) break;
      begin = comma + 1;
    }
    if (i + 1 != N || text.find(',', begin) != std::string_view::npos)
      fail(offset, "expected " + std::to_string(N) + " comma-separated values");
    return out;
  }
  template <typename T, std::size_t N>
  std::array<T, N> list_field(std::string_view key) const {
    const auto [text, offset] = field(key);
    return list<T, N>(text, offset);
  }

 private:
  const HostMark& mark_;
  std::string_view source_;
};

const char* kind_word(MarkKind k) {
  switch (k) {
    case MarkKind::Read:
      return "read";
    case MarkKind::Start:
      return "start";
    case MarkKind::Tick:
      return "tick";
    default:
      return "?";
  }
}

}  // namespace

std::string format_task_mark(const TaskMark& m) {
  std::array<int, core::kMotorCount> pads{};
  for (std::size_t i = 0; i < pads.size(); ++i) pads[i] = m.pads[i] ? 1 : 0;
  return "task rate_hz=" + exact(m.task.tactile_rate_hz) + " timeout_s=" + exact(m.task.timeout_s) +
         " max_torque_nm=" + exact(m.task.max_torque_nm) +
         " torque_ceiling_nm=" + exact(m.torque_ceiling_nm) +
         " initial_torque_nm=" + joined(m.initial_torque_nm) + " pads=" + joined(pads) +
         " min_counts=" + joined(m.min_counts) + " max_counts=" + joined(m.max_counts);
}

std::string format_waypoint_mark(const core::MotorCounts& w) { return "waypoint " + joined(w); }

std::string format_time_mark(MarkKind kind, double t) {
  return std::string(kind_word(kind)) + " t=" + exact(t);
}

std::string format_window_end_mark(bool bus_off) {
  return std::string("window-end bus_off=") + (bus_off ? "1" : "0");
}

std::string format_fault_mark(const core::FaultStatus& f) {
  return "fault " + std::to_string(static_cast<int>(f.fault)) + " " + std::to_string(f.motor) +
         " " + core::to_string(f.fault);
}

ParsedMark parse_mark(const HostMark& mark, std::string_view source) {
  const MarkReader in(mark, source);
  const std::string_view text = mark.text;
  const std::string_view word = text.substr(0, text.find(' '));
  ParsedMark out;
  if (word == "read" || word == "start" || word == "tick") {
    out.kind = word == "read" ? MarkKind::Read : word == "start" ? MarkKind::Start : MarkKind::Tick;
    out.t = in.number_field("t");
  } else if (word == "window-end") {
    out.kind = MarkKind::WindowEnd;
    out.bus_off = in.number_field("bus_off") != 0.0;
  } else if (word == "waypoint") {
    out.kind = MarkKind::Waypoint;
    if (text.size() <= word.size() + 1) in.fail(word.size(), "expected F1,F2,F3,SPREAD");
    out.counts =
        in.list<std::int32_t, core::kMotorCount>(text.substr(word.size() + 1), word.size() + 1);
  } else if (word == "fault") {
    out.kind = MarkKind::Fault;
    const auto rest = text.substr(word.size());
    int code = 0, motor = 0;
    if (std::sscanf(std::string(rest).c_str(), " %d %d", &code, &motor) != 2 || code < 0 ||
        code > 255)
      in.fail(word.size(), "expected CODE MOTOR NAME");
    out.fault = {static_cast<core::HandFault>(code), motor};
  } else if (word == "task") {
    out.kind = MarkKind::Task;
    TaskMark& m = out.task;
    m.task.tactile_rate_hz = in.number_field("rate_hz");
    m.task.timeout_s = in.number_field("timeout_s");
    m.task.max_torque_nm = in.number_field("max_torque_nm");
    m.torque_ceiling_nm = in.number_field("torque_ceiling_nm");
    m.initial_torque_nm = in.list_field<double, core::kFingerCount>("initial_torque_nm");
    const auto pads = in.list_field<int, core::kMotorCount>("pads");
    for (std::size_t i = 0; i < pads.size(); ++i) m.pads[i] = pads[i] != 0;
    m.min_counts = in.list_field<std::int32_t, core::kMotorCount>("min_counts");
    m.max_counts = in.list_field<std::int32_t, core::kMotorCount>("max_counts");
    if (!(m.task.tactile_rate_hz > 0.0)) in.fail(0, "rate_hz must be > 0");
  }
  return out;
}

}  // namespace fingerbench::hw
