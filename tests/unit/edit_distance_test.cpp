#include "cohort/io/edit_distance.hpp"

#include <gtest/gtest.h>

namespace cohort {
namespace {

TEST(EditDistance, HandComputedPairs) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // k->s, e->i, +g
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("final_eror", "final_error"), 1u);
  EXPECT_EQ(edit_distance("runn", "run"), 1u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
}

TEST(EditDistance, IsSymmetric) {
  for (const auto& [a, b] :
       {std::pair{"flaw", "lawn"}, std::pair{"sweep", "swept"}, std::pair{"validate", "valid"}}) {
    EXPECT_EQ(edit_distance(a, b), edit_distance(b, a)) << a << " " << b;
  }
}

}  // namespace
}  // namespace cohort
