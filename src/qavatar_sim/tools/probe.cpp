// Development probe (not installed): prints rest-pose geometry and contacts of every env.
#include <cstdio>

#include "qavatar_sim/registry.hpp"
#include "qavatar_sim/tasks/door.hpp"
#include "qavatar_sim/tasks/wipe.hpp"

int main() {
  for (const auto& e : qavatar_sim::env_table()) {
    auto env = qavatar_sim::make_env(e.task, e.robot, {{"initial_noise", 0.0}});
    auto obs = env->reset(0);
    const mjModel* m = env->model();
    const mjData* d = env->data();
    const int s = env->arm().eef_site();
    const double* q = d->xquat + 4 * env->arm().hand_body();
    std::printf("%s/%s obs %zu act %zu eef %.3f %.3f %.3f hand quat %.3f %.3f %.3f %.3f zaxis %.2f %.2f %.2f\n",
                e.task.c_str(), e.robot.c_str(), obs.size(), env->spec().action_space.dim(), d->site_xpos[3 * s],
                d->site_xpos[3 * s + 1], d->site_xpos[3 * s + 2], q[0], q[1], q[2], q[3],
                d->xmat[9 * env->arm().hand_body() + 2], d->xmat[9 * env->arm().hand_body() + 5],
                d->xmat[9 * env->arm().hand_body() + 8]);
    if (e.task == "door") {
      std::printf("  handle %.3f %.3f %.3f\n", obs[3], obs[4], obs[5]);
    } else {
      std::printf("  centroid %.3f %.3f %.3f\n", obs[2], obs[3], obs[4]);
    }
    for (int c = 0; c < d->ncon; ++c) {
      std::printf("  contact %s - %s dist %.4f\n", mj_id2name(m, mjOBJ_GEOM, d->contact[c].geom1),
                  mj_id2name(m, mjOBJ_GEOM, d->contact[c].geom2), d->contact[c].dist);
    }
    double ret = 0;
    for (int t = 0; t < 40; ++t) {
      auto r = env->step(std::vector<double>(env->spec().action_space.dim(), 0.0));
      ret += r.reward;
      if (t == 39 || r.terminated) {
        std::printf("  after %d zero steps: eef %.3f %.3f %.3f reward %.4f term %d ncon %d\n", t + 1,
                    d->site_xpos[3 * s], d->site_xpos[3 * s + 1], d->site_xpos[3 * s + 2], r.reward,
                    r.terminated, d->ncon);
        break;
      }
    }
  }
}
