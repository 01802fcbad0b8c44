#include "dodge/core/exit_status.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "dodge/core/error.hpp"

namespace dodge {
namespace {

TEST(ExitStatus, UsageIsTwoOtherErrorsOneAnythingElseInternal) {
  EXPECT_EQ(exit_status::of(UsageError("--x: expected")), exit_status::kUsage);
  EXPECT_EQ(exit_status::of(InputError("map.yaml:1: bad")), exit_status::kFailed);
  EXPECT_EQ(exit_status::of(PlanningError("plan: unreachable")), exit_status::kFailed);
  EXPECT_EQ(exit_status::of(Error("other")), exit_status::kFailed);
  EXPECT_EQ(exit_status::of(std::out_of_range("vector")), exit_status::kInternal);
  // The values scripts and systemd units read.
  EXPECT_EQ(exit_status::kUsage, 2);
  EXPECT_EQ(exit_status::kFailed, 1);
}

}  // namespace
}  // namespace dodge
