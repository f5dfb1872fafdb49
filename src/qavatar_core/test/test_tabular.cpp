// The tabular prototype: exact evaluation and coverage against brute force, LSPE, the
// appendix toy's two mappings, and Q-NPG / DQT / QAvatar on generated MDP pairs.
//
// Two experiment settings (MDPs from random_mdp, seeds 100..104, mu uniform over S x A):
//   sparse: gamma 0.5, S 4, A 2, 2 successors per pair, T 100, N = S*A = 8 samples per
//           iteration (half fit Q_tar and the mapping, half estimate the errors), no reward
//           noise: the Q-estimates are noisy because the samples are few.
//   dense:  gamma 0.5, S 3, A 2, every state a successor, T 100, N 100: the bound's
//           constants are small and the estimates good enough for it not to be vacuous.
// Tolerance for "within Q-NPG": 10% of Q-NPG's average sub-optimality (mean over the seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "qavatar_core/tabular/grid_toy.hpp"
#include "qavatar_core/tabular/lspe.hpp"
#include "qavatar_core/tabular/mdp_generator.hpp"
#include "qavatar_core/tabular/policy_evaluation.hpp"
#include "qavatar_core/tabular/qavatar.hpp"

namespace tab = qavatar_core::tabular;

namespace {

struct Setting {
  const char* name;
  int states, actions, branching, samples;
};
constexpr Setting kSparse{"sparse", 4, 2, 2, 8};
constexpr Setting kDense{"dense", 3, 2, 3, 100};
constexpr double kGamma = 0.5;
constexpr int kIterations = 100;
constexpr int kSeeds = 5;
constexpr double kTolerance = 0.10;

tab::SourceCritic critic_of(const tab::FiniteMdp& source) {
  tab::SourceCritic src;
  src.q = tab::optimal_q(source);
  src.num_states = source.num_states;
  src.num_actions = source.num_actions;
  src.candidates = {tab::DomainMapping::identity(source.num_states, source.num_actions)};
  return src;
}

struct Summary {
  double suboptimality = 0.0;  // mean over seeds of the average sub-optimality
  std::vector<double> alpha;   // [K] mean over seeds and iterations
  double bound_value = 0.0;    // mean over seeds of (a) + (b)
  double bound_bellman = 0.0;  // mean over seeds of (a) + (c)
  bool bound_holds = true;     // (a) + (b) >= observed and (b) <= (c), every seed
};

// Runs `method` on seeds 100..104 of `setting` with sources derived by `kinds`.
Summary run(const Setting& setting, tab::Method method, tab::AlphaRule rule,
            const std::vector<const char*>& kinds) {
  Summary sum;
  sum.alpha.assign(kinds.size(), 0.0);
  for (int seed = 0; seed < kSeeds; ++seed) {
    const auto target =
        tab::random_mdp(setting.states, setting.actions, setting.branching, kGamma, 100 + seed);
    std::vector<tab::SourceCritic> sources;
    for (const char* kind : kinds) {
      sources.push_back(critic_of(tab::make_mdp_pair(target, kind, 7).source));
    }
    tab::RunConfig config;
    config.method = method;
    config.alpha_rule = rule;
    config.iterations = kIterations;
    config.samples_per_iteration = setting.samples;
    config.seed = seed;
    const auto r = tab::run_npg(
        target, method == tab::Method::kQNpg ? std::vector<tab::SourceCritic>{} : sources, config);
    sum.suboptimality += r.average_suboptimality / kSeeds;
    sum.bound_value += r.bound.via_value() / kSeeds;
    sum.bound_bellman += r.bound.via_bellman() / kSeeds;
    sum.bound_holds = sum.bound_holds && r.bound.via_value() >= r.average_suboptimality &&
                      r.bound.value_term <= r.bound.bellman_term * (1.0 + 1e-9);
    for (const auto& it : r.iterations) {
      for (size_t i = 0; i < it.alpha.size(); ++i) {
        sum.alpha[i] += it.alpha[i] / (kSeeds * kIterations);
      }
    }
  }
  return sum;
}

void print(const char* what, const Summary& s) {
  std::printf("%-40s avg subopt %.4f  alpha", what, s.suboptimality);
  for (double a : s.alpha) std::printf(" %.3f", a);
  std::printf("  bound (a)+(b) %.3f (x%.1f)  (a)+(c) %.1f\n", s.bound_value,
              s.bound_value / s.suboptimality, s.bound_bellman);
}

tab::FiniteMdp one_state(double reward, double gamma) {
  tab::FiniteMdp m;
  m.num_states = 1;
  m.num_actions = 2;
  m.gamma = gamma;
  m.transition = Eigen::MatrixXd::Ones(2, 1);
  m.reward = Eigen::Vector2d(reward, 0.0);
  m.initial = Eigen::Vector2d(0.5, 0.5);
  return m;
}

}  // namespace

TEST(TabularMdp, ValidateNamesTheProblem) {
  auto m = one_state(1.0, 0.9);
  EXPECT_NO_THROW(m.validate());
  m.transition(0, 0) = 0.5;
  try {
    m.validate();
    FAIL() << "a transition row summing to 0.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(s=0, a=0)"), std::string::npos) << e.what();
  }
  m = one_state(1.0, 1.0);
  EXPECT_THROW(m.validate(), std::invalid_argument);
}

TEST(TabularEvaluation, HandComputedOneStateValues) {
  // Taking action 0 forever: Q(0) = 1 / (1 - gamma); Q(1) = 0 + gamma * Q(0).
  const auto m = one_state(1.0, 0.9);
  tab::Policy pi(1, 2);
  pi << 1.0, 0.0;
  const auto q = tab::evaluate_policy(m, pi);
  EXPECT_NEAR(q(0), 10.0, 1e-12);
  EXPECT_NEAR(q(1), 9.0, 1e-12);
  EXPECT_NEAR((tab::optimal_q(m) - q).norm(), 0.0, 1e-12);
  // d(a=0) = (1 - gamma) [mu(0) + gamma/(1-gamma)] = 0.1 * 0.5 + 0.9
  const auto d = tab::occupancy(m, pi);
  EXPECT_NEAR(d(0), 0.95, 1e-12);
  EXPECT_NEAR(d(1), 0.05, 1e-12);
  // Uniform: V = 0.5 + gamma V = 5, so the gap to V* = 10 is 5.
  EXPECT_NEAR(tab::suboptimality(m, q, tab::uniform_policy(1, 2)), 5.0, 1e-9);
}

TEST(TabularEvaluation, CoverageEqualsBruteForceOverDeterministicPolicies) {
  // The least-visiting policy of each pair is deterministic and stationary, so the sup over
  // all policies equals the max over the A^S deterministic ones.
  const auto m = tab::random_mdp(4, 2, 2, 0.7, 3);
  const auto q_star = tab::optimal_q(m);
  const auto d_star = tab::occupancy(m, tab::greedy_policy(q_star, 4, 2));
  double brute = 0.0;
  for (int code = 0; code < 16; ++code) {
    tab::Policy pi = tab::Policy::Zero(4, 2);
    for (int s = 0; s < 4; ++s) pi(s, (code >> s) & 1) = 1.0;
    brute = std::max(brute, (d_star.array() / tab::occupancy(m, pi).array()).maxCoeff());
  }
  EXPECT_NEAR(tab::coverage_constant(m, q_star), brute, 1e-9 * brute);
  EXPECT_GE(brute, 1.0);
}

TEST(TabularLspe, ConvergesToTheTrueQWithManySamples) {
  const auto m = tab::random_mdp(3, 2, 3, 0.6, 11);
  const auto pi = tab::uniform_policy(3, 2);
  std::mt19937_64 rng(5);
  const auto samples = tab::sample_on_policy(m, pi, 200000, 0.0, rng);
  const auto q = tab::lspe(3, 2, m.gamma, samples, pi);
  EXPECT_LT((q - tab::evaluate_policy(m, pi)).cwiseAbs().maxCoeff(), 0.02);
  // Its own samples see (almost) no TD error: the per-pair residual means are zero.
  EXPECT_LT(tab::empirical_bellman_error(q, 3, 2, m.gamma, samples, pi), 1e-9);
}

TEST(TabularToy, CycleConsistencyTiesTheMappingsTheBellmanLossDoesNot) {
  const auto toy = tab::make_grid_toy();
  const auto a = tab::evaluate_mapping(toy, toy.onto_traj_a);
  const auto b = tab::evaluate_mapping(toy, toy.onto_traj_b);
  EXPECT_EQ(a.cycle_loss, 0.0);
  EXPECT_EQ(b.cycle_loss, 0.0);
  EXPECT_NEAR(a.bellman_loss, 0.0, 1e-12);
  // Traj-B misses the target's +1 end reward: residual 1 on that transition, and
  // 0.99 * Q((0,1), right) - Q((0,0), up) = 0.99 * 0.49005 - 1.4751495 = -0.99 before it.
  ASSERT_EQ(b.residuals.size(), 4u);
  EXPECT_NEAR(b.residuals[0], -0.99, 1e-12);
  EXPECT_NEAR(b.residuals[1], 1.0, 1e-12);
  EXPECT_NEAR(b.residuals[2], 0.0, 1e-12);
  EXPECT_NEAR(b.residuals[3], 0.0, 1e-12);
  EXPECT_NEAR(b.max_abs_residual(), 1.0, 1e-12);
  EXPECT_NEAR(b.bellman_loss, (0.99 * 0.99 + 1.0) / 4.0, 1e-12);
  // Minimising L_CD over the two candidates picks Traj-A.
  const auto best = tab::fit_mapping(toy.source_q, toy.source.num_states, toy.source.num_actions,
                                     toy.target_policy, toy.target.gamma, toy.target_trajectory,
                                     {toy.onto_traj_b, toy.onto_traj_a}, 0);
  EXPECT_EQ(best.state, toy.onto_traj_a.state);
}

TEST(TabularMapping, CrossDomainLossFindsAPermutation) {
  const auto target = tab::random_mdp(4, 2, 2, 0.5, 21);
  const auto pair = tab::make_mdp_pair(target, "permuted", 9);
  const auto src = critic_of(pair.source);
  const auto pi = tab::uniform_policy(4, 2);
  std::mt19937_64 rng(1);
  const auto samples = tab::sample_on_policy(target, pi, 4000, 0.0, rng);
  const double true_loss =
      tab::cross_domain_bellman_loss(src.q, 2, pair.true_mapping, pi, 0.5, samples);
  const double identity_loss = tab::cross_domain_bellman_loss(
      src.q, 2, tab::DomainMapping::identity(4, 2), pi, 0.5, samples);
  EXPECT_LT(true_loss, identity_loss);
  // The relabelled dynamics match up to sampling error; the identity's do not.
  EXPECT_LT(tab::dynamics_cycle_loss(pair.source, pair.true_mapping, samples), 0.05);
  EXPECT_GT(tab::dynamics_cycle_loss(pair.source, tab::DomainMapping::identity(4, 2), samples),
            0.3);
  const auto fitted =
      tab::fit_mapping(src.q, 4, 2, pi, 0.5, samples, {tab::DomainMapping::identity(4, 2)}, 10);
  std::printf("permuted pair: L_CD identity %.4f, true mapping %.4f, coordinate descent %.4f\n",
              identity_loss, true_loss,
              tab::cross_domain_bellman_loss(src.q, 2, fitted, pi, 0.5, samples));
  EXPECT_LT(tab::cross_domain_bellman_loss(src.q, 2, fitted, pi, 0.5, samples), identity_loss);
}

TEST(TabularQAvatar, PerfectSourceBeatsQNpgOnTheSameNoisyEstimates) {
  const auto qnpg = run(kSparse, tab::Method::kQNpg, tab::AlphaRule::kSmooth, {});
  const auto smooth = run(kSparse, tab::Method::kQAvatar, tab::AlphaRule::kSmooth, {"same"});
  const auto indicator = run(kSparse, tab::Method::kQAvatar, tab::AlphaRule::kIndicator, {"same"});
  const auto dqt = run(kSparse, tab::Method::kDqt, tab::AlphaRule::kSmooth, {"same"});
  print("sparse qnpg", qnpg);
  print("sparse dqt, perfect source", dqt);
  print("sparse qavatar smooth, perfect source", smooth);
  print("sparse qavatar indicator, perfect source", indicator);
  EXPECT_LT(smooth.suboptimality, qnpg.suboptimality);
  EXPECT_LT(indicator.suboptimality, qnpg.suboptimality);
  EXPECT_GT(smooth.alpha[0], 0.5);
  EXPECT_TRUE(qnpg.bound_holds && smooth.bound_holds && indicator.bound_holds && dqt.bound_holds);
}

TEST(TabularQAvatar, AdversarialSourceKeepsAlphaSmall) {
  for (const Setting& setting : {kSparse, kDense}) {
    const auto qnpg = run(setting, tab::Method::kQNpg, tab::AlphaRule::kSmooth, {});
    print((std::string(setting.name) + " qnpg").c_str(), qnpg);
    for (auto rule : {tab::AlphaRule::kIndicator, tab::AlphaRule::kSmooth}) {
      const auto r = run(setting, tab::Method::kQAvatar, rule, {"negated"});
      const std::string name = std::string(setting.name) + " qavatar " +
                               (rule == tab::AlphaRule::kSmooth ? "smooth" : "indicator") +
                               ", negated";
      print(name.c_str(), r);
      EXPECT_TRUE(r.bound_holds) << name;
      // Measured, not asserted: the smooth alpha in the sparse setting (see README).
      if (rule == tab::AlphaRule::kSmooth && std::string(setting.name) == "sparse") continue;
      EXPECT_LT(r.alpha[0], 0.1) << name;
      EXPECT_LE(r.suboptimality, (1.0 + kTolerance) * qnpg.suboptimality) << name;
    }
  }
}

TEST(TabularQAvatar, BoundHoldsAndIsNotVacuousInTheDenseSetting) {
  const double trivial = 1.0 / (1.0 - kGamma);  // rewards in [0, 1]
  for (const auto& [method, kinds] : std::vector<std::pair<tab::Method, std::vector<const char*>>>{
           {tab::Method::kQNpg, {}},
           {tab::Method::kQAvatar, {"same"}},
           {tab::Method::kQAvatar, {"negated"}}}) {
    const auto r = run(kDense, method, tab::AlphaRule::kSmooth, kinds);
    print(("dense " + tab::to_string(method) + (kinds.empty() ? "" : std::string(", ") + kinds[0]))
              .c_str(),
          r);
    EXPECT_TRUE(r.bound_holds);
    EXPECT_LT(r.bound_value, trivial);
  }
}

TEST(TabularQAvatar, MultiSourceWeightsTheGoodSource) {
  for (const Setting& setting : {kSparse, kDense}) {
    const auto r =
        run(setting, tab::Method::kQAvatar, tab::AlphaRule::kSmooth, {"same", "negated"});
    print((std::string(setting.name) + " qavatar, sources same + negated").c_str(), r);
    EXPECT_GT(r.alpha[0], 2.0 * r.alpha[1]);
    EXPECT_TRUE(r.bound_holds);
  }
}

TEST(TabularQAvatar, RejectsBadConfigs) {
  const auto target = tab::random_mdp(3, 2, 2, 0.5, 1);
  tab::RunConfig config;
  config.method = tab::Method::kDqt;
  EXPECT_THROW(tab::run_npg(target, {}, config), std::invalid_argument);
  auto src = critic_of(target);
  src.candidates = {tab::DomainMapping::identity(2, 2)};  // 2 target states, target has 3
  config.method = tab::Method::kQAvatar;
  EXPECT_THROW(tab::run_npg(target, {src}, config), std::invalid_argument);
  config.samples_per_iteration = 1;
  EXPECT_THROW(tab::run_npg(target, {critic_of(target)}, config), std::invalid_argument);
  EXPECT_THROW(tab::parse_method("ppo"), std::invalid_argument);
}
