#pragma once
// Where and with what a sweep ran, for the experiments table: enough to tell whether two result
// databases are comparable.
#include <string>

namespace fingerbench::bench {

struct Provenance {
  std::string git_revision;  // build_git_revision()
  std::string host;
  std::string cpu_model;  // "model name" of /proc/cpuinfo
  std::string compiler;   // __VERSION__ of the compiler that built fingerbench
  std::string bullet_version;
  std::string fingerbench_version;
};

Provenance collect_provenance();

// gethostname(), "unknown" when it fails.
std::string host_name();

// The git revision fingerbench was built from: `git rev-parse HEAD` of the source tree at build
// time (cmake/GitRevision.cmake), "+dirty" when a tracked file differed from it; "unknown" when
// built outside a git checkout. Not the tree's HEAD at run time, which may have moved on.
std::string build_git_revision();

// Now, as ISO 8601 UTC with milliseconds ("2024-05-01T12:34:56.789Z").
std::string utc_timestamp();

}  // namespace fingerbench::bench
