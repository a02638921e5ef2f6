#include "fingerbench/io/tactile_log.hpp"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "fingerbench/io/files.hpp"

namespace fingerbench::io {
namespace {

std::string header_of(const core::TactileLayout& layout, bool with_seq = true) {
  std::string h = with_seq ? "time_s,seq" : "time_s";
  for (const std::string& name : tactel_column_names(layout)) h += "," + name;
  return h + "\n";
}

// A data row: time, seq, then `value` in every tactel except `special` at index `at`.
std::string row(double t, int seq, std::size_t tactels, std::string value = "0", std::size_t at = 0,
                std::string special = "") {
  std::string r = std::to_string(t) + "," + std::to_string(seq);
  for (std::size_t i = 0; i < tactels; ++i)
    r += "," + (i == at && !special.empty() ? special : value);
  return r + "\n";
}

std::string error_of(const std::string& text) {
  try {
    parse_tactile_log(text, "log.csv");
  } catch (const FileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no FileError";
  return {};
}

TEST(TactileLog, ColumnNamesFollowTheLayout) {
  const auto names = tactel_column_names(core::TactileLayout::pps_robotouch());
  ASSERT_EQ(names.size(), 162u);
  EXPECT_EQ(names.front(), "F1-inner[0]");
  EXPECT_EQ(names[24], "F1-outer[0]");
  EXPECT_EQ(names.back(), "palm[23]");
  EXPECT_EQ(tactel_column_names(core::TactileLayout::bh8_280()).size(), 96u);
}

TEST(TactileLog, HeaderIdentifiesTheLayout) {
  const core::TactileLayout pps = core::TactileLayout::pps_robotouch();
  const TactileLog a = parse_tactile_log(header_of(pps) + row(0.0, 7, 162, "1.4", 30, "12.6"));
  EXPECT_EQ(a.layout_name, "pps_robotouch");
  ASSERT_EQ(a.frames.size(), 1u);
  EXPECT_EQ(a.frames[0].seq, 7u);
  EXPECT_DOUBLE_EQ(a.frames[0].pressures_kpa[30], 12.6);
  EXPECT_DOUBLE_EQ(a.frames[0].pressures_kpa[31], 1.4);

  const core::TactileLayout bh = core::TactileLayout::bh8_280();
  std::string text = header_of(bh, /*with_seq=*/false);
  for (const char* line : {"0.5", "1.5"}) {
    text += line;
    for (int i = 0; i < 96; ++i) text += ",2";
    text += "\n";
  }
  const TactileLog b = parse_tactile_log(text);
  EXPECT_EQ(b.layout_name, "bh8_280");
  ASSERT_EQ(b.frames.size(), 2u);
  EXPECT_EQ(b.frames[1].seq, 1u);  // no seq column: the row index
  EXPECT_DOUBLE_EQ(b.frames[1].pressures_kpa[95], 2.0);
}

TEST(TactileLog, RoundTripIsBitExact) {
  const core::TactileLayout pps = core::TactileLayout::pps_robotouch();
  std::vector<core::TactileFrame> frames;
  for (int k = 0; k < 3; ++k) {
    core::TactileFrame f(pps.tactel_count());
    f.time_s = 0.1 * k + 1.0 / 3.0;
    f.seq = static_cast<std::uint64_t>(10 + k);
    for (std::size_t i = 0; i < f.pressures_kpa.size(); ++i)
      f.pressures_kpa[i] = 0.7 * static_cast<double>(i % 17) / 3.0;
    frames.push_back(f);
  }
  const std::filesystem::path path =
      std::filesystem::path(FINGERBENCH_BINARY_DIR) / "io_tactile_roundtrip.csv";
  write_tactile_log(path, pps, frames);
  const TactileLog back = read_tactile_log(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.frames.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(back.frames[k].time_s, frames[k].time_s);
    EXPECT_EQ(back.frames[k].seq, frames[k].seq);
    EXPECT_EQ(back.frames[k].pressures_kpa, frames[k].pressures_kpa);
  }
}

TEST(TactileLog, HeaderErrors) {
  const core::TactileLayout pps = core::TactileLayout::pps_robotouch();
  EXPECT_EQ(error_of("t,seq,a\n"),
            "log.csv:1:1: the first column of a tactile log must be 'time_s'");
  EXPECT_EQ(error_of("time_s,seq,a,b\n"),
            "log.csv:1: the header has 2 tactel columns; a tactile log needs 162 (pps_robotouch) "
            "or 96 (bh8_280)");
  std::string h = header_of(pps);
  h.replace(h.find("F2-outer[3]"), 11, "F2-outer[9]");
  const std::string msg = error_of(h);
  EXPECT_NE(msg.find("log.csv:1:"), std::string::npos) << msg;
  EXPECT_NE(
      msg.find("expected column 'F2-outer[3]' of the pps_robotouch layout, got 'F2-outer[9]'"),
      std::string::npos)
      << msg;
}

TEST(TactileLog, CellErrorsNameLineColumnAndTactel) {
  const core::TactileLayout pps = core::TactileLayout::pps_robotouch();
  const std::string h = header_of(pps);
  const std::string good = row(0.0, 1, 162);
  // Row 3, tactel 0 is the third cell, which starts after "1.000000,2," (11 characters).
  EXPECT_EQ(error_of(h + good + row(1.0, 2, 162, "0", 0, "abc")),
            "log.csv:3:12: column 'F1-inner[0]': expected a number, got 'abc'");
  EXPECT_EQ(error_of(h + good + row(1.0, 2, 162, "0", 0, "nan")),
            "log.csv:3:12: column 'F1-inner[0]': expected a finite number, got 'nan'");
  EXPECT_EQ(error_of(h + good + row(1.0, 2, 162, "0", 0, "-0.7")),
            "log.csv:3:12: column 'F1-inner[0]': pressure must be >= 0 kPa");
  EXPECT_EQ(error_of(h + good + row(1.0, 2, 161)),
            "log.csv:3: expected 164 columns (as in the header), got 163");
  EXPECT_EQ(error_of(h + good + row(0.0, 2, 162)),
            "log.csv:3:1: column 'time_s': time_s must increase (previous frame: 0)");
  EXPECT_EQ(error_of(h + good + row(1.0, 1, 162)),
            "log.csv:3:10: column 'seq': seq must increase (previous frame: 1)");
}

}  // namespace
}  // namespace fingerbench::io
