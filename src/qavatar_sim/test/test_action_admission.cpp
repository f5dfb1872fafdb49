// sim_node's action admission: which actions answer the env now, what is counted as ignored,
// and the evaluation under way.
#include <gtest/gtest.h>

#include "action_admission.hpp"

using qavatar_sim::ActionAdmission;

TEST(ActionAdmission, LockstepTakesOnlyThePendingEpisodeAndStepOfItsOwnEnv) {
  ActionAdmission a(3, true);
  EXPECT_TRUE(a.accept(3, 0, 0, 0));
  EXPECT_FALSE(a.accept(4, 0, 0, 0));  // another env on a shared namespace
  EXPECT_FALSE(a.accept(3, 0, 1, 0));  // a step not taken yet
  a.next_step();
  EXPECT_FALSE(a.accept(3, 0, 0, 0));  // the step just taken
  EXPECT_TRUE(a.accept(3, 0, 1, 0));
  a.next_episode();
  a.start_episode();
  EXPECT_EQ(a.ids().episode, 1u);
  EXPECT_EQ(a.ids().step, 0u);
  EXPECT_TRUE(a.accept(3, 1, 0, 0));
  const ActionAdmission::Ignored ignored = a.take_ignored();
  EXPECT_EQ(ignored.wrong_env, 1u);
  EXPECT_EQ(ignored.last_wrong_env, 4u);
  EXPECT_EQ(ignored.stale, 2u);
  const ActionAdmission::Ignored none = a.take_ignored();  // taken: counted once
  EXPECT_EQ(none.wrong_env + none.stale, 0u);
}

TEST(ActionAdmission, RealtimeTakesAnyStepOfTheEpisode) {
  ActionAdmission a(0, false);
  EXPECT_TRUE(a.accept(0, 0, 17, 0));
  a.next_episode();
  EXPECT_FALSE(a.accept(0, 0, 18, 0));
  EXPECT_TRUE(a.accept(0, 1, 0, 0));
  EXPECT_EQ(a.take_ignored().stale, 1u);
}

TEST(ActionAdmission, AnEvaluationRefusesOlderWeightsAndEndsWithItsLastSeed) {
  ActionAdmission a(0, true);
  EXPECT_EQ(a.min_policy_version(false), 0u);
  EXPECT_EQ(a.min_policy_version(true), 1u);  // once weights exist, never a random action
  a.begin_evaluation({11, 12}, 5);
  EXPECT_TRUE(a.in_evaluation());
  EXPECT_EQ(a.min_policy_version(true), 5u);
  EXPECT_FALSE(a.accept(0, 0, 0, 4));
  EXPECT_TRUE(a.accept(0, 0, 0, 5));
  EXPECT_EQ(a.take_evaluation_seed(), 11u);
  EXPECT_FALSE(a.finish_evaluation_episode());  // a seed is left
  EXPECT_EQ(a.take_evaluation_seed(), 12u);
  EXPECT_TRUE(a.finish_evaluation_episode());
  EXPECT_FALSE(a.in_evaluation());
  EXPECT_TRUE(a.accept(0, 0, 0, 0));  // no evaluation: any version
}
