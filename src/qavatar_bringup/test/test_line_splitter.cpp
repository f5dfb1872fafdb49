// How the launcher cuts a node's output into the lines it prefixes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "launch/process_group.hpp"

using qavatar_bringup::LineSplitter;
using Lines = std::vector<std::string>;

TEST(LineSplitter, JoinsPiecesIntoWholeLines) {
  LineSplitter s;
  EXPECT_EQ(s.push("hel", 3), Lines{});
  EXPECT_EQ(s.push("lo\nwor", 6), Lines{"hello"});
  EXPECT_EQ(s.push("ld\n\nx", 5), (Lines{"world", ""}));
  EXPECT_EQ(s.finish(), Lines{"x"});  // an unterminated last line is still shown
  EXPECT_EQ(s.finish(), Lines{});
}

TEST(LineSplitter, CutsALineLongerThanTheBoundSoMemoryStaysBounded) {
  LineSplitter s;
  const std::string big(LineSplitter::kMaxLine + 10, 'a');
  const Lines out = s.push(big.data(), big.size());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].size(), LineSplitter::kMaxLine);
  EXPECT_EQ(s.push("b\n", 2), Lines{std::string(10, 'a') + "b"});
}
