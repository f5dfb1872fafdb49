#include "qavatar_core/tabular/mapping.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace qavatar_core::tabular {

DomainMapping DomainMapping::identity(int num_states, int num_actions) {
  DomainMapping m;
  m.state.resize(num_states);
  m.action.resize(static_cast<size_t>(num_states) * num_actions);
  for (int s = 0; s < num_states; ++s) {
    m.state[s] = s;
    for (int a = 0; a < num_actions; ++a) m.action[s * num_actions + a] = a;
  }
  return m;
}

void DomainMapping::validate(int target_states, int target_actions, int source_states,
                             int source_actions) const {
  if (static_cast<int>(state.size()) != target_states ||
      static_cast<int>(action.size()) != target_states * target_actions) {
    throw std::invalid_argument("mapping: expected " + std::to_string(target_states) +
                                " state and " + std::to_string(target_states * target_actions) +
                                " action entries, found " + std::to_string(state.size()) + " and " +
                                std::to_string(action.size()));
  }
  for (int x : state) {
    if (x < 0 || x >= source_states) {
      throw std::invalid_argument("mapping: source state " + std::to_string(x) + " outside [0, " +
                                  std::to_string(source_states) + ")");
    }
  }
  for (int x : action) {
    if (x < 0 || x >= source_actions) {
      throw std::invalid_argument("mapping: source action " + std::to_string(x) + " outside [0, " +
                                  std::to_string(source_actions) + ")");
    }
  }
}

QTable compose(const QTable& q_src, int source_actions, const DomainMapping& m, int target_states,
               int target_actions) {
  QTable nu(target_states * target_actions);
  for (int s = 0; s < target_states; ++s) {
    for (int a = 0; a < target_actions; ++a) {
      const int i = s * target_actions + a;
      nu(i) = q_src(m.state[s] * source_actions + m.action[i]);
    }
  }
  return nu;
}

std::vector<double> cross_domain_residuals(const QTable& q_src, int source_actions,
                                           const DomainMapping& m, const Policy& pi, double gamma,
                                           const std::vector<Sample>& samples) {
  const int num_states = static_cast<int>(pi.rows());
  const int num_actions = static_cast<int>(pi.cols());
  const QTable nu = compose(q_src, source_actions, m, num_states, num_actions);
  const Eigen::VectorXd v = expected_value(nu, pi);
  std::vector<double> residuals;
  residuals.reserve(samples.size());
  for (const auto& x : samples) {
    residuals.push_back(x.reward + gamma * v(x.next_state) - nu(x.state * num_actions + x.action));
  }
  return residuals;
}

double cross_domain_bellman_loss(const QTable& q_src, int source_actions, const DomainMapping& m,
                                 const Policy& pi, double gamma,
                                 const std::vector<Sample>& samples) {
  if (samples.empty()) throw std::invalid_argument("cross-domain Bellman loss: no samples");
  double sum = 0.0;
  for (double r : cross_domain_residuals(q_src, source_actions, m, pi, gamma, samples)) {
    sum += r * r;
  }
  return sum / static_cast<double>(samples.size());
}

double dynamics_cycle_loss(const FiniteMdp& source, const DomainMapping& m,
                           const std::vector<Sample>& samples) {
  if (samples.empty()) throw std::invalid_argument("dynamics cycle loss: no samples");
  const int target_states = static_cast<int>(m.state.size());
  const int target_actions = static_cast<int>(m.action.size()) / std::max(1, target_states);
  // Per target pair: the empirical next-state distribution pushed through phi, [S_src].
  std::vector<Eigen::VectorXd> pushed(m.action.size());
  std::vector<int> count(m.action.size(), 0);
  for (const auto& x : samples) {
    const int i = x.state * target_actions + x.action;
    if (count[i]++ == 0) pushed[i] = Eigen::VectorXd::Zero(source.num_states);
    pushed[i](m.state[x.next_state]) += 1.0;
  }
  double sum = 0.0;
  for (size_t i = 0; i < pushed.size(); ++i) {
    if (count[i] == 0) continue;
    const int s = static_cast<int>(i) / target_actions;
    const Eigen::VectorXd p_src =
        source.transition.row(source.index(m.state[s], m.action[i])).transpose();
    sum += count[i] * 0.5 * (pushed[i] / count[i] - p_src).cwiseAbs().sum();
  }
  return sum / static_cast<double>(samples.size());
}

DomainMapping fit_mapping(const QTable& q_src, int source_states, int source_actions,
                          const Policy& pi, double gamma, const std::vector<Sample>& samples,
                          const std::vector<DomainMapping>& candidates, int sweeps) {
  if (candidates.empty()) throw std::invalid_argument("fit_mapping: no candidate mapping");
  auto loss = [&](const DomainMapping& m) {
    return cross_domain_bellman_loss(q_src, source_actions, m, pi, gamma, samples);
  };
  DomainMapping best = candidates.front();
  double best_loss = loss(best);
  for (size_t i = 1; i < candidates.size(); ++i) {
    const double l = loss(candidates[i]);
    if (l < best_loss) {
      best_loss = l;
      best = candidates[i];
    }
  }
  // Coordinate descent: one entry at a time, strict improvements only (so it terminates).
  auto improve = [&](int& entry, int choices) {
    bool changed = false;
    const int kept = entry;
    int best_choice = kept;
    for (int c = 0; c < choices; ++c) {
      if (c == kept) continue;
      entry = c;
      const double l = loss(best);
      if (l < best_loss - 1e-12) {
        best_loss = l;
        best_choice = c;
        changed = true;
      }
    }
    entry = best_choice;
    return changed;
  };
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    bool changed = false;
    for (auto& entry : best.state) changed = improve(entry, source_states) || changed;
    for (auto& entry : best.action) changed = improve(entry, source_actions) || changed;
    if (!changed) break;
  }
  return best;
}

}  // namespace qavatar_core::tabular
