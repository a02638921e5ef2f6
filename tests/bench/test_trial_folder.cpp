// series.csv's fingertip columns: each sample's three fingertip positions by name, empty cells
// where the series has none (a series read back from a database).
#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fingerbench/bench/trial_folder.hpp"

namespace fb = fingerbench::bench;
namespace sim = fingerbench::sim;

namespace {

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

TEST(TrialFolder, SeriesCsvHasEachFingertipsPositionOrEmptyCells) {
  sim::TrialResult r;
  sim::SeriesSample recorded;
  recorded.phase = "task";
  recorded.fingertip_m = {{{0.125, -0.5, 0.25}, {1.5, 2.5, 3.5}, {-0.75, 0.0, 4.0}}};
  sim::SeriesSample stored = recorded;
  stored.time_s = 1.0 / 30.0;
  for (auto& tip : stored.fingertip_m) tip.fill(std::numeric_limits<double>::quiet_NaN());
  r.series = {recorded, stored};

  std::stringstream csv(fb::series_csv(r));
  std::string line;
  std::getline(csv, line);
  const auto header = cells(line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) rows.push_back(cells(line));
  ASSERT_EQ(rows.size(), 2u);
  auto value = [&](std::size_t row, const std::string& column) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) return rows[row].at(i);
    ADD_FAILURE() << "no column " << column;
    return std::string("?");
  };
  EXPECT_EQ(header.back(), "events");  // still last: it is the only column with free text
  EXPECT_EQ(value(0, "tip1_x_m"), "0.125");
  EXPECT_EQ(value(0, "tip1_y_m"), "-0.5");
  EXPECT_EQ(value(0, "tip2_z_m"), "3.5");
  EXPECT_EQ(value(0, "tip3_x_m"), "-0.75");
  EXPECT_EQ(value(0, "tip3_z_m"), "4");
  for (const char* column : {"tip1_x_m", "tip2_y_m", "tip3_z_m"})
    EXPECT_EQ(value(1, column), "") << column;
  EXPECT_EQ(rows[0].size(), header.size());
  EXPECT_EQ(rows[1].size(), header.size());
}
