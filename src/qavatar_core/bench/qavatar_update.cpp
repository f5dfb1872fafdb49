// `qavatar bench qavatar_update`: one QAvatar gradient step at the Door shapes (target UR5e obs
// 51 / act 7, source Panda obs 46 / act 8, batch 256, SAC 256-256, mapping 128/256, flows of
// both profiles) beside one SAC step, same process, on --threads T (default 1); α's estimate over
// 1e5 replay samples timed on its own and amortised over N_α = 1000 steps. FLOPs per step
// (matmuls only), the time that would take at this machine's sgemm peak, and the fraction of
// the peak reached. One JSON object per line.
//
// Usage: bench_qavatar_update [--updates N] [--rounds R] [--threads T] [--faster-blas-kernel]
#include <ATen/CPUGeneratorImpl.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "bench_support.hpp"
#include "qavatar_core/blas_backend.hpp"
#include "qavatar_core/nn/flow.hpp"
#include "rl/methods/qavatar/qavatar_internals.hpp"

namespace qc = qavatar_core;
namespace qb = qavatar_core::bench;

namespace {

constexpr int64_t kObs = 51, kAct = 7, kSrcObs = 46, kSrcAct = 8, kBatch = 256, kHidden = 256;
constexpr int64_t kFill = 100000;  // replay transitions: α's full sample
constexpr int64_t kAlphaInterval = 1000;

struct Profile {
  std::string name;
  int64_t flow_hidden;
  int64_t alpha_samples;
};

// Matmul multiply-accumulates per sample.
double actor_macs() { return qb::mlp_macs({kObs, kHidden, kHidden, 2 * kAct}); }
double critic_macs(int64_t obs, int64_t act) {
  return 2.0 * qb::mlp_macs({obs + act, kHidden, kHidden, 1});  // twin
}
double mapping_macs() {
  return qb::mlp_macs({kObs, 128, 128}) + qb::mlp_macs({kAct, 128, 128}) +
         qb::mlp_macs({256, 256, 256, kSrcObs + kSrcAct});
}
double flow_macs(int64_t d, int64_t h) { return 6.0 * 2.0 * qb::mlp_macs({d, h, h, d}); }

// SAC's step (as bench sac_update counts it, no critic weight grads in the actor pass).
double sac_flops() {
  const double a = actor_macs(), c = critic_macs(kObs, kAct) / 2;
  double macs = 2 * a + 3 * 2 * c;
  macs += 2 * (2 * c) - 2 * (kObs + kAct) * kHidden;
  macs += 2 * c;
  macs += 2 * a - kObs * kHidden;
  return 2.0 * macs * kBatch;
}

// QAvatar's additions per step. Q_src∘m = mapping + flows + source critic (f below).
// Mapping update: a' ~ π(s') (actor forward), f on (s', a') without grad, f on (s, a) with
// grad, backward through the critic and flows (input grads only) and the mapping (weights and
// inputs except the first layers). Actor: f on (s, a_pi) and its input-grad backward.
double qavatar_extra_flops(int64_t flow_hidden) {
  const double m = mapping_macs(), q = critic_macs(kSrcObs, kSrcAct);
  const double fl = flow_macs(kSrcObs, flow_hidden) + flow_macs(kSrcAct, flow_hidden);
  const double f = m + fl + q;
  const double mapping_update = actor_macs() + 2 * f + (q + fl + 2 * m);
  const double actor = f + (q + fl + m);
  return 2.0 * kBatch * (mapping_update + actor);
}

// α: per sample, target critics on (s, a) and (s', a'), actor on s', Q_src∘m on both; forward.
double alpha_flops(int64_t samples, int64_t flow_hidden) {
  const double fl = flow_macs(kSrcObs, flow_hidden) + flow_macs(kSrcAct, flow_hidden);
  const double per = 2 * critic_macs(kObs, kAct) + actor_macs() +
                     2 * (mapping_macs() + fl + critic_macs(kSrcObs, kSrcAct));
  return 2.0 * per * static_cast<double>(samples);
}

void fill(qc::Sac& sac, int64_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  qc::Transition t;
  t.observation.resize(kObs);
  t.next_observation.resize(kObs);
  t.action.resize(kAct);
  for (int64_t i = 0; i < n; ++i) {
    for (auto& x : t.observation) x = g(rng);
    for (auto& x : t.next_observation) x = g(rng);
    for (auto& x : t.action) x = std::tanh(g(rng));
    t.reward = g(rng);
    t.terminated = g(rng) > 2.3;
    sac.observe(t);
  }
}

// A source directory with a randomly initialised Panda-shaped SAC and flows of both profiles.
std::string make_source(const std::vector<Profile>& profiles) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("qavatar_bench_source_" + std::to_string(::getpid())))
                              .string();
  std::filesystem::create_directories(dir);
  qc::SacConfig config;
  config.buffer_size = 1;
  qc::Sac source(config, {kSrcObs, kSrcAct, 0.9, "door", "panda", 0});
  source.save_checkpoint(dir + "/sac.ckpt", false);
  std::ofstream m(dir + "/manifest.yaml");
  m << "task: door\nrobot: panda\ntask_version: 0\nobs_dim: " << kSrcObs << "\nact_dim: " << kSrcAct
    << "\ncheckpoint: sac.ckpt\nflows:\n";
  for (const Profile& p : profiles) {
    torch::Generator g = at::detail::createCPUGenerator(3);
    for (auto [part, d] :
         {std::pair<const char*, int64_t>{"state", kSrcObs}, {"action", kSrcAct}}) {
      const std::string file = "flow_" + p.name + "_" + part + ".ckpt";
      qc::save_flow(dir + "/" + file, qc::RealNvp({d, 6, p.flow_hidden}, g),
                    qc::FlowNormalisation::identity(d));
      if (std::string(part) == "state") m << "  " << p.name << ":\n    kind: separate\n";
      m << "    " << part << ":\n      file: " << file << "\n";
    }
  }
  return dir;
}

}  // namespace

int main(int argc, char** argv) {
  qavatar_core::bench::UpdateBenchArgs args{30, 5};
  qb::Json context;
  if (const int rc = qavatar_core::bench::start_update_bench(argc, argv, "bench_qavatar_update",
                                                             &args, &context);
      rc >= 0)
    return rc;
  const int updates = args.updates, rounds = args.rounds;
  const std::vector<Profile> profiles = {{"paper", 256, 100000}, {"cpu", 64, 20000}};
  const std::string dir = make_source(profiles);

  qc::SacConfig config;
  config.buffer_size = kFill;
  qc::Sac sac(config, {kObs, kAct, 0.9});
  fill(sac, kFill, 1);
  struct Agent {
    std::unique_ptr<qc::Sac> sac;
    std::unique_ptr<qc::QAvatar> qavatar;
    const Profile* profile;
  };
  std::vector<Agent> agents;
  for (const Profile& p : profiles) {
    Agent a;
    a.sac = std::make_unique<qc::Sac>(config, qc::SacDims{kObs, kAct, 0.9});
    fill(*a.sac, kFill, 1);
    qc::QAvatarConfig q;
    q.method = "fixed_alpha";       // the hybrid critic from the first step
    q.alpha_interval = 1000000000;  // timed separately below
    q.alpha_samples = p.alpha_samples;
    q.flow_profile = p.name;
    std::vector<qc::SourceModel> sources;
    sources.emplace_back(dir, p.name);
    a.qavatar = std::make_unique<qc::QAvatar>(q, *a.sac, std::move(sources));
    a.profile = &p;
    agents.push_back(std::move(a));
  }
  for (int i = 0; i < 5; ++i) {
    sac.train_step();
    for (auto& a : agents) a.sac->train_step();
  }
  const double peak = qb::sgemm_gflops(1.0);
  std::vector<double> sac_ms;
  std::vector<std::vector<double>> qa_ms(agents.size());
  for (int r = 0; r < rounds; ++r) {  // interleaved: the same machine state for all
    double start = qb::now_s();
    for (int i = 0; i < updates; ++i) sac.train_step();
    sac_ms.push_back((qb::now_s() - start) * 1e3 / updates);
    for (size_t k = 0; k < agents.size(); ++k) {
      start = qb::now_s();
      for (int i = 0; i < updates; ++i) agents[k].sac->train_step();
      qa_ms[k].push_back((qb::now_s() - start) * 1e3 / updates);
    }
  }
  const double sac_step = qb::median(sac_ms), sac_fl = sac_flops();
  qb::emit("qavatar_update", "sgemm_peak_gflops", peak, context);
  qb::emit("qavatar_update", "sac_ms_per_update", sac_step,
           {{"gflop", qb::num(sac_fl / 1e9)},
            {"floor_ms", qb::num(sac_fl / peak / 1e6)},
            {"fraction_of_peak", qb::num(sac_fl / (sac_step * 1e-3) / 1e9 / peak)}});
  for (size_t k = 0; k < agents.size(); ++k) {
    const Profile& p = *agents[k].profile;
    std::vector<double> alpha_ms;
    for (int r = 0; r < 3; ++r) {
      const double start = qb::now_s();
      agents[k].qavatar->hook().estimate_alpha_now();
      alpha_ms.push_back((qb::now_s() - start) * 1e3);
    }
    const double alpha_once = qb::median(alpha_ms);
    const double step = qb::median(qa_ms[k]) + alpha_once / kAlphaInterval;
    const double fl = sac_fl + qavatar_extra_flops(p.flow_hidden) +
                      alpha_flops(p.alpha_samples, p.flow_hidden) / kAlphaInterval;
    const double floor_ms = fl / peak / 1e6;
    qb::emit("qavatar_update", "qavatar_ms_per_update", step,
             qb::with({{"profile", p.name},
                       {"flow_hidden", p.flow_hidden},
                       {"alpha_samples", p.alpha_samples},
                       {"step_ms_without_alpha", qb::num(qb::median(qa_ms[k]))},
                       {"alpha_estimate_ms", qb::num(alpha_once)},
                       {"gflop", qb::num(fl / 1e9)},
                       {"floor_ms", qb::num(floor_ms)},
                       {"ratio_to_floor", qb::num(step / floor_ms)},
                       {"fraction_of_peak", qb::num(floor_ms / step)},
                       {"ratio_to_sac", qb::num(step / sac_step)},
                       {"flop_ratio_to_sac", qb::num(fl / sac_fl)}},
                      context));
  }
  std::filesystem::remove_all(dir);
  return 0;
}
