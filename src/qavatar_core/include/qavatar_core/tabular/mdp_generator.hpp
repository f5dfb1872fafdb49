#pragma once

// Seeded random finite MDPs and source/target pairs for experiments and tests.
//
// random_mdp: every (s, a) moves to `branching` distinct next states drawn uniformly, with
// weights from a flat Dirichlet (normalised Exp(1) draws); r(s, a) ~ U[0, 1]; mu uniform over
// S x A. A pair's source MDP is derived from the target:
//   same      the target itself (the true mapping is the identity)
//   negated   the target with r -> -r (an adversarial source: Q_src = -Q of the cost problem)
//   permuted  the target with states and actions relabelled by random permutations (the
//             true mapping is the relabelling; the identity is wrong)
//   unrelated an independent random MDP of the same sizes
#include <cstdint>
#include <string>

#include "qavatar_core/tabular/finite_mdp.hpp"
#include "qavatar_core/tabular/mapping.hpp"

namespace qavatar_core::tabular {

FiniteMdp random_mdp(int num_states, int num_actions, int branching, double gamma, uint64_t seed);

struct MdpPair {
  FiniteMdp target;
  FiniteMdp source;
  DomainMapping true_mapping;  // target -> source where one exists, else the identity
};

// kind: "same", "negated", "permuted" or "unrelated"; std::invalid_argument otherwise.
MdpPair make_mdp_pair(const FiniteMdp& target, const std::string& kind, uint64_t seed);

}  // namespace qavatar_core::tabular
