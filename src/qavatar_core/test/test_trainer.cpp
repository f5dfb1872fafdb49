// The training loop: evaluation arithmetic, progress.csv, best model, and exact resume.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "point_mass_env.hpp"
#include "qavatar_core/io/checkpoint.hpp"
#include "qavatar_core/io/progress_log.hpp"
#include "qavatar_core/rl/evaluation.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/trainer.hpp"
#include "qavatar_msgs/errors.hpp"
#include "run_files.hpp"
#include "small_sac.hpp"

namespace qc = qavatar_core;
namespace fs = std::filesystem;

namespace {

// Reward 1 per step for `length` steps, success on the last one.
class CountingEnv : public qc::Env {
 public:
  explicit CountingEnv(int length) : length_(length) {
    spec_.observation_space = qc::Box{{0.0}, {1e9}, {"t"}};
    spec_.action_space = qc::Box{{-1.0}, {1.0}, {"a"}};
  }
  const qc::EnvSpec& spec() const override { return spec_; }
  std::vector<double> reset(uint64_t seed) override {
    seeds.push_back(seed);
    t_ = 0;
    return {0.0};
  }
  qc::StepResult step(const std::vector<double>& a) override {
    ++t_;
    qc::StepResult r;
    r.observation = {static_cast<double>(t_)};
    r.reward = 1.0 + a.at(0);
    r.truncated = t_ >= length_;
    r.info.success = t_ == length_;
    return r;
  }
  std::vector<uint64_t> seeds;

 private:
  qc::EnvSpec spec_;
  int length_;
  int t_ = 0;
};

using qc::test::lines_of;
using qc::test::temp_dir;
using qc::test::without_time_columns;

TEST(Evaluation, ReturnsLengthsAndSuccessAreCountedPerEpisode) {
  CountingEnv env(4);
  const auto r = qc::evaluate_policy(
      env, [](const std::vector<double>&) { return std::vector<double>{0.5}; }, 3, 11);
  ASSERT_EQ(r.returns.size(), 3u);
  for (double ret : r.returns) EXPECT_DOUBLE_EQ(ret, 4 * 1.5);
  EXPECT_EQ(r.lengths, (std::vector<int>{4, 4, 4}));
  EXPECT_DOUBLE_EQ(r.mean_return(), 6.0);
  EXPECT_DOUBLE_EQ(r.std_return(), 0.0);
  EXPECT_DOUBLE_EQ(r.success_rate(), 1.0);
  // Distinct, reproducible episode seeds.
  EXPECT_NE(env.seeds[0], env.seeds[1]);
  EXPECT_EQ(env.seeds[0], qc::episode_seed(11, 1, 0));
}

TEST(Evaluation, StdIsThePopulationStd) {
  qc::EvaluationResult r;
  r.returns = {1.0, 3.0};
  EXPECT_DOUBLE_EQ(r.mean_return(), 2.0);
  EXPECT_DOUBLE_EQ(r.std_return(), 1.0);
}

TEST(ProgressLog, ResumeDropsRowsWrittenAfterTheCheckpoint) {
  const std::string dir = temp_dir("log");
  fs::create_directories(dir);
  const std::string path = dir + "/progress.csv";
  {
    qc::ProgressLog log(path, {"steps", "x"});
    for (int s = 100; s <= 500; s += 100) log.write({{"steps", s}, {"x", s * 0.5}});
  }
  {
    qc::ProgressLog log(path, {"steps", "x"}, 300);
    log.write({{"steps", 400}});
  }
  EXPECT_EQ(lines_of(path),
            (std::vector<std::string>{"steps,x", "100,50", "200,100", "300,150", "400,"}));
  EXPECT_THROW(qc::ProgressLog(path, {"steps", "y"}, 300), qavatar_msgs::ConfigError);
}

TEST(ProgressLog, ResumeDropsARowTornByACrash) {
  const std::string dir = temp_dir("torn");
  fs::create_directories(dir);
  const std::string path = dir + "/progress.csv";
  {
    qc::ProgressLog log(path, {"steps", "x"});
    for (int s = 100; s <= 200; s += 100) log.write({{"steps", s}, {"x", 1}});
  }
  // The process died while appending the row "300,1": only "3" reached the file.
  std::ofstream(path, std::ios::app) << "3";
  {
    qc::ProgressLog log(path, {"steps", "x"}, 200);
    log.write({{"steps", 300}, {"x", 2}});
  }
  EXPECT_EQ(lines_of(path), (std::vector<std::string>{"steps,x", "100,1", "200,1", "300,2"}));
  fs::remove_all(dir);
}

qc::SacConfig small_sac(uint64_t seed) { return qc::test::small_sac(seed, 32, 50, 1000000); }

qc::TrainerConfig small_trainer(int64_t steps) { return qc::test::small_trainer(steps, 100, 200); }

TEST(Trainer, WritesProgressBestModelAndFinalModel) {
  const std::string dir = temp_dir("basic");
  qc::test::PointMassEnv train_env, eval_env;
  qc::Sac sac(small_sac(1), qc::sac_dims_from_spec(train_env.spec()));
  qc::Trainer trainer(small_trainer(400), sac, train_env, eval_env, dir);
  int reports = 0;
  trainer.run([] { return false; }, [&](const qc::TrainingProgress&) { ++reports; }, 0.0);
  EXPECT_EQ(trainer.steps(), 400);
  EXPECT_GT(reports, 0);
  const auto lines = lines_of(dir + "/progress.csv");
  ASSERT_EQ(lines.size(), 5u);  // header + 4 rows
  EXPECT_EQ(lines[0].rfind("time/total_timesteps,", 0), 0u);
  EXPECT_EQ(lines[4].rfind("400,", 0), 0u);
  EXPECT_NO_THROW(qc::read_checkpoint_manifest(dir + "/best/sac.ckpt"));
  EXPECT_NO_THROW(qc::read_checkpoint_manifest(dir + "/final/sac.ckpt"));
  EXPECT_EQ(lines_of(dir + "/checkpoints/latest"), (std::vector<std::string>{"ckpt_00000400"}));
}

// PointMassEnv under a name that YAML must quote and escape.
class AwkwardlyNamedEnv : public qc::test::PointMassEnv {
 public:
  AwkwardlyNamedEnv() : spec_(PointMassEnv::spec()) {
    spec_.task = "door: \"v2\"\nsecond line";
    spec_.robot = "'panda' # not a comment";
    spec_.task_version = 7;
  }
  const qc::EnvSpec& spec() const override { return spec_; }

 private:
  qc::EnvSpec spec_;
};

TEST(Trainer, BestEvalAndTaskYamlReadBackToTheSameValues) {
  const std::string dir = temp_dir("eval_yaml");
  AwkwardlyNamedEnv train_env, eval_env;
  // (the agent's dims keep the plain name: this test is about eval.yaml, not the manifest)
  qc::Sac sac(small_sac(1), qc::sac_dims_from_spec(qc::test::PointMassEnv().spec()));
  qc::Trainer trainer(small_trainer(100), sac, train_env, eval_env, dir);
  trainer.run([] { return false; }, nullptr);
  const YAML::Node yaml = YAML::LoadFile(dir + "/best/eval.yaml");
  EXPECT_EQ(yaml["task"].as<std::string>(), "door: \"v2\"\nsecond line");
  EXPECT_EQ(yaml["robot"].as<std::string>(), "'panda' # not a comment");
  EXPECT_EQ(yaml["steps"].as<int64_t>(), 100);
  EXPECT_EQ(yaml["eval_episodes"].as<int64_t>(), 2);
  const auto& p = trainer.last_progress();
  ASSERT_TRUE(p.has_eval);
  EXPECT_NEAR(yaml["eval_mean_return"].as<double>(), p.last_eval_mean,
              1e-8 * std::abs(p.last_eval_mean));
  EXPECT_NEAR(yaml["eval_std_return"].as<double>(), p.last_eval_std,
              1e-8 * std::abs(p.last_eval_std) + 1e-12);
  const double success = yaml["eval_success_rate"].as<double>();
  EXPECT_TRUE(success == 0.0 || success == 0.5 || success == 1.0) << success;  // 2 episodes
  // task.yaml: what the run trained on, for the report's baselines of that task version.
  const YAML::Node task = YAML::LoadFile(dir + "/task.yaml");
  EXPECT_EQ(task["task"].as<std::string>(), "door: \"v2\"\nsecond line");
  EXPECT_EQ(task["robot"].as<std::string>(), "'panda' # not a comment");
  EXPECT_EQ(task["task_version"].as<int>(), 7);
  fs::remove_all(dir);
}

// Rewrites a loop-state file in the layout of builds before the state list: one
// "trainer_state" section holding the same fields in order.
void rewrite_as_legacy_loop_state(const std::string& path) {
  const qc::CheckpointReader r(path);
  qc::ByteReader counters(r.section("trainer.counters"), "counters");
  qc::ByteReader recent(r.section("trainer.recent"), "recent");
  qc::ByteReader eval(r.section("trainer.eval"), "eval");
  qc::ByteWriter w;
  for (int i = 0; i < 3; ++i) w.put<int64_t>(counters.get<int64_t>());  // steps, episodes, evals
  for (int i = 0; i < 2; ++i) w.put<double>(counters.get<double>());    // best, elapsed
  const auto n = recent.get<uint64_t>();
  w.put<uint64_t>(n);
  for (uint64_t i = 0; i < n; ++i) {
    w.put<double>(recent.get<double>());
    w.put<int64_t>(recent.get<int64_t>());
    w.put<uint8_t>(recent.get<uint8_t>());
  }
  w.put<uint8_t>(eval.get<bool>() ? 1 : 0);
  w.put<int64_t>(eval.get<int64_t>());
  w.put<double>(eval.get<double>());
  w.put<double>(eval.get<double>());
  qc::CheckpointWriter out(path);
  out.add("manifest", r.section("manifest"));
  out.add("trainer_state", w.bytes());
  out.commit();
}

// Stops at step 200, a checkpoint and an episode boundary (horizon 20), so the resumed run must
// reproduce the uninterrupted one row for row; `legacy`: the checkpoint's loop state is first
// rewritten in the older layout.
void expect_resumed_run_equals_uninterrupted(bool legacy) {
  const std::string a = temp_dir("straight"), b = temp_dir(legacy ? "resumed_legacy" : "resumed");
  {
    qc::test::PointMassEnv train_env, eval_env;
    qc::Sac sac(small_sac(3), qc::sac_dims_from_spec(train_env.spec()));
    qc::Trainer trainer(small_trainer(400), sac, train_env, eval_env, a);
    trainer.run([] { return false; }, nullptr);
  }
  {
    qc::test::PointMassEnv train_env, eval_env;
    qc::Sac sac(small_sac(3), qc::sac_dims_from_spec(train_env.spec()));
    qc::Trainer trainer(small_trainer(400), sac, train_env, eval_env, b);
    trainer.run([&] { return sac.env_steps() >= 200; }, nullptr);
    EXPECT_EQ(trainer.steps(), 200);
  }
  if (legacy) rewrite_as_legacy_loop_state(b + "/checkpoints/ckpt_00000200.state");
  {
    qc::test::PointMassEnv train_env, eval_env;
    qc::Sac sac(small_sac(99),
                qc::sac_dims_from_spec(train_env.spec()));  // seed overwritten by resume
    qc::Trainer trainer(small_trainer(400), sac, train_env, eval_env, b);
    ASSERT_TRUE(trainer.resume());
    EXPECT_EQ(trainer.steps(), 200);
    trainer.run([] { return false; }, nullptr);
    EXPECT_EQ(trainer.steps(), 400);
  }
  const auto la = lines_of(a + "/progress.csv"), lb = lines_of(b + "/progress.csv");
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) {
    EXPECT_EQ(without_time_columns(la[i]), without_time_columns(lb[i])) << "row " << i;
  }
}

TEST(Trainer, InterruptedAndResumedRunEqualsAnUninterruptedOne) {
  expect_resumed_run_equals_uninterrupted(false);
}

// Runs checkpointed by builds before the state list still resume exactly.
TEST(Trainer, ResumesALoopStateWrittenInTheOlderLayout) {
  expect_resumed_run_equals_uninterrupted(true);
}

TEST(Trainer, ResumeWithoutCheckpointReportsFalse) {
  const std::string dir = temp_dir("empty");
  qc::test::PointMassEnv train_env, eval_env;
  qc::Sac sac(small_sac(1), qc::sac_dims_from_spec(train_env.spec()));
  qc::Trainer trainer(small_trainer(100), sac, train_env, eval_env, dir);
  EXPECT_FALSE(trainer.resume());
}

// An evaluation env that takes its time, so a concurrent evaluation is still running while
// training writes further rows (they must wait for it).
class SlowPointMassEnv : public qc::test::PointMassEnv {
 public:
  qc::StepResult step(const std::vector<double>& action) override {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    return PointMassEnv::step(action);
  }
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Evaluation every 50 steps, rows every 100, checkpoints every 200: the same run with the
// evaluation on the training thread and on a second thread.
void train_with_evaluation(bool concurrent, const std::string& dir) {
  SlowPointMassEnv train_env, eval_env;
  qc::Sac sac(small_sac(4), qc::sac_dims_from_spec(train_env.spec()));
  auto config = qc::test::small_trainer(600, 50, 200);
  config.concurrent_evaluation = concurrent;
  qc::Trainer trainer(config, sac, train_env, eval_env, dir);
  trainer.run([] { return false; }, nullptr);
}

TEST(Trainer, AConcurrentEvaluationWritesWhatASerialOneWrites) {
  const std::string serial = temp_dir("eval_serial"), concurrent = temp_dir("eval_concurrent");
  train_with_evaluation(false, serial);
  train_with_evaluation(true, concurrent);
  const auto a = lines_of(serial + "/progress.csv"), b = lines_of(concurrent + "/progress.csv");
  ASSERT_EQ(a.size(), 7u);  // header + 6 rows
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(without_time_columns(a[i]), without_time_columns(b[i])) << "row " << i;
  }
  // best/ is the agent as it was at the best evaluation's step, not when that one finished.
  for (const char* file : {"/best/sac.ckpt", "/best/eval.yaml", "/final/sac.ckpt",
                           "/checkpoints/latest", "/checkpoints/ckpt_00000400.sac"}) {
    const std::string x = file_bytes(serial + file), y = file_bytes(concurrent + file);
    EXPECT_FALSE(x.empty()) << file;
    EXPECT_TRUE(x == y) << file << " differs";
  }
  // The loop state holds each run's wall time; everything else in it must agree.
  const qc::CheckpointReader sx(serial + "/checkpoints/ckpt_00000400.state"),
      sy(concurrent + "/checkpoints/ckpt_00000400.state");
  EXPECT_EQ(sx.section("trainer.eval"), sy.section("trainer.eval"));
  EXPECT_EQ(sx.section("trainer.recent"), sy.section("trainer.recent"));
  fs::remove_all(serial);
  fs::remove_all(concurrent);
}

TEST(Checkpoint, AnImageTakenInMemoryIsTheFileItWouldHaveWritten) {
  const std::string dir = temp_dir("image");
  fs::create_directories(dir);
  qc::test::PointMassEnv env;
  qc::Sac sac(small_sac(2), qc::sac_dims_from_spec(env.spec()));
  for (int i = 0; i < 40; ++i) {
    sac.observe({{0.1 * i}, {0.0}, -1.0, {0.1 * i + 0.1}, false, false});
  }
  sac.update();
  sac.save_checkpoint(dir + "/direct.ckpt", true);
  const std::string image = sac.checkpoint_image(true);
  EXPECT_EQ(image, file_bytes(dir + "/direct.ckpt"));
  qc::write_file_atomically(dir + "/later.ckpt", image);
  qc::Sac restored(small_sac(9), qc::sac_dims_from_spec(env.spec()));
  restored.load_checkpoint(dir + "/later.ckpt");
  EXPECT_EQ(restored.env_steps(), 40);
  EXPECT_EQ(restored.replay_buffer().size(), 40);
  fs::remove_all(dir);
}

TEST(Sac, APolicyCopyActsAsTheActorDidWhenItWasTaken) {
  qc::test::PointMassEnv env;
  qc::Sac sac(small_sac(6), qc::sac_dims_from_spec(env.spec()));
  for (int i = 0; i < 60; ++i)
    sac.observe({{0.02 * i}, {0.5}, -0.5, {0.02 * i + 0.1}, false, false});
  const auto copy = sac.deterministic_policy_copy();
  const std::vector<double> before = sac.act({0.3}, true);
  for (int i = 0; i < 5; ++i) sac.train_step();
  EXPECT_NE(sac.act({0.3}, true), before);  // the actor moved on
  std::vector<double> from_thread;
  std::thread([&] { from_thread = copy({0.3}); }).join();
  EXPECT_EQ(from_thread, before);  // bit for bit
  EXPECT_THROW(copy({0.3, 0.1}), std::invalid_argument);
}

TEST(Trainer, OnlyTheNewestCheckpointsAreKept) {
  const std::string dir = temp_dir("keep");
  qc::test::PointMassEnv train_env, eval_env;
  qc::Sac sac(small_sac(1), qc::sac_dims_from_spec(train_env.spec()));
  auto config = small_trainer(1000);
  config.checkpoint_interval = 100;
  config.eval_interval = 0;
  config.checkpoint_replay_buffer = false;
  qc::Trainer trainer(config, sac, train_env, eval_env, dir);
  trainer.run([] { return false; }, nullptr);
  std::ifstream old_one(dir + "/checkpoints/ckpt_00000800.sac");
  std::ifstream kept(dir + "/checkpoints/ckpt_00000900.sac");
  std::ifstream newest(dir + "/checkpoints/ckpt_00001000.sac");
  EXPECT_FALSE(old_one.good());
  EXPECT_TRUE(kept.good());
  EXPECT_TRUE(newest.good());
}

// Snapshots: one per snapshot_interval, all kept, each the agent its step's evaluation used
// (best/ is the snapshot of the best evaluation's step), the last one the final model.
TEST(Trainer, SnapshotsAreTheAgentOfTheirStepAndAllAreKept) {
  const std::string dir = temp_dir("snapshots");
  qc::test::PointMassEnv train_env, eval_env;
  qc::Sac sac(small_sac(1), qc::sac_dims_from_spec(train_env.spec()));
  auto config = small_trainer(600);
  config.snapshot_interval = 100;
  qc::Trainer trainer(config, sac, train_env, eval_env, dir);
  trainer.run([] { return false; }, nullptr);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir + "/snapshots")) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names.front(), "step_0000000100");
  EXPECT_EQ(names.back(), "step_0000000600");
  const YAML::Node best = YAML::LoadFile(dir + "/best/eval.yaml");
  char best_name[32];
  std::snprintf(best_name, sizeof best_name, "step_%010lld", best["steps"].as<long long>());
  EXPECT_EQ(file_bytes(dir + "/snapshots/" + best_name + "/sac.ckpt"),
            file_bytes(dir + "/best/sac.ckpt"))
      << "the snapshot of step " << best["steps"].as<long long>() << " is not best/";
  EXPECT_EQ(file_bytes(dir + "/snapshots/step_0000000600/sac.ckpt"),
            file_bytes(dir + "/final/sac.ckpt"));
  qc::Sac restored(small_sac(9), qc::sac_dims_from_spec(train_env.spec()));
  restored.load_checkpoint(dir + "/snapshots/step_0000000300/sac.ckpt");
  EXPECT_EQ(restored.env_steps(), 300);
  EXPECT_EQ(restored.replay_buffer().size(), 0);  // no replay buffer in a snapshot
  fs::remove_all(dir);
}

}  // namespace
