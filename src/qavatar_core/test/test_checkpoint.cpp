// Checkpoints: exact resume, corruption and truncation, interrupted writes, manifest checks,
// the on-disk format (byte for byte, and the shipped source models still load), atomic files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/io/state_list.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_msgs/errors.hpp"
#include "rl/sac_internals.hpp"
#include "small_sac.hpp"

namespace qc = qavatar_core;
namespace fs = std::filesystem;

namespace {

qc::SacConfig small_config(uint64_t seed) { return qc::test::small_sac(seed, 32, 10, 500); }

qc::Transition transition(std::mt19937_64& rng, const std::vector<double>& action) {
  std::normal_distribution<double> n;
  qc::Transition t;
  for (int i = 0; i < 3; ++i) t.observation.push_back(n(rng));
  t.action = action;
  for (int i = 0; i < 3; ++i) t.next_observation.push_back(n(rng));
  t.reward = n(rng);
  t.terminated = n(rng) > 1.5;
  return t;
}

// One env step of a fake loop: act (stochastic), store, update.
qc::Metrics step(qc::Sac& sac, std::mt19937_64& data) {
  std::normal_distribution<double> n;
  const auto action = sac.act({n(data), n(data), n(data)});
  sac.observe(transition(data, action));
  return sac.update();
}

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    qc::set_compute_threads(1);
    dir_ = fs::temp_directory_path() / ("qavatar_ckpt_test." + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST(Crc32, KnownValue) { EXPECT_EQ(qc::crc32("123456789", 9), 0xCBF43926u); }

TEST(Crc32, ContinuesAnEarlierValue) {  // CheckpointWriter streams the CRC piece by piece
  EXPECT_EQ(qc::crc32("6789", 4, qc::crc32("12345", 5)), 0xCBF43926u);
  EXPECT_EQ(qc::crc32(nullptr, 0, 0xCBF43926u), 0xCBF43926u);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// One list serves save and load; loading decodes every entry before applying any, so an entry
// that does not fit (here a tensor of another size) leaves every field as it was.
TEST_F(CheckpointTest, StateListRoundTripsAndAppliesNothingWhenAnEntryFails) {
  int64_t count = 7;
  double value = 0.25;
  torch::Tensor weights = torch::arange(6, torch::kFloat32);
  qc::StateList saved;
  saved.values("scalars", &count, &value);
  saved.tensor("weights", weights);
  const std::string path = (dir_ / "state.ckpt").string();
  {
    qc::CheckpointWriter w(path);
    saved.save(w);
    w.commit();
  }
  int64_t count2 = 0;
  double value2 = 0.0;
  torch::Tensor weights2 = torch::zeros({6});
  qc::StateList loaded;
  loaded.values("scalars", &count2, &value2);
  loaded.tensor("weights", weights2);
  loaded.load(qc::CheckpointReader(path));
  EXPECT_EQ(count2, 7);
  EXPECT_EQ(value2, 0.25);
  EXPECT_TRUE(torch::equal(weights2, weights));

  int64_t count3 = -1;
  double value3 = -1.0;
  torch::Tensor wrong_size = torch::zeros({5});
  qc::StateList mismatched;
  mismatched.values("scalars", &count3, &value3);  // decodes fine ...
  mismatched.tensor("weights", wrong_size);        // ... this one does not
  EXPECT_THROW(mismatched.load(qc::CheckpointReader(path)), qc::CheckpointError);
  EXPECT_EQ(count3, -1) << "nothing is applied when any entry fails";
  EXPECT_EQ(value3, -1.0);
  qc::StateList missing;
  missing.values("scalars", &count3, &value3);
  missing.values("absent", &count3);
  EXPECT_THROW(missing.load(qc::CheckpointReader(path)), qc::CheckpointError);
  EXPECT_EQ(count3, -1);
}

TEST_F(CheckpointTest, OnDiskLayoutIsUnchanged) {
  qc::CheckpointWriter writer(path("tiny.ckpt"));
  writer.add("ab", std::string("xyz"));
  writer.commit();
  // Format version 1 spelled out; the CRC-32 was computed outside this code base.
  const std::string expected(
      "QAVCKPT\n"
      "\x01\0\0\0"  // format_version
      "\x02\0\0\0"
      "ab"  // name_len, name
      "\x03\0\0\0\0\0\0\0"
      "xyz"                 // size, bytes
      "\0\0\0\0"            // end of sections
      "\x21\0\0\0\0\0\0\0"  // 33 bytes before this field
      "\xd3\x2c\x3b\x52",   // CRC-32 0x523b2cd3
      45);
  EXPECT_EQ(file_bytes(path("tiny.ckpt")), expected);
  EXPECT_EQ(qc::CheckpointReader(path("tiny.ckpt")).section("ab"), "xyz");
}

TEST(ShippedSources, EveryShippedSourceCheckpointLoads) {
  qc::set_compute_threads(1);
  // This file is src/qavatar_core/test/; the sources ship in src/qavatar_bringup/sources/.
  const fs::path sources = fs::path(__FILE__).parent_path() / "../../qavatar_bringup/sources";
  ASSERT_TRUE(fs::is_directory(sources)) << sources;
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(sources)) {
    const fs::path ckpt = entry.path() / "sac.ckpt";
    if (!fs::exists(ckpt)) continue;
    SCOPED_TRACE(ckpt.string());
    std::unique_ptr<qc::Sac> sac;
    ASSERT_NO_THROW(sac = qc::load_sac(ckpt.string()));
    const qc::Manifest m = qc::read_checkpoint_manifest(ckpt.string());
    EXPECT_EQ(m.at("algorithm"), "sac");
    const auto action =
        sac->act(std::vector<double>(static_cast<size_t>(sac->dims().obs_dim), 0.0), true);
    EXPECT_EQ(static_cast<int64_t>(action.size()), sac->dims().act_dim);
    ++loaded;
  }
  EXPECT_GE(loaded, 1) << "no */sac.ckpt under " << sources;
}

TEST_F(CheckpointTest, ResumedRunMatchesUninterruptedRun) {
  const qc::SacDims dims{3, 2, 0.9};
  qc::Sac a(small_config(7), dims);
  std::mt19937_64 data_a(99);
  for (int i = 0; i < 60; ++i) step(a, data_a);
  a.save_checkpoint(path("sac.ckpt"), true);
  std::mt19937_64 data_b = data_a;  // the environment side resumes at the same point

  std::vector<qc::Metrics> ma;
  for (int i = 0; i < 3; ++i) ma.push_back(step(a, data_a));

  qc::Sac b(small_config(12345), dims);  // other seed: everything must come from the file
  b.load_checkpoint(path("sac.ckpt"));
  EXPECT_EQ(b.env_steps(), 60);
  EXPECT_EQ(b.n_updates(), 50);
  for (int i = 0; i < 3; ++i) {
    const qc::Metrics mb = step(b, data_b);
    ASSERT_EQ(mb.size(), ma[i].size());
    for (const auto& [key, value] : ma[i])
      EXPECT_NEAR(mb.at(key), value, 1e-6) << key << " at step " << i;
  }
  EXPECT_LE(
      (a.actor().parameters().flat() - b.actor().parameters().flat()).abs().max().item<double>(),
      1e-6);
  EXPECT_LE(
      (a.critic().parameters().flat() - b.critic().parameters().flat()).abs().max().item<double>(),
      1e-6);
  EXPECT_LE((a.critic().target_parameters().flat() - b.critic().target_parameters().flat())
                .abs()
                .max()
                .item<double>(),
            1e-6);
  EXPECT_DOUBLE_EQ(a.entropy_coef(), b.entropy_coef());
  EXPECT_EQ(a.act({0.1, 0.2, 0.3}), b.act({0.1, 0.2, 0.3}));  // policy noise generator restored
}

TEST_F(CheckpointTest, WithoutReplayBufferKeepsTheNetworksOnly) {
  qc::Sac a(small_config(1), {3, 2, 0.9});
  std::mt19937_64 data(5);
  for (int i = 0; i < 20; ++i) step(a, data);
  a.save_checkpoint(path("small.ckpt"), false);
  qc::Sac b(small_config(2), {3, 2, 0.9});
  b.load_checkpoint(path("small.ckpt"));
  EXPECT_EQ(b.replay_buffer().size(), 0);
  EXPECT_TRUE(torch::equal(a.actor().parameters().flat(), b.actor().parameters().flat()));
  EXPECT_EQ(a.act({0.5, 0.5, 0.5}, true), b.act({0.5, 0.5, 0.5}, true));
  const auto loaded = qc::load_sac(path("small.ckpt"));
  EXPECT_EQ(loaded->dims().obs_dim, 3);
  EXPECT_EQ(loaded->config().hidden_sizes, (std::vector<int64_t>{32, 32}));
  EXPECT_EQ(loaded->act({0.5, 0.5, 0.5}, true), a.act({0.5, 0.5, 0.5}, true));
}

TEST_F(CheckpointTest, ManifestRecordsDimsHiddenSizesGammaAndSteps) {
  qc::Sac a(small_config(1), {3, 2, 0.9});
  a.save_checkpoint(path("m.ckpt"), false);
  const qc::Manifest m = qc::read_checkpoint_manifest(path("m.ckpt"));
  EXPECT_EQ(m.at("format_version"), "1");
  EXPECT_EQ(m.at("obs_dim"), "3");
  EXPECT_EQ(m.at("act_dim"), "2");
  EXPECT_EQ(m.at("hidden_sizes"), "[32, 32]");
  EXPECT_EQ(std::stod(m.at("gamma")), 0.9);
  EXPECT_EQ(m.at("env_steps"), "0");
  EXPECT_EQ(m.at("replay_buffer"), "omitted");
}

TEST_F(CheckpointTest, DimsMismatchNamesBothSides) {
  qc::Sac a(small_config(1), {3, 2, 0.9});
  a.save_checkpoint(path("dims.ckpt"), false);
  qc::SacConfig other = small_config(1);
  other.hidden_sizes = {16};
  qc::Sac b(other, {4, 2, 0.99});
  try {
    b.load_checkpoint(path("dims.ckpt"));
    FAIL() << "mismatched checkpoint accepted";
  } catch (const qavatar_msgs::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("obs_dim: checkpoint 3, expected 4"), std::string::npos) << what;
    EXPECT_NE(what.find("hidden_sizes: checkpoint [32, 32], expected [16]"), std::string::npos)
        << what;
    EXPECT_NE(what.find("gamma: checkpoint 0.9"), std::string::npos) << what;
    EXPECT_EQ(what.find("act_dim"), std::string::npos) << what;  // only what differs
  }
}

TEST_F(CheckpointTest, CorruptOrTruncatedFileIsRejectedAndStateKept) {
  qc::Sac a(small_config(1), {3, 2, 0.9});
  std::mt19937_64 data(5);
  for (int i = 0; i < 20; ++i) step(a, data);
  a.save_checkpoint(path("good.ckpt"), true);
  std::string bytes;
  {
    std::ifstream in(path("good.ckpt"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(path(name), std::ios::binary) << content;
    return path(name);
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x5A;
  qc::Sac b(small_config(2), {3, 2, 0.9});
  const torch::Tensor before = b.actor().parameters().flat().clone();
  auto expect_rejected = [&](const std::string& file, const std::string& phrase) {
    try {
      b.load_checkpoint(file);
      FAIL() << "accepted " << file;
    } catch (const qc::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  };
  expect_rejected(write("flipped.ckpt", flipped), "CRC-32 mismatch");
  expect_rejected(write("truncated.ckpt", bytes.substr(0, bytes.size() - 100)),
                  "truncated or corrupt");
  expect_rejected(write("short.ckpt", bytes.substr(0, 10)), "truncated or corrupt");
  expect_rejected(write("garbage.ckpt", "not a checkpoint at all"), "bad magic");
  expect_rejected(path("missing.ckpt"), "cannot open");
  EXPECT_TRUE(torch::equal(before, b.actor().parameters().flat()));
  EXPECT_EQ(b.env_steps(), 0);
}

TEST_F(CheckpointTest, InterruptedWriteLeavesThePreviousCheckpoint) {
  qc::Sac a(small_config(1), {3, 2, 0.9});
  a.save_checkpoint(path("latest.ckpt"), false);
  {
    qc::CheckpointWriter writer(path("latest.ckpt"));
    writer.add("manifest", std::string("half-written"));
    // destroyed without commit(), as when the process dies or an exception unwinds
  }
  EXPECT_NO_THROW(qc::Sac(small_config(3), {3, 2, 0.9}).load_checkpoint(path("latest.ckpt")));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1) << "temp file left behind";
}

TEST_F(CheckpointTest, AtomicWriteReplacesTheWholeFileAndLeavesNoTempFile) {
  qc::write_file_atomically(path("f.txt"), "a longer first version\n");
  qc::write_file_atomically(path("f.txt"), "second\n");
  EXPECT_EQ(file_bytes(path("f.txt")), "second\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  {
    qc::AtomicFile abandoned(path("f.txt"));
    abandoned.write("third\n", 6);
  }  // no commit: the old content stays
  EXPECT_EQ(file_bytes(path("f.txt")), "second\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  try {
    qc::write_file_atomically(path("missing_dir/f.txt"), "x");
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path("missing_dir/f.txt")), std::string::npos) << e.what();
  }
}

}  // namespace

// A section size near 2^64 used to wrap the parser's bounds check and send it back into the
// file, looping forever (found by fuzz_checkpoint); it must be refused as corrupt.
TEST(CheckpointReader, ASectionSizeThatWrapsAroundIsRefused) {
  std::string body("QAVCKPT\n", 8);
  const uint32_t version = qc::kCheckpointFormatVersion, name_len = 1;
  const uint64_t size = ~uint64_t{0} - 4;
  body.append(reinterpret_cast<const char*>(&version), 4);
  body.append(reinterpret_cast<const char*>(&name_len), 4);
  body.append("a");
  body.append(reinterpret_cast<const char*>(&size), 8);
  body.append(std::string(16, 'x'));
  const uint64_t length = body.size();
  body.append(reinterpret_cast<const char*>(&length), 8);
  const uint32_t crc = qc::crc32(body.data(), body.size());
  body.append(reinterpret_cast<const char*>(&crc), 4);
  const std::string path =
      (fs::temp_directory_path() / ("qavatar_wrap." + std::to_string(::getpid()) + ".ckpt"))
          .string();
  std::ofstream(path, std::ios::binary) << body;
  EXPECT_THROW(qc::CheckpointReader{path}, qc::CheckpointError);
  fs::remove(path);
}
