// Running the fingerbench executable (or any shell line) from a test, with its exit code, stdout
// and stderr captured. Header-only: shared by the tests of several modules, each its own
// executable (tests/CMakeLists.txt puts tests/support on their include path).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fingerbench::testing {

struct CliResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::filesystem::path fingerbench_binary() {
  return std::filesystem::path(FINGERBENCH_BINARY_DIR) / "bench" / "fingerbench";
}

// Runs `command` (a shell line, already quoted) through the shell; stdout and stderr go through
// files in `scratch` (created if missing), which are removed afterwards.
inline CliResult run_shell(const std::string& command, const std::filesystem::path& scratch) {
  std::filesystem::create_directories(scratch);
  const std::filesystem::path out = scratch / "stdout";
  const std::filesystem::path err = scratch / "stderr";
  const std::string line = "{ " + command + "; } >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(line.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Runs the fingerbench executable with `args` (already shell-quoted where needed).
inline CliResult run_fingerbench(const std::string& args, const std::filesystem::path& scratch) {
  return run_shell("'" + fingerbench_binary().string() + "' " + args, scratch);
}

// A scratch folder for the running test: TEMP/fb_PREFIX_TESTNAME.
inline std::filesystem::path test_scratch(const std::string& prefix, const std::string& test) {
  return std::filesystem::temp_directory_path() / ("fb_" + prefix + "_" + test);
}

}  // namespace fingerbench::testing
