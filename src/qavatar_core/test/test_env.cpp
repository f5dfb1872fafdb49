#include <gtest/gtest.h>

#include <cmath>

#include "qavatar_core/env.hpp"

namespace {

TEST(Box, ContainsChecksSizeBoundsAndNan) {
  qavatar_core::Box box{{-1, -1}, {1, 1}, {"a", "b"}};
  EXPECT_EQ(box.dim(), 2u);
  EXPECT_TRUE(box.contains({0.5, -1.0}));
  EXPECT_FALSE(box.contains({0.5}));
  EXPECT_FALSE(box.contains({1.5, 0.0}));
  EXPECT_FALSE(box.contains({std::nan(""), 0.0}));
}

}  // namespace
