// Threshold validation: every rule of thresholds.hpp, with messages that name the finger and field.
#include "fingerbench/core/thresholds.hpp"

#include <gtest/gtest.h>

#include "scripted_hand.hpp"

#include <limits>

namespace fingerbench::core {
namespace {

Thresholds valid() { return fingerbench::core::testing::band_thresholds(); }

std::string error_of(const Thresholds& t) { return threshold_error(t); }

TEST(Thresholds, AValidSetHasNoError) {
  EXPECT_EQ(error_of(valid()), "");
  EXPECT_NO_THROW(validate(valid()));
}

TEST(Thresholds, SafetyEqualToReadjustmentIsAllowed) {
  Thresholds t = valid();
  t.finger[1].safety_kpa = 20.0;
  EXPECT_EQ(error_of(t), "");
}

TEST(Thresholds, SafetyAboveReadjustmentNamesFingerAndValues) {
  Thresholds t = valid();
  t.finger[2].safety_kpa = 25.0;
  // The example of the header, word for word.
  EXPECT_EQ(error_of(t),
            "F3 safety_kpa = 25 exceeds readjust_kpa = 20 (safety must be <= readjustment)");
}

TEST(Thresholds, NaNIsRejectedByName) {
  Thresholds t = valid();
  t.finger[1].readjust_kpa = std::numeric_limits<double>::quiet_NaN();
  const std::string e = error_of(t);
  EXPECT_NE(e.find("F2 readjust_kpa"), std::string::npos) << e;
  EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
}

TEST(Thresholds, InfinityIsRejected) {
  Thresholds t = valid();
  t.finger[0].change_kpa = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(t).find("F1 change_kpa"), std::string::npos) << error_of(t);
}

TEST(Thresholds, NegativeValuesAreRejectedByName) {
  Thresholds t = valid();
  t.finger[0].safety_kpa = -1.0;
  const std::string e = error_of(t);
  EXPECT_NE(e.find("F1 safety_kpa = -1"), std::string::npos) << e;
  EXPECT_NE(e.find("negative"), std::string::npos) << e;

  Thresholds inc = valid();
  inc.torque_increment_nm = -0.01;
  EXPECT_NE(error_of(inc).find("torque_increment_nm"), std::string::npos) << error_of(inc);
}

TEST(Thresholds, ZeroChangeThresholdIsRejected) {
  Thresholds t = valid();
  t.finger[1].change_kpa = 0.0;
  EXPECT_NE(error_of(t).find("F2 change_kpa"), std::string::npos) << error_of(t);
}

TEST(Thresholds, NegativeMaxReadjustmentsIsRejected) {
  Thresholds t = valid();
  t.max_readjustments = -1;
  EXPECT_NE(error_of(t).find("max_readjustments = -1"), std::string::npos) << error_of(t);
  t.max_readjustments = 0;  // zero is legal: compare with safety at once
  EXPECT_EQ(error_of(t), "");
}

TEST(Thresholds, ContactFloorAboveSafetyIsRejected) {
  Thresholds t = valid();
  t.contact_floor_kpa = 12.0;
  const std::string e = error_of(t);
  EXPECT_NE(e.find("contact_floor_kpa = 12"), std::string::npos) << e;
  EXPECT_NE(e.find("F1 safety_kpa = 10"), std::string::npos) << e;
}

TEST(Thresholds, ContactFloorEqualToSafetyIsRejected) {
  // "Must be below every safety threshold": at equality every pressure under the safety
  // threshold is also under the floor, so the weak-contact stop could never fire.
  Thresholds t = valid();
  t.finger[2].safety_kpa = 1.0;
  EXPECT_NE(error_of(t).find("F3 safety_kpa = 1"), std::string::npos) << error_of(t);
}

TEST(Thresholds, ContactFloorNaNIsRejected) {
  Thresholds t = valid();
  t.contact_floor_kpa = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(t).find("contact_floor_kpa"), std::string::npos) << error_of(t);
}

TEST(Thresholds, ValidateThrowsWithTheSameMessage) {
  Thresholds t = valid();
  t.finger[0].readjust_kpa = 5.0;
  try {
    validate(t);
    FAIL() << "no exception";
  } catch (const InvalidThresholds& e) {
    EXPECT_EQ(std::string(e.what()), error_of(t));
    EXPECT_NE(std::string(e.what()).find("F1"), std::string::npos);
  }
}

}  // namespace
}  // namespace fingerbench::core
