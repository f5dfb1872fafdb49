// The sim node's transition queue: the memory bound, release of confirmed entries only, and
// re-sending of unconfirmed ones, on hand-counted sizes.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "transition_queue.hpp"

using qavatar_sim::TransitionQueue;
using namespace std::chrono_literals;

namespace {

size_t size_of(const std::string& s) { return s.size(); }
// Every item below is 68 bytes + 32 of bookkeeping = 100.
std::string item(char c) { return std::string(68, c); }

}  // namespace

TEST(TransitionQueue, RefusesAtTheBoundWithoutTakingTheItem) {
  TransitionQueue<std::string> q(300, &size_of);
  for (char c : {'a', 'b', 'c'}) {
    std::string s = item(c);
    EXPECT_GT(q.push(std::move(s)), 0u);
  }
  EXPECT_EQ(q.bytes(), 300u);
  EXPECT_TRUE(q.full_for(68));
  std::string d = item('d');
  EXPECT_EQ(q.push(std::move(d)), 0u);
  EXPECT_EQ(d, item('d')) << "a refused item must stay with the caller";
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.peak_bytes(), 300u);
}

TEST(TransitionQueue, OnlyConfirmedEntriesLeaveAndUnconfirmedOnesAreSentAgain) {
  TransitionQueue<std::string> q(1000, &size_of);
  for (char c : {'a', 'b', 'c', 'd'}) {
    std::string s = item(c);
    q.push(std::move(s));
  }
  EXPECT_EQ(q.unsent(), 4u);
  auto first = q.take_for_sending(2, 0ms);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(q.unsent(), 2u) << "sent entries stay queued but are no longer unsent";
  EXPECT_EQ(first[0].first, 1u);
  EXPECT_EQ(first[1].second, item('b'));
  auto second = q.take_for_sending(10, 0ms);  // only what is not in flight yet
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(second[0].second, item('c'));
  EXPECT_TRUE(q.take_for_sending(10, 0ms).empty());

  q.release_through(first.back().first);  // a and b confirmed
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.bytes(), 200u);
  EXPECT_EQ(q.unsent(), 0u);
  EXPECT_EQ(q.requeue_in_flight(), 2u);  // the reader left before confirming c and d
  EXPECT_EQ(q.unsent(), 2u);
  auto again = q.take_for_sending(10, 0ms);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].first, 3u);
  EXPECT_EQ(again[1].second, item('d'));
  q.release_through(again.back().first);
  EXPECT_EQ(q.size(), 0u);
  EXPECT_EQ(q.bytes(), 0u);
  EXPECT_FALSE(q.full_for(68));
}

TEST(TransitionQueue, AHoleIsResentFromItsSeqOnAndWhatCameBeforeStaysInFlight) {
  TransitionQueue<std::string> q(1000, &size_of);
  for (char c : {'a', 'b', 'c', 'd', 'e'}) {
    std::string s = item(c);
    q.push(std::move(s));
  }
  ASSERT_EQ(q.take_for_sending(4, 0ms).size(), 4u);  // a..d in flight, e queued
  EXPECT_EQ(q.requeue_from(3), 2u);                  // the consumer missed c: c and d again
  auto again = q.take_for_sending(10, 0ms);
  ASSERT_EQ(again.size(), 3u);
  EXPECT_EQ(again[0].first, 3u);
  EXPECT_EQ(again[0].second, item('c'));
  EXPECT_EQ(again[2].second, item('e'));
  EXPECT_EQ(q.requeue_from(9), 0u);  // beyond everything sent: nothing to re-send
  EXPECT_EQ(q.requeue_from(1), 5u);  // from the oldest held entry on
  q.release_through(2);              // still releasable after a requeue: a and b leave
  EXPECT_EQ(q.size(), 3u);
}
