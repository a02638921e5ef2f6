// A fresh, empty folder for the running test under the build tree: BUILD/GROUP/TESTNAME.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace fingerbench::testing {

inline std::filesystem::path fresh_test_dir(const std::string& group) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(FINGERBENCH_BINARY_DIR) / group / info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace fingerbench::testing
