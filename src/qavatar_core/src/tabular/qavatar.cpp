#include "qavatar_core/tabular/qavatar.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "qavatar_core/tabular/policy_evaluation.hpp"

namespace qavatar_core::tabular {

namespace {
// The deep implementation's per-sample clamp, so that a perfect critic does not divide by 0.
constexpr double kMinError = 1e-8;

// Weights [w_0 (target critic), w_1..w_K (sources)] from the estimated errors.
std::vector<double> critic_weights(Method method, AlphaRule rule, double td_error,
                                   const std::vector<double>& cd_errors) {
  const size_t k = cd_errors.size();
  std::vector<double> w(k + 1, 0.0);
  if (method == Method::kQNpg) {
    w[0] = 1.0;
    return w;
  }
  if (method == Method::kDqt) {
    w[1] = 1.0;
    return w;
  }
  std::vector<double> errors = {td_error};
  errors.insert(errors.end(), cd_errors.begin(), cd_errors.end());
  if (rule == AlphaRule::kIndicator) {
    // Ties go to the target critic: a source must be strictly better to be trusted.
    w[std::min_element(errors.begin(), errors.end()) - errors.begin()] = 1.0;
    return w;
  }
  double total = 0.0;
  for (double e : errors) total += 1.0 / std::max(e, kMinError);
  for (size_t i = 0; i <= k; ++i) w[i] = (1.0 / std::max(errors[i], kMinError)) / total;
  return w;
}

void check_config(const FiniteMdp& target, const std::vector<SourceCritic>& sources,
                  const RunConfig& config) {
  target.validate();
  if (config.iterations < 1) throw std::invalid_argument("tabular run: iterations must be >= 1");
  if (!(config.holdout_fraction > 0.0 && config.holdout_fraction < 1.0)) {
    throw std::invalid_argument("tabular run: holdout_fraction must be in (0, 1)");
  }
  const int holdout =
      static_cast<int>(std::lround(config.holdout_fraction * config.samples_per_iteration));
  if (holdout < 1 || holdout >= config.samples_per_iteration) {
    throw std::invalid_argument(
        "tabular run: samples_per_iteration too small to hold samples out for the errors");
  }
  if (config.method != Method::kQNpg && sources.empty()) {
    throw std::invalid_argument("tabular run: " + to_string(config.method) +
                                " needs a source critic");
  }
  if (config.method == Method::kDqt && sources.size() != 1) {
    throw std::invalid_argument("tabular run: dqt takes exactly one source critic");
  }
  for (const auto& src : sources) {
    if (src.q.size() != src.num_states * src.num_actions) {
      throw std::invalid_argument("tabular run: a source critic's table is not S_src * A_src");
    }
    if (src.candidates.empty()) {
      throw std::invalid_argument("tabular run: a source critic has no candidate mapping");
    }
    for (const auto& m : src.candidates) {
      m.validate(target.num_states, target.num_actions, src.num_states, src.num_actions);
    }
  }
}
}  // namespace

Method parse_method(const std::string& name) {
  if (name == "qnpg") return Method::kQNpg;
  if (name == "dqt") return Method::kDqt;
  if (name == "qavatar") return Method::kQAvatar;
  throw std::invalid_argument("unknown method '" + name + "' (known: qnpg, dqt, qavatar)");
}

AlphaRule parse_alpha_rule(const std::string& name) {
  if (name == "smooth") return AlphaRule::kSmooth;
  if (name == "indicator") return AlphaRule::kIndicator;
  throw std::invalid_argument("unknown alpha rule '" + name + "' (known: smooth, indicator)");
}

std::string to_string(Method method) {
  switch (method) {
    case Method::kQNpg:
      return "qnpg";
    case Method::kDqt:
      return "dqt";
    case Method::kQAvatar:
      return "qavatar";
  }
  return "?";
}

namespace {

// One iteration's critics: the target's LSPE fit, each source composed through the mapping fitted
// on the samples, and the weights of the hybrid critic f.
struct Critics {
  QTable q_tar;
  std::vector<QTable> nu;
  std::vector<double> w;  // w[0]: the target's, w[1 + i]: source i's (alpha_i)
  QTable f;
};

// Fits the critics on `fit`, estimates their Bellman errors on `held` into `rec`, and weighs them.
Critics fit_critics(const FiniteMdp& target, const std::vector<SourceCritic>& sources, size_t k,
                    const RunConfig& config, const Policy& pi, const std::vector<Sample>& fit,
                    const std::vector<Sample>& held, IterationRecord& rec) {
  const int S = target.num_states, A = target.num_actions;
  const double gamma = target.gamma;
  Critics c;
  c.q_tar = lspe(S, A, gamma, fit, pi);
  c.nu.resize(k);
  for (size_t i = 0; i < k; ++i) {
    const auto& src = sources[i];
    const DomainMapping m = fit_mapping(src.q, src.num_states, src.num_actions, pi, gamma, fit,
                                        src.candidates, src.sweeps);
    c.nu[i] = compose(src.q, src.num_actions, m, S, A);
    rec.cd_loss.push_back(cross_domain_bellman_loss(src.q, src.num_actions, m, pi, gamma, fit));
    rec.cd_error_estimate.push_back(empirical_bellman_error(c.nu[i], S, A, gamma, held, pi));
  }
  rec.td_error_estimate = empirical_bellman_error(c.q_tar, S, A, gamma, held, pi);
  c.w = critic_weights(config.method, config.alpha_rule, rec.td_error_estimate,
                       rec.cd_error_estimate);
  rec.target_weight = c.w[0];
  rec.alpha.assign(c.w.begin() + 1, c.w.end());
  c.f = c.w[0] * c.q_tar;
  for (size_t i = 0; i < k; ++i) c.f += c.w[i + 1] * c.nu[i];
  return c;
}

// The bound's ingredients, exact on the model under d^{pi_t}, into `rec`; the weighted Bellman
// error of the critics.
double exact_errors(const FiniteMdp& target, const Policy& pi, const Critics& c,
                    IterationRecord& rec) {
  const Eigen::VectorXd d = occupancy(target, pi);
  const QTable q_pi = evaluate_policy(target, pi);
  rec.hybrid_error = d.dot((c.f - q_pi).cwiseAbs());
  rec.td_error = model_bellman_error(target, c.q_tar, pi, d);
  double weighted = c.w[0] * rec.td_error;
  for (size_t i = 0; i < c.nu.size(); ++i) {
    rec.cd_error.push_back(model_bellman_error(target, c.nu[i], pi, d));
    weighted += c.w[i + 1] * rec.cd_error[i];
  }
  return weighted;
}

// pi_{t+1} ∝ pi_t exp(eta f_t), accumulated in the logits of the unnormalised policy.
void npg_update(const QTable& f, double eta, int A, Eigen::MatrixXd& logits, Policy& pi) {
  for (int s = 0; s < logits.rows(); ++s) {
    for (int a = 0; a < A; ++a) logits(s, a) += eta * f(s * A + a);
    const double top = logits.row(s).maxCoeff();
    pi.row(s) = (logits.row(s).array() - top).exp();
    pi.row(s) /= pi.row(s).sum();
  }
}

void bound_terms(const FiniteMdp& target, const QTable& q_star, double hybrid_sum,
                 double bellman_sum, int T, RunResult& result) {
  const double gamma = target.gamma;
  auto& b = result.bound;
  b.coverage = coverage_constant(target, q_star);
  b.mu_min = target.initial.minCoeff();
  const double c0 = 2.0 * b.coverage / (1.0 - gamma);
  const double c1 = 2.0 * b.coverage / (std::pow(1.0 - gamma, 3) * b.mu_min);
  b.learning_term =
      (std::log(static_cast<double>(target.num_actions)) + 1.0) / (std::sqrt(T) * (1.0 - gamma));
  b.value_term = c0 * hybrid_sum / T;
  b.bellman_term = c1 * bellman_sum / T;
}

}  // namespace

RunResult run_npg(const FiniteMdp& target, const std::vector<SourceCritic>& sources,
                  const RunConfig& config) {
  check_config(target, sources, config);
  const int S = target.num_states;
  const int A = target.num_actions;
  const double gamma = target.gamma;
  const int T = config.iterations;
  const double eta = (1.0 - gamma) / std::sqrt(static_cast<double>(T));
  const int holdout =
      static_cast<int>(std::lround(config.holdout_fraction * config.samples_per_iteration));
  const QTable q_star = optimal_q(target);
  // Only Q-NPG ignores the sources; it still draws the same samples from the same stream.
  const size_t k = config.method == Method::kQNpg ? 0 : sources.size();

  std::mt19937_64 rng(config.seed);
  RunResult result;
  Policy pi = uniform_policy(S, A);
  Eigen::MatrixXd logits = Eigen::MatrixXd::Zero(S, A);
  double hybrid_sum = 0.0, bellman_sum = 0.0;
  for (int t = 0; t < T; ++t) {
    IterationRecord rec;
    rec.suboptimality = suboptimality(target, q_star, pi);
    const auto samples =
        sample_on_policy(target, pi, config.samples_per_iteration, config.reward_noise, rng);
    const std::vector<Sample> fit(samples.begin(), samples.end() - holdout);
    const std::vector<Sample> held(samples.end() - holdout, samples.end());
    const Critics c = fit_critics(target, sources, k, config, pi, fit, held, rec);
    bellman_sum += exact_errors(target, pi, c, rec);
    hybrid_sum += rec.hybrid_error;
    result.average_suboptimality += rec.suboptimality / T;
    result.iterations.push_back(std::move(rec));
    npg_update(c.f, eta, A, logits, pi);
  }
  result.final_policy = pi;
  bound_terms(target, q_star, hybrid_sum, bellman_sum, T, result);
  return result;
}

}  // namespace qavatar_core::tabular
