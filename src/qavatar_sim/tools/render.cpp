// `qavatar render --task T --robot R --out DIR [--steps N] [--seed S] [--width W] [--height H]`
// Renders the scene after reset (and, with --steps N, a short rollout of N steps with small
// random actions) offscreen to PNG: DIR/<task>_<robot>.png, DIR/<task>_<robot>_NNNN.png.
// Needs an X display for the OpenGL context; on a headless machine run it under xvfb-run -a.
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>

#include "png_writer.hpp"
#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/registry.hpp"

namespace qs = qavatar_sim;

namespace {

struct Options {
  std::string task, robot, out;
  int steps = 0;
  uint64_t seed = 0;
  int width = 960, height = 720;
};

const char* kUsage =
    "usage: qavatar render --task door|wipe --robot panda|ur5e --out DIR [--steps N] [--seed S]\n"
    "                      [--width W] [--height H]\n"
    "Renders the scene after reset to DIR/<task>_<robot>.png, and with --steps N a rollout of N\n"
    "steps with small random actions to DIR/<task>_<robot>_NNNN.png. Offscreen OpenGL through\n"
    "GLFW: needs a display; headless, run: xvfb-run -a qavatar render ...\n";

int parse_int(const std::string& flag, const std::string& v, int lo, int hi) {
  try {
    size_t used = 0;
    const long x = std::stol(v, &used);
    if (used == v.size() && x >= lo && x <= hi) return static_cast<int>(x);
  } catch (const std::exception&) {
  }
  throw qavatar_msgs::ConfigError(flag + " '" + v + "' must be an integer in " +
                                  std::to_string(lo) + ".." + std::to_string(hi));
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw qavatar_msgs::ConfigError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--task")
      o.task = value();
    else if (a == "--robot")
      o.robot = value();
    else if (a == "--out")
      o.out = value();
    else if (a == "--steps")
      o.steps = parse_int(a, value(), 0, 10000);
    else if (a == "--seed")
      o.seed = static_cast<uint64_t>(parse_int(a, value(), 0, 1 << 30));
    else if (a == "--width")
      o.width = parse_int(a, value(), 16, 1280);
    else if (a == "--height")
      o.height = parse_int(a, value(), 16, 960);
    else
      throw qavatar_msgs::ConfigError("unknown argument '" + a + "' (try --help)");
  }
  if (o.task.empty() || o.robot.empty() || o.out.empty()) {
    throw qavatar_msgs::ConfigError("--task, --robot and --out are required (try --help)");
  }
  return o;
}

void set_camera(const std::string& task, mjvCamera* cam) {
  mjv_defaultCamera(cam);
  cam->type = mjCAMERA_FREE;
  if (task == "door") {
    cam->lookat[0] = -0.25;
    cam->lookat[1] = -0.2;
    cam->lookat[2] = 0.9;
    cam->distance = 2.1;
    cam->azimuth = 295;
    cam->elevation = -22;
  } else {
    cam->lookat[0] = -0.05;
    cam->lookat[1] = 0.0;
    cam->lookat[2] = 0.9;
    cam->distance = 2.0;
    cam->azimuth = 210;
    cam->elevation = -28;
  }
}

// An offscreen MuJoCo renderer on a hidden GLFW window: each save() renders the env's current
// state and writes <out>/<name> as a PNG.
class OffscreenRenderer {
 public:
  OffscreenRenderer(qs::SimEnv& env, const Options& o) : env_(env), out_(o.out) {
    if (!glfwInit()) {
      throw std::runtime_error("cannot initialise GLFW (no display?): run under xvfb-run -a");
    }
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    window_ = glfwCreateWindow(64, 64, "qavatar render", nullptr, nullptr);
    if (window_ == nullptr) {
      glfwTerminate();
      throw std::runtime_error("cannot create an OpenGL context: run under xvfb-run -a");
    }
    glfwMakeContextCurrent(window_);
    mjModel* m = env.model();
    width_ = std::min(o.width, m->vis.global.offwidth);
    height_ = std::min(o.height, m->vis.global.offheight);
    mjv_defaultScene(&scene_);
    mjv_defaultOption(&opt_);
    mjr_defaultContext(&con_);
    mjv_makeScene(m, &scene_, 2000);
    mjr_makeContext(m, &con_, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    set_camera(o.task, &cam_);
    opt_.sitegroup[2] = 1;  // grip and handle sites
    pixels_.resize(3 * width_ * height_);
    flipped_.resize(pixels_.size());
  }
  ~OffscreenRenderer() {
    mjr_freeContext(&con_);
    mjv_freeScene(&scene_);
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  void save(const std::string& name) {
    const mjrRect viewport = {0, 0, width_, height_};
    mjv_updateScene(env_.model(), env_.data(), &opt_, nullptr, &cam_, mjCAT_ALL, &scene_);
    mjr_render(viewport, &scene_, &con_);
    mjr_readPixels(pixels_.data(), nullptr, viewport, &con_);
    for (int y = 0; y < height_; ++y) {  // OpenGL rows are bottom-up
      std::memcpy(&flipped_[3 * width_ * y], &pixels_[3 * width_ * (height_ - 1 - y)], 3 * width_);
    }
    const std::string path = (std::filesystem::path(out_) / name).string();
    qs::write_png(path, width_, height_, flipped_);
    std::cout << path << "\n";
  }

 private:
  qs::SimEnv& env_;
  std::string out_;
  GLFWwindow* window_ = nullptr;
  int width_ = 0, height_ = 0;
  mjvScene scene_;
  mjvOption opt_;
  mjvCamera cam_;
  mjrContext con_;
  std::vector<uint8_t> pixels_, flipped_;
};

}  // namespace

int main(int argc, char** argv) {
  return qavatar_msgs::guarded_main("qavatar render", [&] {
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
        std::cout << kUsage;
        return 0;
      }
    }
    const Options o = parse(argc, argv);
    auto env = qs::make_env(o.task, o.robot);  // ConfigError for unknown names / bad models
    std::filesystem::create_directories(o.out);
    OffscreenRenderer renderer(*env, o);
    env->reset(o.seed);
    const std::string stem = o.task + "_" + o.robot;
    renderer.save(stem + ".png");
    std::mt19937_64 rng(o.seed);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    std::vector<double> a(env->spec().action_space.dim());
    for (int t = 1; t <= o.steps; ++t) {
      for (auto& x : a) x = u(rng);
      const auto r = env->step(a);
      char name[64];
      std::snprintf(name, sizeof name, "%s_%04d.png", stem.c_str(), t);
      renderer.save(name);
      if (r.terminated || r.truncated) break;
    }
    return 0;
  });
}
