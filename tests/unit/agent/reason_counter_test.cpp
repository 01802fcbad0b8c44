// The counter behind "count by reason, log once": the first of each reason is the one to log.
#include "dodge/agent/reason_counter.hpp"

#include <gtest/gtest.h>

#include <string_view>

namespace dodge::agent {
namespace {

enum class Fault { late, garbled, foreign };

std::string_view toString(Fault fault) {
  switch (fault) {
    case Fault::late: return "late";
    case Fault::garbled: return "garbled";
    case Fault::foreign: return "foreign";
  }
  return "?";
}

using Counter = ReasonCounter<Fault, 3>;

TEST(ReasonCounter, OnlyTheFirstOfEachReasonIsToBeLogged) {
  Counter counter;
  EXPECT_TRUE(counter.count(Fault::garbled));
  EXPECT_FALSE(counter.count(Fault::garbled));
  EXPECT_TRUE(counter.count(Fault::late));
  EXPECT_FALSE(counter.count(Fault::garbled));
  EXPECT_FALSE(counter.count(Fault::late));
  EXPECT_EQ(counter[Fault::garbled], 3U);
  EXPECT_EQ(counter[Fault::late], 2U);
  EXPECT_EQ(counter[Fault::foreign], 0U);
  EXPECT_EQ(counter.total(), 5U);
}

TEST(ReasonCounter, SummaryNamesTheReasonsSeenInOrder) {
  Counter counter;
  EXPECT_EQ(counter.summary(), "0");
  counter.count(Fault::foreign);
  counter.count(Fault::late);
  counter.count(Fault::foreign);
  EXPECT_EQ(counter.summary(), "3 (late 1, foreign 2)");
}

}  // namespace
}  // namespace dodge::agent
