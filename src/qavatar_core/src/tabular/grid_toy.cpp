#include "qavatar_core/tabular/grid_toy.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "qavatar_core/tabular/policy_evaluation.hpp"

namespace qavatar_core::tabular {

namespace {
using Cell = std::pair<int, int>;  // (x, y); "up" is y + 1, "right" is x + 1
constexpr int kUp = 0;
constexpr int kRight = 1;
constexpr double kGamma = 0.99;
const Cell kStart{0, 0};
const Cell kEnd{0, 2};       // +1 on arrival
const Cell kTreasure{2, 2};  // +0.5 on the first arrival; no move leaves it

struct Grid {
  std::vector<Cell> cells;  // [S] the free cells, state i is cells[i]
  int state(const Cell& c) const {
    const auto it = std::find(cells.begin(), cells.end(), c);
    return it == cells.end() ? -1 : static_cast<int>(it - cells.begin());
  }
};

FiniteMdp grid_mdp(const Grid& grid) {
  FiniteMdp mdp;
  mdp.num_states = static_cast<int>(grid.cells.size());
  mdp.num_actions = 2;
  mdp.gamma = kGamma;
  mdp.transition = Eigen::MatrixXd::Zero(mdp.size(), mdp.num_states);
  mdp.reward = Eigen::VectorXd::Zero(mdp.size());
  mdp.initial = Eigen::VectorXd::Zero(mdp.size());
  for (int s = 0; s < mdp.num_states; ++s) {
    const Cell c = grid.cells[s];
    for (int a : {kUp, kRight}) {
      const Cell moved = a == kUp ? Cell{c.first, c.second + 1} : Cell{c.first + 1, c.second};
      const int next = grid.state(moved);  // -1: wall or obstacle, the agent stays
      const int i = mdp.index(s, a);
      mdp.transition(i, next < 0 ? s : next) = 1.0;
      if (next >= 0 && moved == kEnd) mdp.reward(i) = 1.0;
      if (next >= 0 && moved == kTreasure) mdp.reward(i) = 0.5;
    }
  }
  const int start = grid.state(kStart);
  mdp.initial(mdp.index(start, kUp)) = 0.5;
  mdp.initial(mdp.index(start, kRight)) = 0.5;
  mdp.validate();
  return mdp;
}

std::string binary_label(const Cell& c) {
  static const char* kBits[] = {"0,0", "0,1", "1,1"};  // 0 -> 00, 1 -> 01, 2 -> 11
  return std::string("(") + kBits[c.first] + "," + kBits[c.second] + ")";
}

std::string decimal_label(const Cell& c) {
  return "(" + std::to_string(c.first) + "," + std::to_string(c.second) + ")";
}

// Maps the target's path cells onto the source path `onto`, step by step: phi(path[t]) =
// onto[t], and psi(path[t], a_t) = the source move from onto[t] to onto[t+1]. Off the path
// both are the identity on cells (every target cell is also a free source cell).
DomainMapping path_mapping(const Grid& target, const Grid& source, const std::vector<Cell>& path,
                           const std::vector<int>& path_actions, const std::vector<Cell>& onto) {
  DomainMapping m;
  for (const Cell& c : target.cells) {
    m.state.push_back(source.state(c));
    m.action.push_back(kUp);
    m.action.push_back(kRight);
  }
  for (size_t t = 0; t < path.size(); ++t) {
    const int s = target.state(path[t]);
    m.state[s] = source.state(onto[t]);
    if (t + 1 < path.size()) {
      const int src_move = onto[t + 1].second > onto[t].second ? kUp : kRight;
      m.action[s * 2 + path_actions[t]] = src_move;
    }
  }
  return m;
}
}  // namespace

GridToy make_grid_toy() {
  const Grid source{{{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};
  const Grid target{{{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}}};
  const std::vector<Cell> traj_a = {{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}};
  const std::vector<Cell> traj_b = {{0, 0}, {0, 1}, {1, 1}, {1, 2}, {2, 2}};
  const std::vector<int> target_moves = {kUp, kUp, kRight, kRight};  // the target's optimal path

  GridToy toy;
  toy.source = grid_mdp(source);
  toy.target = grid_mdp(target);
  for (const Cell& c : source.cells) toy.source_labels.push_back(decimal_label(c));
  for (const Cell& c : target.cells) toy.target_labels.push_back(binary_label(c));
  toy.source_q = optimal_q(toy.source);
  toy.target_policy =
      greedy_policy(optimal_q(toy.target), toy.target.num_states, toy.target.num_actions);
  for (size_t t = 0; t + 1 < traj_a.size(); ++t) {
    Sample x;
    x.state = target.state(traj_a[t]);
    x.action = target_moves[t];
    x.reward = toy.target.reward(toy.target.index(x.state, x.action));
    x.next_state = target.state(traj_a[t + 1]);
    toy.target_trajectory.push_back(x);
  }
  toy.onto_traj_a = path_mapping(target, source, traj_a, target_moves, traj_a);
  toy.onto_traj_b = path_mapping(target, source, traj_a, target_moves, traj_b);
  return toy;
}

double MappingLosses::max_abs_residual() const {
  double m = 0.0;
  for (double r : residuals) m = std::max(m, std::abs(r));
  return m;
}

MappingLosses evaluate_mapping(const GridToy& toy, const DomainMapping& m) {
  MappingLosses out;
  out.cycle_loss = dynamics_cycle_loss(toy.source, m, toy.target_trajectory);
  out.residuals = cross_domain_residuals(toy.source_q, toy.source.num_actions, m, toy.target_policy,
                                         toy.target.gamma, toy.target_trajectory);
  out.bellman_loss =
      cross_domain_bellman_loss(toy.source_q, toy.source.num_actions, m, toy.target_policy,
                                toy.target.gamma, toy.target_trajectory);
  return out;
}

}  // namespace qavatar_core::tabular
