#include "tracker/core/median.h"

#include <gtest/gtest.h>

namespace lego {
namespace {

TEST(MedianInPlace, OddAndEvenCounts) {
  std::vector<double> odd = {7, -1, 3, 10, 2};  // sorted: -1 2 3 7 10
  EXPECT_EQ(MedianInPlace(odd), 3);
  std::vector<double> even = {4, 1, 8, 2};  // sorted: 1 2 4 8 -> (2 + 4) / 2
  EXPECT_EQ(MedianInPlace(even), 3);
  std::vector<double> one = {5.5};
  EXPECT_EQ(MedianInPlace(one), 5.5);
  std::vector<double> ties = {2, 2, 9, 2};
  EXPECT_EQ(MedianInPlace(ties), 2);
}

}  // namespace
}  // namespace lego
