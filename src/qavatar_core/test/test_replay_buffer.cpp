// Replay buffer: ring wrap-around, row layout and masks, samplers, save/load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/rl/replay_buffer.hpp"

namespace qc = qavatar_core;

namespace {

// A transition whose every value encodes `i`: obs = [i, i + 0.5], action = [-i], reward = 10 i,
// next_obs = [i + 1, i + 1.5].
qc::Transition numbered(int i, bool terminated = false, bool truncated = false) {
  return {{double(i), i + 0.5}, {-double(i)}, 10.0 * i, {i + 1.0, i + 1.5}, terminated, truncated};
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid())))
      .string();
}

TEST(ReplayBuffer, RowLayout) {
  qc::ReplayBuffer buffer(10, 2, 1);
  buffer.add(numbered(3));
  const qc::BatchLayout& l = buffer.layout();
  EXPECT_EQ(l.width(), 2 * 2 + 1 + 2);
  std::vector<float> row(l.width());
  ASSERT_TRUE(buffer.copy_rows(0, 1, row.data()));
  const std::vector<float> expected{3.0f, 3.5f, -3.0f, 30.0f, 1.0f, 4.0f, 4.5f};
  EXPECT_EQ(row, expected);
}

TEST(ReplayBuffer, WrapsAroundKeepingTheNewest) {
  qc::ReplayBuffer buffer(3, 2, 1);
  for (int i = 0; i < 5; ++i) buffer.add(numbered(i));
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.total_added(), 5);
  EXPECT_EQ(buffer.newest_index(), 1);  // 0,1,2 then 3 -> slot 0, 4 -> slot 1
  std::vector<float> rows(3 * buffer.layout().width());
  ASSERT_TRUE(buffer.copy_rows(0, 3, rows.data()));
  for (int r = 0; r < 3; ++r)
    EXPECT_EQ(rows[r * buffer.layout().width()], float(r + 2)) << "row " << r;
}

TEST(ReplayBuffer, MaskUsesTerminatedAndOptionallyTruncated) {
  for (bool truncation_is_terminal : {false, true}) {
    qc::ReplayBuffer buffer(10, 2, 1, truncation_is_terminal);
    buffer.add(numbered(0, false, false));
    buffer.add(numbered(1, true, false));
    buffer.add(numbered(2, false, true));
    std::vector<float> rows(3 * buffer.layout().width());
    ASSERT_TRUE(buffer.copy_rows(0, 3, rows.data()));
    const int64_t w = buffer.layout().width(), m = buffer.layout().mask_col();
    EXPECT_EQ(rows[0 * w + m], 1.0f);
    EXPECT_EQ(rows[1 * w + m], 0.0f);
    EXPECT_EQ(rows[2 * w + m], truncation_is_terminal ? 0.0f : 1.0f);
  }
}

TEST(ReplayBuffer, UniformSamplingCoversEveryTransition) {
  qc::ReplayBuffer buffer(10, 2, 1);
  for (int i = 0; i < 10; ++i) buffer.add(numbered(i));
  std::mt19937_64 rng(7);
  const int n = 20000;
  std::vector<float> rows(n * buffer.layout().width());
  ASSERT_TRUE(buffer.sample(n, rng, rows.data()));
  std::vector<int> counts(10, 0);
  for (int r = 0; r < n; ++r) counts[static_cast<int>(rows[r * buffer.layout().width()])]++;
  for (int i = 0; i < 10; ++i) {
    EXPECT_GT(counts[i], 1800) << i;  // expected 2000, sd ~42
    EXPECT_LT(counts[i], 2200) << i;
  }
  // Seeded: the same seed gives the same batch.
  std::mt19937_64 a(3), b(3);
  std::vector<float> x(8 * buffer.layout().width()), y(8 * buffer.layout().width());
  buffer.sample(8, a, x.data());
  buffer.sample(8, b, y.data());
  EXPECT_EQ(x, y);
}

TEST(ReplayBuffer, MappingBatchEndsWithTheNewest) {
  qc::ReplayBuffer buffer(50, 2, 1);
  std::mt19937_64 rng(11);
  std::vector<float> rows(8 * buffer.layout().width());
  for (int i = 0; i < 120; ++i) {  // also across wrap-around
    buffer.add(numbered(i));
    ASSERT_TRUE(buffer.sample_with_newest(8, rng, rows.data()));
    EXPECT_EQ(rows[7 * buffer.layout().width()], float(i));
  }
  EXPECT_TRUE(buffer.sample_with_newest(1, rng, rows.data()));
  EXPECT_EQ(rows[0], 119.0f);
}

TEST(ReplayBuffer, NonFiniteRowsAreReported) {
  qc::ReplayBuffer buffer(10, 2, 1);
  qc::Transition t = numbered(1);
  t.reward = std::numeric_limits<double>::quiet_NaN();
  buffer.add(t);
  std::mt19937_64 rng(1);
  std::vector<float> rows(4 * buffer.layout().width());
  EXPECT_FALSE(buffer.sample(4, rng, rows.data()));
  EXPECT_THROW(buffer.add(qc::Transition{{1.0}, {1.0}, 0.0, {1.0, 2.0}, false, false}),
               std::invalid_argument);
}

TEST(ReplayBuffer, SaveLoadRoundTrip) {
  const std::string path = temp_path("qavatar_replay_test");
  qc::ReplayBuffer buffer(5, 2, 1);
  for (int i = 0; i < 7; ++i) buffer.add(numbered(i, i == 3, i == 4));
  buffer.save(path);
  qc::ReplayBuffer loaded(5, 2, 1);
  loaded.load(path);
  EXPECT_EQ(loaded.size(), 5);
  EXPECT_EQ(loaded.total_added(), 7);
  EXPECT_EQ(loaded.newest_index(), buffer.newest_index());
  const int64_t w = buffer.layout().width();
  std::vector<float> a(5 * w), b(5 * w);
  buffer.copy_rows(0, 5, a.data());
  loaded.copy_rows(0, 5, b.data());
  EXPECT_EQ(a, b);
  // Both continue identically.
  buffer.add(numbered(7));
  loaded.add(numbered(7));
  buffer.copy_rows(0, 5, a.data());
  loaded.copy_rows(0, 5, b.data());
  EXPECT_EQ(a, b);
  // Dims mismatch names both sides.
  qc::ReplayBuffer other(5, 3, 1);
  try {
    other.load(path);
    FAIL() << "loaded a buffer of other dims";
  } catch (const qc::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("replay.obs_dim: checkpoint 2, expected 3"),
              std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
