#include "fingerbench/bench/progress.hpp"

#include <cmath>
#include <cstdio>

namespace fingerbench::bench {
namespace {

constexpr double kLiveIntervalS = 0.25;

}  // namespace

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[48];
  if (s < 60) {
    std::snprintf(text, sizeof text, "%lld s", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "%lld m %02lld s", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld h %02lld m", s / 3600, (s % 3600) / 60);
  }
  return text;
}

ProgressReporter::ProgressReporter(std::ostream& out, bool live, std::size_t total,
                                   std::size_t already_done)
    : out_(out), live_(live), total_(total), already_done_(already_done) {}

std::string ProgressReporter::format(std::size_t done, std::size_t total, std::size_t already_done,
                                     double elapsed_s) {
  const double rate = elapsed_s > 0.0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double remaining = static_cast<double>(total - std::min(done, total));
  const double eta = rate > 0.0 ? remaining / rate : (remaining == 0.0 ? 0.0 : NAN);
  const int percent = total == 0 ? 100 : static_cast<int>(100 * done / total);
  char text[160];
  std::snprintf(text, sizeof text, "%zu/%zu (%d %%)  %.2f trials/s  ETA %s", done, total, percent,
                rate, format_duration(eta).c_str());
  std::string line = text;
  if (already_done > 0) line += "  (" + std::to_string(already_done) + " done before)";
  return line;
}

void ProgressReporter::update(std::size_t done, double elapsed_s) {
  if (live_) {
    if (done < total_ && last_print_s_ >= 0.0 && elapsed_s - last_print_s_ < kLiveIntervalS) return;
    last_print_s_ = elapsed_s;
    std::string line = "sweep: " + format(done, total_, already_done_, elapsed_s);
    const auto width = line.size();
    if (width < last_width_) line.append(last_width_ - width, ' ');  // erase the longer last line
    last_width_ = width;
    out_ << '\r' << line << std::flush;
    return;
  }
  const int decile = total_ == 0 ? 10 : static_cast<int>(10 * done / total_);
  if (decile <= last_decile_) return;
  last_decile_ = decile;
  last_printed_done_ = done;
  out_ << "sweep: " << format(done, total_, already_done_, elapsed_s) << '\n' << std::flush;
}

void ProgressReporter::finish(std::size_t done, double elapsed_s) {
  if (live_) {
    last_print_s_ = -1.0;
    update(done, elapsed_s);
    out_ << '\n' << std::flush;
  } else if (total_ == 0 || done != last_printed_done_) {
    out_ << "sweep: " << format(done, total_, already_done_, elapsed_s) << '\n' << std::flush;
  }
}

}  // namespace fingerbench::bench
