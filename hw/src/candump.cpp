#include "fingerbench/hw/candump.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>

namespace fingerbench::hw {
namespace {

constexpr std::uint32_t kErrFlag = 0x20000000;

// Columns are 1-based byte offsets into the line, as compilers report them.
[[noreturn]] void fail(std::string_view source, std::size_t line_no, std::size_t column,
                       const std::string& what) {
  throw CandumpError(std::string(source) + ":" + std::to_string(line_no) + ":" +
                     std::to_string(column) + ": " + what);
}

// The host's marks: comment lines starting with this (see HostMark).
constexpr std::string_view kMarkPrefix = "# fingerbench ";

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

std::int64_t to_int(std::string_view s) {
  std::int64_t v = 0;
  for (const char c : s) v = v * 10 + (c - '0');
  return v;
}

}  // namespace

std::string format_candump(const CandumpRecord& r) {
  char head[64];
  std::snprintf(head, sizeof head, "(%010lld.%06lld) ", static_cast<long long>(r.sec),
                static_cast<long long>(r.nsec / 1000));
  std::string s(head);
  s += r.iface;
  char id[16];
  if (r.extended || r.error_frame)
    std::snprintf(id, sizeof id, " %08X#", static_cast<unsigned>(r.raw_id));
  else
    std::snprintf(id, sizeof id, " %03X#", static_cast<unsigned>(r.frame.id & kCanSffMask));
  s += id;
  if (r.rtr) {
    s += 'R';
    return s;
  }
  for (std::size_t i = 0; i < r.frame.dlc && i < 8; ++i) {
    char b[4];
    std::snprintf(b, sizeof b, "%02X", static_cast<unsigned>(r.frame.data[i]));
    s += b;
  }
  return s;
}

CandumpRecord parse_candump_line(std::string_view line, std::string_view source,
                                 std::size_t line_no) {
  CandumpRecord r;
  const char* const begin = line.data();
  // The column of a position in `line` (a view into the original line).
  const auto col = [begin](std::string_view at) {
    return static_cast<std::size_t>(at.data() - begin) + 1;
  };
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  if (line.empty() || line.front() != '(')
    fail(source, line_no, 1, "expected '(' starting the timestamp");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos)
    fail(source, line_no, line.size() + 1, "missing ')' after the timestamp");
  const std::string_view stamp = line.substr(1, close - 1);
  const std::size_t dot = stamp.find('.');
  if (dot == std::string_view::npos) fail(source, line_no, 2, "timestamp needs SEC.USEC");
  const std::string_view sec = stamp.substr(0, dot), frac = stamp.substr(dot + 1);
  if (!all_digits(sec) || sec.size() > 18)
    fail(source, line_no, 2, "timestamp seconds not a number");
  if (!all_digits(frac) || (frac.size() != 6 && frac.size() != 9))
    fail(source, line_no, col(frac), "timestamp fraction must have 6 (usec) or 9 (nsec) digits");
  r.sec = to_int(sec);
  r.nsec = frac.size() == 6 ? to_int(frac) * 1000 : to_int(frac);
  // Replays work in double seconds: a stamp so large that a double cannot tell microseconds
  // apart would merge or reorder frames.
  const double t = r.time_s();
  if (std::nextafter(t, std::numeric_limits<double>::infinity()) - t > 1e-6)
    fail(source, line_no, 2,
         "timestamp " + std::string(stamp) +
             " s is too large: as a double its resolution is "
             "coarser than 1 us");

  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ')
    fail(source, line_no, close + 2, "expected ' ' after ')'");
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == 0 || space == std::string_view::npos)
    fail(source, line_no, col(rest), "expected 'IFACE ID#DATA' after the timestamp");
  r.iface = std::string(rest.substr(0, space));
  rest.remove_prefix(space + 1);
  // Optional direction marker of candump -x.
  const std::size_t tail = rest.find(' ');
  if (tail != std::string_view::npos) {
    const std::string_view marker = rest.substr(tail + 1);
    if (marker != "R" && marker != "T")
      fail(source, line_no, col(marker),
           "unexpected text after the frame: '" + std::string(marker) + "'");
    rest = rest.substr(0, tail);
  }
  r.id_column = col(rest);
  const std::size_t hash = rest.find('#');
  if (hash == std::string_view::npos) fail(source, line_no, col(rest), "frame needs ID#DATA");
  const std::string_view id = rest.substr(0, hash);
  std::string_view data = rest.substr(hash + 1);
  if (id.size() != 3 && id.size() != 8)
    fail(source, line_no, col(id), "identifier must have 3 (standard) or 8 (extended) hex digits");
  for (std::size_t i = 0; i < id.size(); ++i) {
    const int d = hex_digit(id[i]);
    if (d < 0)
      fail(source, line_no, col(id) + i, "identifier '" + std::string(id) + "' is not hex");
    r.raw_id = (r.raw_id << 4) | static_cast<std::uint32_t>(d);
  }
  if (id.size() == 3 && r.raw_id > kCanSffMask)
    fail(source, line_no, col(id), "standard identifier above 7FF");
  r.extended = id.size() == 8 && (r.raw_id & kErrFlag) == 0;
  r.error_frame = id.size() == 8 && (r.raw_id & kErrFlag) != 0;
  if (r.extended && r.raw_id > 0x1FFFFFFF)
    fail(source, line_no, col(id), "extended identifier too large");
  r.frame.id = r.raw_id & kCanSffMask;
  if (!data.empty() && data.front() == '#')
    fail(source, line_no, col(data), "CAN FD frames are not supported");
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    r.rtr = true;
    data.remove_prefix(1);
    if (data.size() > 1 || (data.size() == 1 && (data[0] < '0' || data[0] > '8')))
      fail(source, line_no, col(data), "remote frame length must be one digit 0..8");
    r.frame.dlc = data.empty() ? 0 : static_cast<std::uint8_t>(data[0] - '0');
    return r;
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < data.size();) {
    if (data[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= data.size())
      fail(source, line_no, col(data) + i, "odd number of hex digits in the data");
    const int hi = hex_digit(data[i]), lo = hex_digit(data[i + 1]);
    if (hi < 0 || lo < 0)
      fail(source, line_no, col(data) + i + (hi < 0 ? 0 : 1), "data is not hex");
    if (n >= 8) fail(source, line_no, col(data) + i, "more than 8 data bytes");
    r.frame.data[n++] = static_cast<std::uint8_t>(hi * 16 + lo);
    i += 2;
  }
  r.frame.dlc = static_cast<std::uint8_t>(n);
  return r;
}

CandumpLog parse_candump_log(std::string_view text, std::string_view source) {
  CandumpLog out;
  std::size_t line_no = 0;
  while (!text.empty()) {
    ++line_no;
    const std::size_t nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    const std::size_t first = line.find_first_not_of(" \r\t");
    if (first == std::string_view::npos) continue;
    if (line[first] == '#') {  // a comment, as canplayer skips it; the host's marks are kept
      std::string_view comment = line.substr(first);
      while (!comment.empty() && (comment.back() == '\r' || comment.back() == ' '))
        comment.remove_suffix(1);
      if (comment.substr(0, kMarkPrefix.size()) == kMarkPrefix)
        out.marks.push_back({line_no, std::string(comment.substr(kMarkPrefix.size()))});
      continue;
    }
    CandumpRecord r = parse_candump_line(line, source, line_no);
    r.line = line_no;
    if (!out.records.empty()) {
      const CandumpRecord& prev = out.records.back();
      if (r.sec < prev.sec || (r.sec == prev.sec && r.nsec < prev.nsec))
        fail(source, line_no, 2,
             "timestamp goes backwards (" + std::to_string(r.time_s() - prev.time_s()) +
                 " s after line " + std::to_string(prev.line) + ")");
    }
    out.records.push_back(std::move(r));
  }
  return out;
}

std::vector<CandumpRecord> parse_candump(std::string_view text, std::string_view source) {
  return parse_candump_log(text, source).records;
}

void LoggingBus::annotate(std::string_view mark) { out_ << kMarkPrefix << mark << '\n'; }

LoggingBus::LoggingBus(CanBus& inner, std::ostream& out, WallClock wall_clock)
    : inner_(inner), out_(out), wall_clock_(std::move(wall_clock)) {
  if (!wall_clock_)
    wall_clock_ = [] {
      return std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::system_clock::now().time_since_epoch());
    };
}

void LoggingBus::log(const CanFrame& f) {
  const auto ns = wall_clock_().count();
  CandumpRecord r;
  r.sec = ns / 1000000000;
  r.nsec = ns % 1000000000;
  r.iface = inner_.name();
  r.raw_id = f.id;
  r.frame = f;
  out_ << format_candump(r) << '\n';
}

bool LoggingBus::send(const CanFrame& frame) {
  const bool ok = inner_.send(frame);
  if (ok) log(frame);
  return ok;
}

RecvStatus LoggingBus::receive(CanFrame& out, std::chrono::microseconds timeout) {
  const RecvStatus s = inner_.receive(out, timeout);
  if (s == RecvStatus::Frame) log(out);
  return s;
}

}  // namespace fingerbench::hw
