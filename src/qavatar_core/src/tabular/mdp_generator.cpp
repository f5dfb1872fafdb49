#include "qavatar_core/tabular/mdp_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "uniform.hpp"

namespace qavatar_core::tabular {

namespace {
using detail::uniform01;

// Fisher-Yates with the raw generator, so the permutation does not depend on the library.
std::vector<int> permutation(int n, std::mt19937_64& rng) {
  std::vector<int> p(n);
  std::iota(p.begin(), p.end(), 0);
  for (int i = n - 1; i > 0; --i) {
    std::swap(p[i], p[static_cast<int>(uniform01(rng) * (i + 1))]);
  }
  return p;
}
}  // namespace

FiniteMdp random_mdp(int num_states, int num_actions, int branching, double gamma, uint64_t seed) {
  if (num_states < 1 || num_actions < 1 || branching < 1 || branching > num_states) {
    throw std::invalid_argument("random_mdp: need S >= 1, A >= 1 and 1 <= branching <= S, got S=" +
                                std::to_string(num_states) + " A=" + std::to_string(num_actions) +
                                " branching=" + std::to_string(branching));
  }
  std::mt19937_64 rng(seed);
  FiniteMdp mdp;
  mdp.num_states = num_states;
  mdp.num_actions = num_actions;
  mdp.gamma = gamma;
  const int n = mdp.size();
  mdp.transition = Eigen::MatrixXd::Zero(n, num_states);
  mdp.reward.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto next = permutation(num_states, rng);
    double total = 0.0;
    for (int j = 0; j < branching; ++j) {
      const double w = -std::log(1.0 - uniform01(rng));  // Exp(1): a flat Dirichlet when normalised
      mdp.transition(i, next[j]) = w;
      total += w;
    }
    mdp.transition.row(i) /= total;
    mdp.reward(i) = uniform01(rng);
  }
  mdp.initial = Eigen::VectorXd::Constant(n, 1.0 / n);
  mdp.validate();
  return mdp;
}

MdpPair make_mdp_pair(const FiniteMdp& target, const std::string& kind, uint64_t seed) {
  MdpPair pair;
  pair.target = target;
  pair.source = target;
  const int S = target.num_states;
  const int A = target.num_actions;
  pair.true_mapping = DomainMapping::identity(S, A);
  if (kind == "same") return pair;
  if (kind == "negated") {
    pair.source.reward = -target.reward;
    return pair;
  }
  if (kind == "unrelated") {
    // Same sizes and the same number of successors per pair as the target.
    const int branching =
        static_cast<int>((target.transition.array() > 0.0).rowwise().count().maxCoeff());
    pair.source = random_mdp(S, A, branching, target.gamma, seed);
    return pair;
  }
  if (kind == "permuted") {
    std::mt19937_64 rng(seed);
    const auto sigma = permutation(S, rng);  // target state s is source state sigma[s]
    const auto tau = permutation(A, rng);    // target action a is source action tau[a]
    for (int s = 0; s < S; ++s) {
      for (int a = 0; a < A; ++a) {
        const int from = target.index(s, a);
        const int to = pair.source.index(sigma[s], tau[a]);
        pair.source.reward(to) = target.reward(from);
        pair.source.initial(to) = target.initial(from);
        for (int s2 = 0; s2 < S; ++s2) {
          pair.source.transition(to, sigma[s2]) = target.transition(from, s2);
        }
        pair.true_mapping.state[s] = sigma[s];
        pair.true_mapping.action[from] = tau[a];
      }
    }
    return pair;
  }
  throw std::invalid_argument("unknown MDP pair kind '" + kind +
                              "' (known: same, negated, permuted, unrelated)");
}

}  // namespace qavatar_core::tabular
