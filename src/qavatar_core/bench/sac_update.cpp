// `qavatar bench sac_update`: time of one SAC gradient step at the UR5e Door shapes (obs 51,
// act 7, batch 256, 256-256 MLPs), on --threads T (default 1), side by side with the sgemm peak
// and a naive LibTorch implementation of the same update. One JSON object per line.
//
// Usage: bench_sac_update [--updates N] [--rounds R] [--threads T] [--faster-blas-kernel]
//
// The BLAS kernel is the one `qavatar train` uses; with --faster-blas-kernel the process
// re-executes itself with the AVX-512 OpenBLAS kernel when OpenBLAS misdetects the CPU (see
// blas_backend.hpp). Both implementations and the sgemm peak use the same kernel. The naive
// baseline is timed twice: interleaved with ours in this process (same allocator settings, the
// ratio reported), and first in a forked child with glibc's default malloc settings (before Sac
// tunes them).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <torch/nn/modules/activation.h>  // the plain LibTorch reference path's modules
#include <torch/nn/modules/container/sequential.h>

#include "bench_support.hpp"
#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/rl/sac.hpp"
#include "rl/sac_internals.hpp"

namespace qc = qavatar_core;
using namespace qavatar_core::bench;  // clocks, medians, FLOP counts, output

namespace {

constexpr int64_t kObs = 51, kAct = 7, kBatch = 256, kHidden = 256;
constexpr int64_t kFill = 20000;  // transitions in the replay buffer

// FLOPs of the matmuls of one update (2 per multiply-accumulate). Forward: actor on s and s',
// target critics on s', critics on (s, a) and (s, a_pi). Backward: critic loss (weight and
// input grads, no input grad at the first layer), actor loss through the critic (input grads
// only when `critic_weight_grads_in_actor_pass` is false) and the actor (weights; inputs
// except at the first layer).
double update_flops(bool critic_weight_grads_in_actor_pass) {
  const double a = mlp_macs({kObs, kHidden, kHidden, 2 * kAct});
  const double c = mlp_macs({kObs + kAct, kHidden, kHidden, 1});
  double macs = 2 * a + 3 * 2 * c;                                    // forwards
  macs += 2 * (2 * c) - 2 * (kObs + kAct) * kHidden;                  // critic loss backward
  macs += 2 * c + (critic_weight_grads_in_actor_pass ? 2 * c : 0.0);  // actor loss through critic
  macs += 2 * a - kObs * kHidden;                                     // actor backward
  return 2.0 * macs * kBatch;
}

// --- the naive baseline: what a straightforward LibTorch port of SB3's SAC looks like -------
struct NaiveActorImpl : torch::nn::Module {
  NaiveActorImpl() {
    latent = register_module(
        "latent", torch::nn::Sequential(torch::nn::Linear(kObs, kHidden), torch::nn::ReLU(),
                                        torch::nn::Linear(kHidden, kHidden), torch::nn::ReLU()));
    mu = register_module("mu", torch::nn::Linear(kHidden, kAct));
    log_std = register_module("log_std", torch::nn::Linear(kHidden, kAct));
  }
  std::pair<torch::Tensor, torch::Tensor> action_log_prob(const torch::Tensor& obs) {
    const torch::Tensor h = latent->forward(obs);
    const torch::Tensor mean = mu->forward(h);
    const torch::Tensor ls = torch::clamp(log_std->forward(h), -20, 2);
    const torch::Tensor std = torch::exp(ls);
    const torch::Tensor u = mean + std * torch::randn_like(mean);
    const torch::Tensor a = torch::tanh(u);
    torch::Tensor lp =
        (-((u - mean) * (u - mean)) / (2 * std * std) - ls - std::log(std::sqrt(2 * M_PI))).sum(1);
    lp = lp - torch::log(1 - a * a + 1e-6).sum(1);
    return {a, lp};
  }
  torch::nn::Sequential latent{nullptr};
  torch::nn::Linear mu{nullptr}, log_std{nullptr};
};
TORCH_MODULE(NaiveActor);

torch::nn::Sequential naive_q() {
  return torch::nn::Sequential(torch::nn::Linear(kObs + kAct, kHidden), torch::nn::ReLU(),
                               torch::nn::Linear(kHidden, kHidden), torch::nn::ReLU(),
                               torch::nn::Linear(kHidden, 1));
}

struct NaiveSac {
  NaiveSac() {
    q1 = naive_q();
    q2 = naive_q();
    q1_target = naive_q();
    q2_target = naive_q();
    copy(q1, q1_target);
    copy(q2, q2_target);
    std::vector<torch::Tensor> critic_params = q1->parameters();
    for (const auto& p : q2->parameters()) critic_params.push_back(p);
    actor_optim =
        std::make_unique<torch::optim::Adam>(actor->parameters(), torch::optim::AdamOptions(3e-4));
    critic_optim =
        std::make_unique<torch::optim::Adam>(critic_params, torch::optim::AdamOptions(3e-4));
    log_ent_coef = torch::zeros({1}, torch::requires_grad());
    ent_optim = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_ent_coef},
                                                     torch::optim::AdamOptions(3e-4));
    obs = torch::randn({kFill, kObs});
    act = torch::rand({kFill, kAct}) * 2 - 1;
    rew = torch::randn({kFill, 1});
    next_obs = torch::randn({kFill, kObs});
    done = (torch::rand({kFill, 1}) < 0.01).to(torch::kFloat32);
  }
  static void copy(torch::nn::Sequential& from, torch::nn::Sequential& to) {
    torch::NoGradGuard no_grad;
    auto src = from->parameters();
    auto dst = to->parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  void update() {
    const torch::Tensor idx = torch::randint(kFill, {kBatch}, torch::kLong);
    const torch::Tensor o = obs.index_select(0, idx), a = act.index_select(0, idx),
                        r = rew.index_select(0, idx), o2 = next_obs.index_select(0, idx),
                        d = done.index_select(0, idx);
    auto [a_pi, log_prob] = actor->action_log_prob(o);
    log_prob = log_prob.reshape({-1, 1});
    const torch::Tensor ent_coef = torch::exp(log_ent_coef.detach());
    const torch::Tensor ent_loss = -(log_ent_coef * (log_prob - double(kAct)).detach()).mean();
    ent_optim->zero_grad();
    ent_loss.backward();
    ent_optim->step();
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      auto [a2, lp2] = actor->action_log_prob(o2);
      const torch::Tensor in2 = torch::cat({o2, a2}, 1);
      torch::Tensor nq = torch::min(q1_target->forward(in2), q2_target->forward(in2));
      nq = nq - ent_coef * lp2.reshape({-1, 1});
      target = r + (1 - d) * 0.9 * nq;
    }
    const torch::Tensor in = torch::cat({o, a}, 1);
    const torch::Tensor critic_loss =
        0.5 * (torch::mse_loss(q1->forward(in), target) + torch::mse_loss(q2->forward(in), target));
    critic_optim->zero_grad();
    critic_loss.backward();
    critic_optim->step();
    const torch::Tensor in_pi = torch::cat({o, a_pi}, 1);
    const torch::Tensor q_pi = torch::min(q1->forward(in_pi), q2->forward(in_pi));
    const torch::Tensor actor_loss = (ent_coef * log_prob - q_pi).mean();
    actor_optim->zero_grad();
    actor_loss.backward();
    actor_optim->step();
    torch::NoGradGuard no_grad;
    for (auto* pair : {&q1, &q2}) {
      auto src = (*pair)->parameters();
      auto dst = (pair == &q1 ? q1_target : q2_target)->parameters();
      for (size_t i = 0; i < src.size(); ++i) {
        dst[i].mul_(1 - 0.005);
        dst[i].add_(src[i], 0.005);
      }
    }
    sink += critic_loss.item<double>() + actor_loss.item<double>();
  }
  NaiveActor actor;
  torch::nn::Sequential q1{nullptr}, q2{nullptr}, q1_target{nullptr}, q2_target{nullptr};
  std::unique_ptr<torch::optim::Adam> actor_optim, critic_optim, ent_optim;
  torch::Tensor log_ent_coef, obs, act, rew, next_obs, done;
  double sink = 0;
};

void emit(const std::string& metric, double value, const Json& extra = Json::object()) {
  qavatar_core::bench::emit("sac_update", metric, value, extra);
}

Json vs_baseline(double baseline_value, double value) {
  return {{"baseline", "naive_libtorch"},
          {"baseline_value", num(baseline_value)},
          {"ratio", num(value / baseline_value)}};
}

// Runs `body` in a forked child and returns the double it reports (NaN on failure).
template <typename F>
double in_child(F body) {
  int fds[2];
  if (::pipe(fds) != 0) return std::nan("");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const double value = body();
    if (::write(fds[1], &value, sizeof(value)) != sizeof(value)) ::_exit(1);
    ::_exit(0);
  }
  ::close(fds[1]);
  double value = std::nan("");
  if (pid < 0 || ::read(fds[0], &value, sizeof(value)) != sizeof(value)) value = std::nan("");
  ::close(fds[0]);
  int status = 0;
  if (pid > 0) ::waitpid(pid, &status, 0);
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  qavatar_core::bench::UpdateBenchArgs args{100, 7};
  Json context;
  if (const int rc =
          qavatar_core::bench::start_update_bench(argc, argv, "bench_sac_update", &args, &context);
      rc >= 0)
    return rc;
  const int updates = args.updates, rounds = args.rounds;
  torch::manual_seed(0);
  const double naive_default_malloc_ms = in_child([&] {
    NaiveSac naive;
    for (int i = 0; i < 20; ++i) naive.update();
    std::vector<double> ms;
    for (int r = 0; r < rounds; ++r) {
      const double start = now_s();
      for (int i = 0; i < updates; ++i) naive.update();
      ms.push_back((now_s() - start) * 1e3 / updates);
    }
    return median(ms);
  });

  qc::SacConfig config;  // SB3 defaults: 256-256, batch 256, lr 3e-4
  config.buffer_size = kFill;
  qc::Sac sac(config, {kObs, kAct, 0.9});
  {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n;
    qc::Transition t;
    t.observation.resize(kObs);
    t.next_observation.resize(kObs);
    t.action.resize(kAct);
    for (int64_t i = 0; i < kFill; ++i) {
      for (auto& x : t.observation) x = n(rng);
      for (auto& x : t.next_observation) x = n(rng);
      for (auto& x : t.action) x = std::tanh(n(rng));
      t.reward = n(rng);
      t.terminated = n(rng) > 2.3;
      sac.observe(t);
    }
  }
  NaiveSac naive;
  for (int i = 0; i < 20; ++i) {
    sac.train_step();
    naive.update();
  }

  const double peak = sgemm_gflops(1.0);
  std::vector<double> ours_ms, naive_ms, ours_cpu_ms, naive_cpu_ms;
  for (int r = 0; r < rounds; ++r) {
    double start = now_s(), start_cpu = cpu_s();
    for (int i = 0; i < updates; ++i) sac.train_step();
    ours_ms.push_back((now_s() - start) * 1e3 / updates);
    ours_cpu_ms.push_back((cpu_s() - start_cpu) * 1e3 / updates);
    start = now_s();
    start_cpu = cpu_s();
    for (int i = 0; i < updates; ++i) naive.update();
    naive_ms.push_back((now_s() - start) * 1e3 / updates);
    naive_cpu_ms.push_back((cpu_s() - start_cpu) * 1e3 / updates);
  }
  const double peak_after = sgemm_gflops(1.0);
  const double ours = median(ours_ms), base = median(naive_ms);
  const double flops_ours = update_flops(false), flops_naive = update_flops(true);
  const double gflops_ours = flops_ours / (ours * 1e-3) / 1e9,
               gflops_naive = flops_naive / (base * 1e-3) / 1e9;
  const double best_peak = std::max(peak, peak_after);
  emit(
      "sgemm_peak_gflops", best_peak,
      with({{"shape", "256x256x256"}, {"before", num(peak)}, {"after", num(peak_after)}}, context));
  emit("ms_per_update", ours,
       with(with(vs_baseline(base, ours),
                 {{"min", num(*std::min_element(ours_ms.begin(), ours_ms.end()))},
                  {"baseline_min", num(*std::min_element(naive_ms.begin(), naive_ms.end()))},
                  {"updates", updates},
                  {"rounds", rounds}}),
            context));
  emit("cpu_ms_per_update", median(ours_cpu_ms),
       vs_baseline(median(naive_cpu_ms), median(ours_cpu_ms)));
  emit("gflop_per_update", flops_ours / 1e9, vs_baseline(flops_naive / 1e9, flops_ours / 1e9));
  emit("gflops", gflops_ours, vs_baseline(gflops_naive, gflops_ours));
  emit("fraction_of_sgemm_peak", gflops_ours / best_peak,
       vs_baseline(gflops_naive / best_peak, gflops_ours / best_peak));
  emit("floor_ms_at_sgemm_peak", flops_ours / best_peak / 1e6);
  emit("naive_ms_per_update_default_malloc", naive_default_malloc_ms,
       with({{"note", "naive baseline in a child process with glibc default malloc settings"}},
            context));
  return 0;
}
