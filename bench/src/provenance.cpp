#include "fingerbench/bench/provenance.hpp"

#include <unistd.h>

#include <LinearMath/btScalar.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "fingerbench_git_revision.h"  // generated at build time (bench/CMakeLists.txt)
#ifndef FINGERBENCH_VERSION
#define FINGERBENCH_VERSION "unknown"
#endif

namespace fingerbench::bench {
namespace {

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

std::string build_git_revision() { return FINGERBENCH_GIT_REVISION; }

Provenance collect_provenance() {
  Provenance p;
  p.git_revision = build_git_revision();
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
