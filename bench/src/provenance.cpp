#include "fingerbench/bench/provenance.hpp"

#include <unistd.h>

#include <LinearMath/btScalar.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>

#ifndef FINGERBENCH_SOURCE_DIR
#define FINGERBENCH_SOURCE_DIR "."
#endif
#ifndef FINGERBENCH_VERSION
#define FINGERBENCH_VERSION "unknown"
#endif

namespace fingerbench::bench {
namespace {

// First line of a shell command's standard output; empty when it fails.
std::string first_line_of(const std::string& command) {
  const std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  std::array<char, 256> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe.get()) != nullptr) {
    out += buffer.data();
    if (!out.empty() && out.back() == '\n') break;
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string git_revision() {
  const std::string git = std::string("git -C '") + FINGERBENCH_SOURCE_DIR + "' ";
  std::string revision = first_line_of(git + "rev-parse HEAD 2>/dev/null");
  if (revision.empty()) return "unknown";
  if (!first_line_of(git + "status --porcelain --untracked-files=no 2>/dev/null").empty()) {
    revision += "+dirty";
  }
  return revision;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

}  // namespace

std::string host_name() {
  std::array<char, 256> name{};
  if (gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

Provenance collect_provenance() {
  Provenance p;
  p.git_revision = git_revision();
  p.host = host_name();
  p.cpu_model = cpu_model();
  p.compiler = __VERSION__;
  p.bullet_version =
      std::to_string(BT_BULLET_VERSION / 100) + "." + std::to_string(BT_BULLET_VERSION % 100);
#ifdef BT_USE_DOUBLE_PRECISION
  p.bullet_version += " (double)";
#else
  p.bullet_version += " (float)";
#endif
  p.fingerbench_version = FINGERBENCH_VERSION;
  return p;
}

std::string utc_timestamp() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch());
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  std::array<char, 32> text{};
  const auto n = std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%S", &utc);
  std::array<char, 8> millis{};
  std::snprintf(millis.data(), millis.size(), ".%03dZ", static_cast<int>(ms.count() % 1000));
  return std::string(text.data(), n) + millis.data();
}

}  // namespace fingerbench::bench
