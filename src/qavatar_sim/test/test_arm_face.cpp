// The arm face's command gate (no DDS): what a driver's arm does with the commands it receives.
#include <gtest/gtest.h>

#include "qavatar_sim/arm_face.hpp"

namespace qs = qavatar_sim;
using Gate = qs::CommandGate;
using namespace std::chrono_literals;

namespace {

Gate::Command command(std::vector<double> v) { return {std::move(v), 0, 0, 0}; }

}  // namespace

TEST(CommandGate, AValidCommandStaysInForceForTwoPeriodsThenTheWatchdogHoldsOnce) {
  Gate gate(2, 50ms);
  const auto t0 = Gate::Clock::now();
  EXPECT_FALSE(gate.in_force(t0).command) << "no command yet: hold";
  ASSERT_TRUE(gate.offer(command({0.1, -0.2}), t0));
  Gate::Decision d = gate.in_force(t0 + 99ms);
  ASSERT_TRUE(d.command) << "within 2 periods the last command stays in force";
  EXPECT_EQ(d.command->values, (std::vector<double>{0.1, -0.2}));
  d = gate.in_force(t0 + 101ms);
  EXPECT_FALSE(d.command);
  EXPECT_TRUE(d.expired) << "the watchdog says when it ends a command";
  d = gate.in_force(t0 + 150ms);
  EXPECT_FALSE(d.command);
  EXPECT_FALSE(d.expired) << "reported once";
}

TEST(CommandGate, AnInvalidCommandIsCountedAndHoldsAtOnceWithItsReason) {
  Gate gate(2, 50ms);
  const auto t0 = Gate::Clock::now();
  ASSERT_TRUE(gate.offer(command({0.1, 0.2}), t0));
  EXPECT_FALSE(gate.offer(command({0.1, std::nan("")}), t0 + 10ms));
  Gate::Decision d = gate.in_force(t0 + 20ms);
  EXPECT_FALSE(d.command) << "a rejected command ends the one in force";
  EXPECT_NE(d.rejected.find("non-finite value nan at index 1"), std::string::npos) << d.rejected;
  EXPECT_TRUE(gate.in_force(t0 + 30ms).rejected.empty()) << "each rejection reported once";
  EXPECT_FALSE(gate.offer(command({1.0}), t0 + 40ms));
  EXPECT_NE(gate.in_force(t0 + 40ms).rejected.find("size 1, expected 2"), std::string::npos);
  EXPECT_EQ(gate.rejected(), 2u);
}

TEST(CommandGate, LockstepTakesEachAnswerOnceAndAClearedGateHasNone) {
  Gate gate(1, 50ms);
  const auto t0 = Gate::Clock::now();
  EXPECT_FALSE(gate.take()) << "nothing arrived";
  gate.offer({{0.5}, 7, 3, 4}, t0);
  ASSERT_TRUE(gate.has_pending());
  std::optional<Gate::Decision> d = gate.take();
  ASSERT_TRUE(d && d->command);
  EXPECT_EQ(d->command->policy_version, 7u);
  EXPECT_EQ(d->command->episode, 3u);
  EXPECT_EQ(d->command->step, 4u);
  EXPECT_FALSE(gate.take()) << "an answer is taken once";
  gate.offer(command({std::numeric_limits<double>::infinity()}), t0);
  d = gate.take();
  ASSERT_TRUE(d) << "a rejection answers the step too (it holds)";
  EXPECT_FALSE(d->command);
  EXPECT_FALSE(d->rejected.empty());
  gate.offer(command({0.5}), t0);
  gate.clear();
  EXPECT_FALSE(gate.take()) << "what came before a new episode answers nothing";
}

TEST(ArmFace, ARos2ControlCommandBecomesAClippedNormalisedActionWithTheGripperHeld) {
  const double v = qs::kActionVelocityScale;
  const std::vector<double> a = qs::action_from_rad_s({0.5 * v, -v, 1e300, -1e300}, 5);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_DOUBLE_EQ(a[0], 0.5);
  EXPECT_DOUBLE_EQ(a[1], -1.0);
  EXPECT_DOUBLE_EQ(a[2], 1.0);  // huge finite rad/s: clipped, never Inf as a float
  EXPECT_DOUBLE_EQ(a[3], -1.0);
  EXPECT_DOUBLE_EQ(a[4], 0.0);  // the gripper component: its controller holds it
}
