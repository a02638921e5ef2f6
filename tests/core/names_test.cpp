// Enumeration names appear in logs, JSON and databases: each must be distinct and known.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "fingerbench/core/events.hpp"
#include "fingerbench/core/hand.hpp"
#include "fingerbench/core/task_loop.hpp"

namespace fingerbench::core {
namespace {

// Enumerations are dense from 0; `last` is the final enumerator.
template <typename E>
void expect_distinct_names(E last) {
  std::set<std::string> seen;
  for (int i = 0; i <= static_cast<int>(last); ++i) {
    const std::string name = to_string(static_cast<E>(i));
    EXPECT_NE(name, "?") << i;
    EXPECT_TRUE(seen.insert(name).second) << name;
  }
}

TEST(Names, EveryEnumeratorHasItsOwnName) {
  expect_distinct_names(Action::Rebaseline);
  expect_distinct_names(Reason::CentreOfMassShift);
  expect_distinct_names(HandFault::Other);
  expect_distinct_names(TaskEnd::Timeout);
}

TEST(Names, NamesOfThePaperOutcomesAreStable) {
  EXPECT_STREQ(to_string(TaskEnd::Completed), "completed");
  EXPECT_STREQ(to_string(TaskEnd::WeakContactStop), "weak_contact_stop");
  EXPECT_STREQ(to_string(TaskEnd::PressureChangeStop), "pressure_change_stop");
  EXPECT_STREQ(to_string(Action::Readjust), "readjust");
  EXPECT_STREQ(to_string(Reason::WeakContact), "weak_contact");
}

}  // namespace
}  // namespace fingerbench::core
