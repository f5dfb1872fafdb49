// `qavatar bench env_step`: environment steps per second (random actions, single thread) for
// Door/UR5e and Wipe/Panda, side by side with the physics-only limit on the same model
// (25 x mj_step per control step from the states the env visits: no controller, observation or
// reward work). The two are measured in alternating slices so that a shared machine's load
// affects both alike; wall-clock rates are the values, thread-CPU rates are reported beside.
// Prints one JSON object per measurement.
#include <nlohmann/json.hpp>

#include <time.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"

namespace qs = qavatar_sim;
using Clock = std::chrono::steady_clock;

namespace {

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Rate {
  uint64_t steps = 0;
  double wall_s = 0.0, cpu_s = 0.0;
  // Runs `chunk` until `budget_s` of wall time passed, adding to the totals.
  template <typename F>
  void measure(F&& chunk, int steps_per_chunk, double budget_s) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_s();
    double elapsed = 0.0;
    while (elapsed < budget_s) {
      chunk();
      steps += steps_per_chunk;
      elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    wall_s += elapsed;
    cpu_s += thread_cpu_s() - c0;
  }
};

// The env with random actions, resetting at the end of each episode.
class EnvRunner {
 public:
  explicit EnvRunner(qs::SimEnv& env) : env_(env), a_(env.spec().action_space.dim()) {
    env_.reset(episode_);
  }
  void operator()() {
    for (int i = 0; i < kChunk; ++i) {
      for (auto& x : a_) x = u_(rng_);
      const auto r = env_.step(a_);
      if (r.terminated || r.truncated) env_.reset(++episode_);
    }
  }
  static constexpr int kChunk = 20;

 private:
  qs::SimEnv& env_;
  std::vector<double> a_;
  std::mt19937_64 rng_{1};
  std::uniform_real_distribution<double> u_{-1.0, 1.0};
  uint64_t episode_ = 0;
};

// Physics only: the states (qpos, qvel, ctrl, solver warm start) of a random-action rollout are
// recorded, then each is restored (a few hundred doubles) and stepped 25 times with mj_step and
// the recorded torques held, so contacts and configurations match the env's.
class PhysicsRunner {
 public:
  explicit PhysicsRunner(qs::SimEnv& env) : m_(env.model()) {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> a(env.spec().action_space.dim());
    env.reset(0);
    for (int i = 0; i < 400; ++i) {
      const mjData* e = env.data();
      states_.push_back({{e->qpos, e->qpos + m_->nq},
                         {e->qvel, e->qvel + m_->nv},
                         {e->ctrl, e->ctrl + m_->nu},
                         {e->qacc_warmstart, e->qacc_warmstart + m_->nv}});
      for (auto& x : a) x = u(rng);
      const auto r = env.step(a);
      if (r.terminated || r.truncated) env.reset(i + 1);
    }
    d_ = mj_makeData(m_);
  }
  ~PhysicsRunner() { mj_deleteData(d_); }
  void operator()() {
    for (int i = 0; i < EnvRunner::kChunk; ++i) {
      const State& s = states_[next_];
      next_ = (next_ + 1) % states_.size();
      std::copy(s.qpos.begin(), s.qpos.end(), d_->qpos);
      std::copy(s.qvel.begin(), s.qvel.end(), d_->qvel);
      std::copy(s.ctrl.begin(), s.ctrl.end(), d_->ctrl);
      std::copy(s.warmstart.begin(), s.warmstart.end(), d_->qacc_warmstart);
      for (int k = 0; k < qs::SimEnv::kSubsteps; ++k) mj_step(m_, d_);
    }
  }

 private:
  struct State {
    std::vector<double> qpos, qvel, ctrl, warmstart;
  };
  const mjModel* m_;
  mjData* d_ = nullptr;
  std::vector<State> states_;
  size_t next_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  return qavatar_msgs::guarded_main("bench_env_step", [&] {
    double budget_s = 3.0;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::printf(
            "usage: qavatar bench env_step [--seconds S]\n"
            "Env steps/s (random actions) for door/ur5e and wipe/panda, and the physics-only\n"
            "limit (25 x mj_step) on the same model, measured in alternating slices of one run.\n"
            "  --seconds S   time per measurement (default 3)\n");
        return 0;
      }
      if (arg == "--seconds" && i + 1 < argc) {
        try {
          budget_s = std::stod(argv[++i]);
        } catch (const std::exception&) {
          budget_s = -1.0;
        }
        if (!(budget_s > 0.0 && budget_s <= 600.0))
          throw qavatar_msgs::ConfigError("--seconds must be in (0, 600]");
      } else {
        throw qavatar_msgs::ConfigError("unknown argument '" + arg + "' (try --help)");
      }
    }
    constexpr int kSlices = 10;
    for (const auto& [task, robot] :
         std::vector<std::pair<std::string, std::string>>{{"door", "ur5e"}, {"wipe", "panda"}}) {
      auto env = qs::make_env(task, robot);
      auto baseline_env = qs::make_env(task, robot);  // same model, recorded states
      EnvRunner env_run(*env);
      PhysicsRunner physics_run(*baseline_env);
      env_run();  // warm-up
      physics_run();
      Rate env_rate, physics_rate;
      for (int s = 0; s < kSlices; ++s) {
        env_rate.measure(env_run, EnvRunner::kChunk, budget_s / kSlices);
        physics_rate.measure(physics_run, EnvRunner::kChunk, budget_s / kSlices);
      }
      const double v = env_rate.steps / env_rate.wall_s,
                   b = physics_rate.steps / physics_rate.wall_s;
      const double vc = env_rate.steps / env_rate.cpu_s,
                   bc = physics_rate.steps / physics_rate.cpu_s;
      auto fixed = [](double x, int digits) {  // as printf's %.1f and %.3f wrote them
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*f", digits, x);
        return std::stod(buf);
      };
      const nlohmann::ordered_json line = {
          {"bench", "env_step"},           {"metric", task + "_" + robot + "_steps_per_s"},
          {"value", fixed(v, 1)},          {"baseline", "physics_only"},
          {"baseline_value", fixed(b, 1)}, {"ratio", fixed(v / b, 3)},
          {"cpu_value", fixed(vc, 1)},     {"cpu_baseline_value", fixed(bc, 1)},
          {"cpu_ratio", fixed(vc / bc, 3)}};
      std::printf("%s\n", line.dump().c_str());
      std::fflush(stdout);
    }
    return 0;
  });
}
