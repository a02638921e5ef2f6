#include "data_dir.hpp"

#include <cstdlib>
#include <system_error>

#include "fingerbench/sim/scenario.hpp"

namespace fingerbench::cli {
namespace {

// PREFIX/share/fingerbench for a binary in PREFIX/bin; empty when it is not there.
std::filesystem::path installed_data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "fingerbench";
  return std::filesystem::is_directory(dir / "scenarios", ec) ? dir : std::filesystem::path{};
}

}  // namespace

void use_installed_data_if_present() {
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0') return;
  if (const std::filesystem::path dir = installed_data_dir(); !dir.empty())
    setenv("FINGERBENCH_DATA_DIR", dir.c_str(), 1);
}

std::string data_dir_in_force() {
  const std::string root = sim::scenario_directory().parent_path().string();
  if (const char* env = std::getenv("FINGERBENCH_DATA_DIR"); env != nullptr && *env != '\0')
    return root +
           (root == installed_data_dir().string() ? " (installed)" : " (FINGERBENCH_DATA_DIR)");
  return root + " (the source tree)";
}

std::string data_dir_help() {
  return "data: scenarios/, objects/, thresholds/, sweeps/ and the plot scripts are read from\n"
         "  $FINGERBENCH_DATA_DIR if set, else PREFIX/share/fingerbench when installed (cmake\n"
         "  --install), else the source tree; now: " +
         data_dir_in_force() + "\n";
}

}  // namespace fingerbench::cli
