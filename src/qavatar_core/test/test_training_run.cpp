// The one way a training process builds its run (rl/training_run.hpp) and the method registry
// (rl/method.hpp) it attaches from.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "point_mass_env.hpp"
#include "qavatar_core/rl/method.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "qavatar_core/rl/training_run.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/parameters.hpp"
#include "qavatar_msgs/testing/config_error.hpp"
#include "run_files.hpp"

namespace qc = qavatar_core;
namespace fs = std::filesystem;

namespace {

using qc::test::temp_dir;

using qavatar_msgs::testing::config_error;

TEST(Methods, TheRegistryListsEachMethodOnceWithWhatItNeeds) {
  EXPECT_EQ(qc::method_names(), (std::vector<std::string>{"sac", "qavatar", "dqt", "fixed_alpha",
                                                          "identity_mapping", "ft"}));
  const qc::MethodInfo& sac = qc::find_method("sac");
  EXPECT_FALSE(sac.uses_source || sac.uses_flows || sac.uses_hybrid_critic);
  const qc::MethodInfo& ft = qc::find_method("ft");
  EXPECT_TRUE(ft.uses_source);
  EXPECT_FALSE(ft.uses_flows || ft.uses_hybrid_critic);
  for (const char* learned : {"qavatar", "dqt", "fixed_alpha"}) {
    const qc::MethodInfo& m = qc::find_method(learned);
    EXPECT_TRUE(m.uses_source && m.uses_flows && m.uses_hybrid_critic) << learned;
  }
  const qc::MethodInfo& identity = qc::find_method("identity_mapping");
  EXPECT_TRUE(identity.uses_source && identity.uses_hybrid_critic);
  EXPECT_FALSE(identity.uses_flows);
  for (const qc::MethodInfo& m : qc::registered_methods()) {
    EXPECT_NE(m.attach, nullptr) << m.name;
    EXPECT_FALSE(m.summary.empty()) << m.name;
  }
  const std::string why = config_error([] { qc::find_method("qavatr"); });
  EXPECT_NE(why.find("'qavatr'"), std::string::npos) << why;
  EXPECT_NE(why.find("sac, qavatar, dqt, fixed_alpha, identity_mapping, ft"), std::string::npos)
      << why;
}

TEST(Methods, AnUnknownMethodParameterIsRefusedListingTheRegisteredOnes) {
  qavatar_msgs::Parameters p("t");
  qc::declare_qavatar_parameters(p, "qavatar.");
  const std::string why = config_error([&] { p.set_override("qavatar.method:=bogus"); });
  EXPECT_NE(why.find("identity_mapping"), std::string::npos) << why;
}

TEST(TrainingRun, TheRunsSeedReachesEveryPartAndTheSourcesAreSplit) {
  qavatar_msgs::Parameters p("t");
  p.declare("out", std::string(), "run directory");
  qc::declare_training_run_parameters(p, true);
  p.set_override("seed:=17");
  p.set_override("source:=a,b");
  p.set_override("qavatar.method:=identity_mapping");
  const qc::TrainingRunConfig c = qc::training_run_config_from_parameters(p);
  EXPECT_EQ(c.seed, 17u);
  EXPECT_EQ(c.sac.seed, 17u);
  EXPECT_EQ(c.trainer.seed, 17u);
  EXPECT_EQ(c.method.seed, 17u);
  EXPECT_EQ(c.method.method, "identity_mapping");
  EXPECT_EQ(c.sources, (std::vector<std::string>{"a", "b"}));
}

TEST(TrainingRun, WithoutTheMethodSectionTheRunIsPlainSac) {
  qavatar_msgs::Parameters p("t");
  p.declare("out", std::string(), "run directory");
  qc::declare_training_run_parameters(p, false);
  EXPECT_FALSE(p.has("qavatar.method"));
  EXPECT_FALSE(p.has("source"));
  const qc::TrainingRunConfig c = qc::training_run_config_from_parameters(p);
  EXPECT_EQ(c.method.method, "sac");
  EXPECT_TRUE(c.sources.empty());
}

qc::TrainingRunConfig small_run(const std::string& out) {
  qc::TrainingRunConfig c;
  c.out = out;
  c.method.method = "sac";
  c.sac.hidden_sizes = {32, 32};
  c.sac.batch_size = 32;
  c.sac.learning_starts = 50;
  c.trainer.total_steps = 200;
  c.trainer.eval_interval = 100;
  c.trainer.eval_episodes = 2;
  c.trainer.log_interval = 100;
  c.trainer.checkpoint_interval = 100;
  c.seed = c.sac.seed = c.trainer.seed = 3;
  return c;
}

TEST(TrainingRun, ErrorsNameTheFlagsOfTheProcessThatGotThem) {
  const std::string dir = temp_dir("run_flags");
  qc::TrainingRunConfig c = small_run("");
  EXPECT_NE(config_error([&] { qc::validate(c); }).find("(--out) is empty"), std::string::npos);
  c.out = dir;
  c.resume = true;
  EXPECT_NE(config_error([&] { qc::validate(c); }).find("--resume: no checkpoint in '" + dir),
            std::string::npos);
  c.resume = false;
  c.method.method = "qavatar";
  EXPECT_NE(config_error([&] { qc::validate(c); }).find("method 'qavatar' needs --source DIR"),
            std::string::npos);
  c.flags = {"-p resume:=true", "-p out:=DIR", "-p source:=DIR"};
  EXPECT_NE(config_error([&] { qc::validate(c); }).find("needs -p source:=DIR"), std::string::npos);
  c.method.method = "sac";
  EXPECT_EQ(config_error([&] { qc::validate(c); }), "");
}

// A run built, stopped and built again with resume continues exactly: the rows of progress.csv
// equal an uninterrupted run's; a run directory with checkpoints is refused without resume.
TEST(TrainingRun, AStoppedRunBuiltAgainWithResumeEqualsAnUninterruptedOne) {
  const std::string a = temp_dir("run_straight"), b = temp_dir("run_resumed");
  auto train = [](const qc::TrainingRunConfig& c, int64_t stop_at) {
    qc::test::PointMassEnv train_env, eval_env;
    qc::TrainingRun run(c, qc::sac_dims_from_spec(train_env.spec()), &train_env, &eval_env);
    const bool resumed = run.resume_if_requested();
    EXPECT_EQ(resumed, c.resume);
    EXPECT_TRUE(run.method().metric_keys().empty());  // plain SAC adds none
    run.trainer().run([&] { return run.sac().env_steps() >= stop_at; }, nullptr);
    return run.trainer().steps();
  };
  EXPECT_EQ(train(small_run(a), 200), 200);
  EXPECT_EQ(train(small_run(b), 100), 100);
  const std::string refused = config_error([&] { train(small_run(b), 200); });
  EXPECT_NE(refused.find("already has checkpoints: pass --resume"), std::string::npos) << refused;
  qc::TrainingRunConfig resume = small_run(b);
  resume.resume = true;
  EXPECT_EQ(train(resume, 200), 200);
  const auto la = qc::test::lines_of(a + "/progress.csv");
  const auto lb = qc::test::lines_of(b + "/progress.csv");
  ASSERT_EQ(la.size(), 3u);
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) {
    EXPECT_EQ(qc::test::without_time_columns(la[i]), qc::test::without_time_columns(lb[i]))
        << "row " << i;
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

}  // namespace
