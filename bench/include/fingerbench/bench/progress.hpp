#pragma once
// Sweep progress on a stream (stderr): done/total, trials per second and ETA. Live mode (a
// terminal) rewrites one line with '\r' at most four times a second; otherwise one line per 10 %.
#include <cstddef>
#include <ostream>
#include <string>

namespace fingerbench::bench {

class ProgressReporter {
 public:
  // `total` trials to run in this invocation; `already_done` were stored before (resume).
  ProgressReporter(std::ostream& out, bool live, std::size_t total, std::size_t already_done = 0);
  // `done` trials of `total` finished, `elapsed_s` since the start of this invocation.
  void update(std::size_t done, double elapsed_s);
  // Final line (and newline in live mode).
  void finish(std::size_t done, double elapsed_s);

  // "37/120 (30 %)  2.41 trials/s  ETA 34 s" (exposed for tests).
  static std::string format(std::size_t done, std::size_t total, std::size_t already_done,
                            double elapsed_s);

 private:
  std::ostream& out_;
  bool live_;
  std::size_t total_;
  std::size_t already_done_;
  int last_decile_ = 0;
  std::size_t last_printed_done_ = static_cast<std::size_t>(-1);
  double last_print_s_ = -1.0;
  std::size_t last_width_ = 0;
};

// "42 s", "3 m 07 s", "2 h 05 m"; "?" when not finite.
std::string format_duration(double seconds);

}  // namespace fingerbench::bench
