#include "fingerbench/io/trajectory.hpp"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/io/files.hpp"

namespace fingerbench::io {
namespace {

std::string error_of(std::string_view text) {
  try {
    parse_trajectory(text, "t.csv");
  } catch (const FileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no FileError for:\n" << text;
  return {};
}

TEST(Trajectory, ParsesWaypointsSkippingCommentsAndBlankLines) {
  const Trajectory t = parse_trajectory(
      "# closing\nF1,F2,F3,SPREAD\n100, 200 ,300,0\n\n-5,0,7,2147483647\n", "t.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0], (core::MotorCounts{100, 200, 300, 0}));
  EXPECT_EQ(t[1], (core::MotorCounts{-5, 0, 7, 2147483647}));
}

TEST(Trajectory, RoundTripsThroughAFile) {
  const Trajectory t{{1, 2, 3, 4}, {199111, 199111, 199111, 0}, {-1, -2, -3, -4}};
  const std::filesystem::path path =
      std::filesystem::path(FINGERBENCH_BINARY_DIR) / "io_trajectory_roundtrip.csv";
  write_trajectory(path, t);
  EXPECT_EQ(read_trajectory(path), t);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  std::filesystem::remove(path);
}

TEST(Trajectory, ErrorsNameLineAndColumn) {
  EXPECT_EQ(error_of("F1,F2,F3\n1,2,3\n"), "t.csv:1: trajectory header must be F1,F2,F3,SPREAD");
  EXPECT_EQ(error_of("F1,F2,F3,SPREAD,X\n"),
            "t.csv:1:17: unexpected column (trajectory header must be F1,F2,F3,SPREAD)");
  EXPECT_EQ(error_of("F1,F2,F3,SPREAD\n1,2,3,4\n1,2,x3,4\n"),
            "t.csv:3:5: column 'F3': expected an integer, got 'x3'");
  EXPECT_EQ(error_of("F1,F2,F3,SPREAD\n1,2.5,3,4\n"),
            "t.csv:2:3: column 'F2': expected an integer, got '2.5'");
  EXPECT_EQ(error_of("F1,F2,F3,SPREAD\n1,2,3\n"),
            "t.csv:2: expected 4 columns (as in the header), got 3");
  EXPECT_EQ(error_of("F1,F2,F3,SPREAD\n1,2,3,9999999999\n"),
            "t.csv:2:7: column 'SPREAD': count 9999999999 does not fit a 32-bit motor position");
  EXPECT_EQ(error_of(""), "t.csv: empty file (expected a header row)");
}

TEST(Trajectory, MissingFileIsAFileError) {
  EXPECT_THROW(read_trajectory("/nonexistent/trajectory.csv"), FileError);
}

}  // namespace
}  // namespace fingerbench::io
