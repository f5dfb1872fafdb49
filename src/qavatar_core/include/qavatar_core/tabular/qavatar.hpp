#pragma once

// Q-NPG, DQT and tabular QAvatar (the paper's Algorithm 1) on a finite target MDP, with the
// average sub-optimality bound of the paper's proposition computed from the same run.
//
// Iteration t: draw N on-policy samples with pi_t; fit Q_tar by LSPE on the first part; fit
// each source's mapping by minimising L_CD on the same part; estimate ||eps_td|| and each
// ||eps_cd,i|| on the held-out part (an in-sample LSPE fit has zero TD error by construction,
// so the errors that weigh the critics are measured on samples the fit did not see); set the
// weights; pi_{t+1} ∝ pi_t exp(eta f_t), f_t = w_0 Q_tar + sum_i w_i Q_src,i o m_i,
// eta = (1 - gamma) / sqrt(T), pi_1 uniform.
#include <cstdint>
#include <string>
#include <vector>

#include "qavatar_core/tabular/finite_mdp.hpp"
#include "qavatar_core/tabular/mapping.hpp"

namespace qavatar_core::tabular {

enum class Method {
  kQNpg,     // nu = Q_tar (alpha = 0)
  kDqt,      // nu = Q_src o m (alpha = 1; exactly one source)
  kQAvatar,  // nu = f, alpha from the two errors
};
enum class AlphaRule {
  kSmooth,  // alpha_i = (1/eps_cd,i) / (1/eps_td + sum_j 1/eps_cd,j); K = 1: eps_td/(eps_td+eps_cd)
  kIndicator,  // all weight on the critic with the smallest error
};

// Parses "qnpg" / "dqt" / "qavatar" and "smooth" / "indicator"; std::invalid_argument else.
Method parse_method(const std::string& name);
AlphaRule parse_alpha_rule(const std::string& name);
std::string to_string(Method method);

struct SourceCritic {
  QTable q;  // [S_src * A_src], frozen
  int num_states = 0;
  int num_actions = 0;
  std::vector<DomainMapping> candidates;  // searched by fit_mapping each iteration
  int sweeps = 0;                         // coordinate-descent sweeps after the candidates
};

struct RunConfig {
  Method method = Method::kQAvatar;
  AlphaRule alpha_rule = AlphaRule::kSmooth;
  int iterations = 100;             // T
  int samples_per_iteration = 400;  // N
  double holdout_fraction = 0.5;    // share of the N samples that only estimates the errors
  double reward_noise = 0.0;        // std of Gaussian noise on sampled rewards
  uint64_t seed = 0;
};

struct IterationRecord {
  double suboptimality = 0.0;             // E_{s~mu}[V* - V^{pi_t}], exact
  double target_weight = 1.0;             // 1 - sum_i alpha_i
  std::vector<double> alpha;              // [K]
  double td_error_estimate = 0.0;         // ||eps_td||_D (held-out samples)
  std::vector<double> cd_error_estimate;  // [K] ||eps_cd,i||_D
  double td_error = 0.0;                  // ||eps_td||_{d^{pi_t}}, exact on the model
  std::vector<double> cd_error;           // [K] ||eps_cd,i||_{d^{pi_t}}, exact
  double hybrid_error = 0.0;              // E_{d^{pi_t}} |f_t - Q^{pi_t}|, exact
  std::vector<double> cd_loss;            // [K] L_CD of the fitted mapping on the fit samples
};

// The proposition: average sub-optimality <= (a) + (b) <= (a) + (c), with
// (a) = (log|A| + 1) / (sqrt(T) (1 - gamma)), (b) = C0/T sum_t E_d|f_t - Q^{pi_t}|,
// (c) = C1/T sum_t (w_0 ||eps_td|| + sum_i alpha_i ||eps_cd,i||), C0 = 2C/(1-gamma),
// C1 = 2C/((1-gamma)^3 mu_min). C is coverage_constant (exact), mu_min = min mu(s, a).
struct SuboptimalityBound {
  double learning_term = 0.0;  // (a)
  double value_term = 0.0;     // (b)
  double bellman_term = 0.0;   // (c)
  double coverage = 0.0;       // C_{pi*}
  double mu_min = 0.0;
  double via_value() const { return learning_term + value_term; }
  double via_bellman() const { return learning_term + bellman_term; }
};

struct RunResult {
  std::vector<IterationRecord> iterations;  // [T]
  Policy final_policy;
  double average_suboptimality = 0.0;  // (1/T) sum_t suboptimality
  SuboptimalityBound bound;
};

// `sources` may be empty only for Q-NPG. Throws std::invalid_argument on a bad config.
RunResult run_npg(const FiniteMdp& target, const std::vector<SourceCritic>& sources,
                  const RunConfig& config);

}  // namespace qavatar_core::tabular
