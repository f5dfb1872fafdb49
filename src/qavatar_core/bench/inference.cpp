// qavatar bench inference: the policy node's Eigen actor against the LibTorch actor
// (Sac::act, deterministic) for one observation, side by side in one run, for the Door/UR5e
// actor shape (46 -> 256 -> 256 -> 2 * 7). Prints the BLAS backend and kernel that ran.
#include <random>

#include "bench_support.hpp"
#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/inference/eigen_actor.hpp"
#include "qavatar_core/rl/sac.hpp"

namespace qc = qavatar_core;
namespace qb = qavatar_core::bench;

int main() {
  qc::set_compute_threads(1);
  const int64_t obs_dim = 46, act_dim = 7;
  qc::SacConfig config;
  config.hidden_sizes = {256, 256};
  qc::Sac sac(config, qc::SacDims{obs_dim, act_dim, 0.9, "door", "ur5e", 2});
  qc::EigenActor actor(sac.export_actor());
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n;
  std::vector<float> obs(obs_dim), action(act_dim);
  for (float& v : obs) v = n(rng);
  const std::vector<double> obs_d(obs.begin(), obs.end());

  auto time_us = [](const auto& fn, int reps) {
    std::vector<double> rounds;
    for (int r = 0; r < 7; ++r) {
      const double start = qb::now_s();
      for (int i = 0; i < reps; ++i) fn();
      rounds.push_back((qb::now_s() - start) / reps * 1e6);
    }
    return qb::median(rounds);
  };
  volatile float sink = 0;
  const double eigen_us = time_us(
      [&] {
        actor.deterministic(obs.data(), action.data());
        sink = sink + action[0];
      },
      20000);
  const double torch_us = time_us(
      [&] {
        const std::vector<double> a = sac.act(obs_d, true);
        sink = sink + static_cast<float>(a[0]);
      },
      2000);
  const qb::Json extra = {{"baseline", "libtorch_sac_act"},
                          {"baseline_value", qb::num(torch_us)},
                          {"ratio", qb::num(eigen_us / torch_us)},
                          {"blas", qc::blas_backend()},
                          {"kernel", qc::blas_core()}};
  qb::emit("inference", "us_per_action_eigen", eigen_us, extra);
  return 0;
}
