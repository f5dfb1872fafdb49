// `qavatar bench env_step`: environment steps per second (random actions, single thread) for
// Door/UR5e and Wipe/Panda, side by side with the physics-only limit on the same model
// (25 x mj_step per control step from the states the env visits: no controller, observation or
// reward work). Prints one JSON object per measurement.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"

namespace qs = qavatar_sim;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double env_steps_per_s(qs::SimEnv& env, double budget_s) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(env.spec().action_space.dim());
  uint64_t episode = 0;
  env.reset(episode);
  auto run = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      for (auto& x : a) x = u(rng);
      const auto r = env.step(a);
      if (r.terminated || r.truncated) env.reset(++episode);
    }
  };
  run(50);  // warm-up
  uint64_t steps = 0;
  const auto t0 = Clock::now();
  while (seconds_since(t0) < budget_s) {
    run(50);
    steps += 50;
  }
  return steps / seconds_since(t0);
}

// Physics only, on the states the env visits: the states (qpos, qvel, ctrl, solver warm start) of a random-action
// rollout are recorded, then each is restored (a few hundred doubles) and stepped 25 times with
// mj_step and the recorded torques held, so contacts and configurations match the env's.
double physics_steps_per_s(qs::SimEnv& env, double budget_s) {
  const mjModel* m = env.model();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> a(env.spec().action_space.dim());
  struct State {
    std::vector<double> qpos, qvel, ctrl, warmstart;
  };
  std::vector<State> states;
  env.reset(0);
  for (int i = 0; i < 400; ++i) {
    const mjData* e = env.data();
    states.push_back({{e->qpos, e->qpos + m->nq}, {e->qvel, e->qvel + m->nv}, {e->ctrl, e->ctrl + m->nu},
                      {e->qacc_warmstart, e->qacc_warmstart + m->nv}});
    for (auto& x : a) x = u(rng);
    const auto r = env.step(a);
    if (r.terminated || r.truncated) env.reset(i + 1);
  }
  mjData* d = mj_makeData(m);
  size_t next = 0;
  auto run = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      const State& s = states[next];
      next = (next + 1) % states.size();
      std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
      std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
      std::copy(s.ctrl.begin(), s.ctrl.end(), d->ctrl);
      std::copy(s.warmstart.begin(), s.warmstart.end(), d->qacc_warmstart);
      for (int k = 0; k < qs::SimEnv::kSubsteps; ++k) mj_step(m, d);
    }
  };
  run(50);
  uint64_t steps = 0;
  const auto t0 = Clock::now();
  while (seconds_since(t0) < budget_s) {
    run(50);
    steps += 50;
  }
  const double rate = steps / seconds_since(t0);
  mj_deleteData(d);
  return rate;
}

}  // namespace

int main(int argc, char** argv) {
  return qavatar_msgs::guarded_main("bench_env_step", [&] {
    double budget_s = 3.0;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        std::printf("usage: qavatar bench env_step [--seconds S]\n"
                    "Env steps/s (random actions) for door/ur5e and wipe/panda, and the physics-only\n"
                    "limit (25 x mj_step) on the same model, measured in the same run.\n"
                    "  --seconds S   time per measurement (default 3)\n");
        return 0;
      }
      if (arg == "--seconds" && i + 1 < argc) {
        budget_s = std::stod(argv[++i]);
        if (!(budget_s > 0.0 && budget_s <= 600.0)) throw qavatar_msgs::ConfigError("--seconds must be in (0, 600]");
      } else {
        throw qavatar_msgs::ConfigError("unknown argument '" + arg + "' (try --help)");
      }
    }
    for (const auto& [task, robot] : std::vector<std::pair<std::string, std::string>>{{"door", "ur5e"}, {"wipe", "panda"}}) {
      auto env = qs::make_env(task, robot);
      const double env_rate = env_steps_per_s(*env, budget_s);
      const double physics_rate = physics_steps_per_s(*env, budget_s);
      std::printf("{\"bench\":\"env_step\",\"metric\":\"%s_%s_steps_per_s\",\"value\":%.1f,"
                  "\"baseline\":\"physics_only\",\"baseline_value\":%.1f,\"ratio\":%.3f}\n",
                  task.c_str(), robot.c_str(), env_rate, physics_rate, env_rate / physics_rate);
      std::fflush(stdout);
    }
    return 0;
  });
}
