#pragma once

// The paper's appendix toy: 3x3 grid navigation with actions up and right, source states in
// decimal coordinates (x, y), target states in binary (two bits per coordinate, 0 -> 00,
// 1 -> 01, 2 -> 11, as the appendix writes them). The figure is missing from the paper's
// source; the grid is read from the trajectories it names:
//   free cells  source: the cells of Traj-A and Traj-B, (0,0) (0,1) (0,2) (1,1) (1,2) (2,2);
//               target: the cells of its optimal trajectory, (0,0) (0,1) (0,2) (1,2) (2,2).
//               Every other cell is an obstacle.
//   start (0,0); "end" (0,2): +1 on arrival; "treasure" (2,2): +0.5 on the first arrival.
//   The named optimal trajectories pass through the end state and stop at the treasure, so
//   the end state cannot terminate the episode: it is read as the +1 reward state, and the
//   episode ends at the treasure, where both moves are blocked (the agent stays, with no
//   further reward, which is what "first" means). A move into a wall or an obstacle leaves
//   the agent in place with reward 0.
#include <string>
#include <vector>

#include "qavatar_core/tabular/finite_mdp.hpp"
#include "qavatar_core/tabular/mapping.hpp"

namespace qavatar_core::tabular {

struct GridToy {
  FiniteMdp source;                        // states: the free source cells
  FiniteMdp target;                        // states: the free target cells
  std::vector<std::string> source_labels;  // [S_src] "(x,y)"
  std::vector<std::string> target_labels;  // [S_tar] "(b,b,b,b)"
  std::vector<Sample> target_trajectory;   // the target's optimal trajectory, 4 transitions
  Policy target_policy;                    // the target's optimal policy
  QTable source_q;                         // optimal source critic
  DomainMapping onto_traj_a;               // target optimal trajectory -> Traj-A
  DomainMapping onto_traj_b;  // target optimal trajectory -> Traj-B (state-dependent psi)
};

GridToy make_grid_toy();

struct MappingLosses {
  double cycle_loss = 0.0;        // dynamics_cycle_loss on the trajectory
  double bellman_loss = 0.0;      // L_CD, mean squared residual
  std::vector<double> residuals;  // [4] per-transition cross-domain Bellman residuals
  double max_abs_residual() const;
};

MappingLosses evaluate_mapping(const GridToy& toy, const DomainMapping& m);

}  // namespace qavatar_core::tabular
