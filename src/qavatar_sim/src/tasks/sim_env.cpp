#include "qavatar_sim/tasks/sim_env.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_sim/scene.hpp"

namespace qavatar_sim {
namespace {

std::string vec3(double x, double y, double z) {
  std::ostringstream s;
  s.precision(17);
  s << x << ' ' << y << ' ' << z;
  return s.str();
}

}  // namespace

SimEnv::SimEnv(const std::string& task, const RobotSpec& robot, const TaskConfig& config,
               const std::string& scene, bool with_gripper, const std::string& eef_site,
               double mount_height_m, double base_x_m, std::vector<std::string> object_names)
    : robot_(robot), config_(config), object_names_(std::move(object_names)) {
  if (config.gripper_model == PartModel::kVersion2) robot_.gripper = version2_gripper(robot.name);
  const bool v2_contact = config.contact_model == PartModel::kVersion2;
  spec_.task = task;
  spec_.robot = robot.name;
  spec_.horizon = config.horizon;
  spec_.control_period_s = kControlPeriod_s;
  spec_.gamma = 0.9;
  spec_.task_version = kTaskVersion;
  const std::string dir = config.models_dir.empty() ? default_models_dir() : config.models_dir;
  const std::map<std::string, std::string> vars = {
      {"robot", robot.name},
      {"arm_file", robot.arm_file},
      {"eef_bodies", "<include file=\"" +
                         std::string(with_gripper ? robot_.gripper.bodies_file : "wipe_pad.xml") +
                         "\"/>"},
      {"eef_extras", with_gripper ? robot_.gripper.extras_file : "wipe_pad_sensors.xml"},
      {"base_pos", vec3(base_x_m, 0.0, mount_height_m)},
      {"door_file", config.door_model == PartModel::kVersion2 ? "v2/door.xml" : "door.xml"},
      // robosuite's options (robosuite_v131.md section 1) or task version 2's
      {"cone", v2_contact ? "pyramidal" : "elliptic"},
      {"impratio", v2_contact ? "1" : "20"},
      {"density", v2_contact ? "0" : "1.2"},
      {"viscosity", v2_contact ? "0" : "0.00002"},
      {"robot_conaffinity", v2_contact ? "1" : "3"},
  };
  model_ = load_scene(dir, scene, vars);
  if (std::abs(model_->opt.timestep - kTimestep_s) > 1e-12) {
    throw qavatar_msgs::ConfigError("scene '" + scene + "': expected timestep " +
                                    std::to_string(kTimestep_s));
  }
  data_.reset(mj_makeData(model_.get()));
  arm_ = std::make_unique<MujocoArm>(model_.get(), data_.get(), robot_, with_gripper, eef_site,
                                     config.arm_controller);
  if (arm_->on_configure() != ReturnType::kOk) {
    throw qavatar_msgs::ConfigError("scene '" + scene + "' for robot '" + robot.name +
                                    "': " + arm_->last_error());
  }
}

SimEnv::~SimEnv() = default;

int SimEnv::id(int type, const std::string& name) const {
  const int i = mj_name2id(model_.get(), type, name.c_str());
  if (i < 0) {
    throw qavatar_msgs::ConfigError("scene for " + spec_.task + "/" + spec_.robot + ": expected '" +
                                    name + "' in the model, found none");
  }
  return i;
}

void SimEnv::finish_spec() {
  const double inf = std::numeric_limits<double>::infinity();
  auto& o = spec_.observation_space;
  auto add = [&o](const std::string& name, double lo, double hi) {
    o.names.push_back(name);
    o.low.push_back(lo);
    o.high.push_back(hi);
  };
  for (const auto& n : object_names_) add(n, -inf, inf);
  const size_t n = arm_->dof();
  for (size_t i = 0; i < n; ++i) add("joint_pos_cos_" + std::to_string(i), -1, 1);
  for (size_t i = 0; i < n; ++i) add("joint_pos_sin_" + std::to_string(i), -1, 1);
  for (size_t i = 0; i < n; ++i) add("joint_vel_" + std::to_string(i), -inf, inf);
  for (const char* c : {"x", "y", "z"}) add(std::string("eef_pos_") + c, -inf, inf);
  for (const char* c : {"x", "y", "z", "w"}) add(std::string("eef_quat_") + c, -1, 1);
  for (const auto& name : proprio_tail_names()) {
    add(name, name == "contact" ? 0.0 : -inf, name == "contact" ? 1.0 : inf);
  }
  auto& a = spec_.action_space;
  for (size_t i = 0; i < n; ++i) {
    a.names.push_back("joint_vel_" + std::to_string(i));
    a.low.push_back(-1);
    a.high.push_back(1);
  }
  if (arm_->has_gripper()) {
    a.names.push_back("gripper");
    a.low.push_back(-1);
    a.high.push_back(1);
  }
  applied_action_.assign(a.dim(), 0.0);
}

void SimEnv::forward() { mj_forward(model_.get(), data_.get()); }

std::vector<double> SimEnv::reset(uint64_t seed) {
  std::mt19937_64 rng(seed);
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  // (sigma must be > 0 for std::normal_distribution; 0 means no noise and draws nothing)
  std::normal_distribution<double> noise(0.0, std::max(config_.initial_noise_rad, 1e-12));
  const auto& qadr = arm_->qpos_address();
  for (size_t i = 0; i < arm_->dof(); ++i) {
    const double q = robot_.rest_pose[i] + (config_.initial_noise_rad > 0 ? noise(rng) : 0.0);
    d->qpos[qadr[i]] = q;
  }
  const auto& gadr = arm_->gripper_qpos_address();
  // robosuite's initial gripper qpos (no noise); the command starts at c = 0 (on_activate).
  for (size_t i = 0; i < gadr.size(); ++i) d->qpos[gadr[i]] = robot_.gripper.initial_qpos[i];
  randomize(rng);
  mj_forward(m, d);
  arm_->on_activate();
  std::fill(applied_action_.begin(), applied_action_.end(), 0.0);
  elapsed_steps_ = 0;
  success_seen_ = false;
  after_reset();
  return observation();
}

bool SimEnv::valid_action(const std::vector<double>& action) const {
  if (action.size() != spec_.action_space.dim()) return false;
  return std::all_of(action.begin(), action.end(), [](double v) { return std::isfinite(v); });
}

void SimEnv::physics_step() {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int k = 0; k < kSubsteps; ++k) {
    mj_step1(m, d);
    arm_->apply_control();
    mj_step2(m, d);
  }
  // No mj_forward after the last substep, as in robosuite: qpos and qvel are the integrated
  // ones, while positions, contacts and sensors are from the last substep's mj_step1/mj_step2,
  // one 2 ms substep behind (what robosuite's observations and rewards read).
}

qavatar_core::StepResult SimEnv::step(const std::vector<double>& action) {
  if (!valid_action(action)) {
    ++rejected_actions_;
    return hold_impl_rejected();
  }
  const size_t n = arm_->dof();
  for (size_t i = 0; i < action.size(); ++i) applied_action_[i] = std::clamp(action[i], -1.0, 1.0);
  ArmCommand cmd;
  cmd.joint_velocity.resize(n);
  for (size_t i = 0; i < n; ++i)
    cmd.joint_velocity[i] = MujocoArm::kMaxJointVelocity * applied_action_[i];
  if (arm_->has_gripper()) cmd.gripper = applied_action_[n];
  arm_->write(cmd);
  before_control_step();
  physics_step();
  return finish_step();
}

qavatar_core::StepResult SimEnv::hold() {
  arm_->hold();
  const size_t n = arm_->dof();
  for (size_t i = 0; i < n; ++i) applied_action_[i] = 0.0;
  if (arm_->has_gripper()) applied_action_[n] = 0.0;
  before_control_step();
  physics_step();
  return finish_step();
}

qavatar_core::StepResult SimEnv::hold_impl_rejected() {
  auto r = hold();
  r.info.metrics["action_rejected"] = 1.0;
  return r;
}

qavatar_core::StepResult SimEnv::finish_step() {
  ++elapsed_steps_;
  // robosuite samples the observables after the last substep, before the reward: what the
  // reward changes (Wipe's wiped markers) shows in the next step's observation.
  qavatar_core::StepResult r;
  r.observation = observation();
  Evaluation e = evaluate();
  r.reward = e.reward;
  r.truncated = elapsed_steps_ >= spec_.horizon;
  r.terminated = e.terminated || (r.truncated && config_.horizon_is_terminal);
  r.info.success = e.success;
  r.info.metrics = std::move(e.metrics);
  success_seen_ = success_seen_ || e.success;
  after_control_step();
  for (double v : r.observation) {
    if (!std::isfinite(v)) {  // diverged physics: end the episode rather than feed NaNs on
      r.terminated = true;
      r.info.metrics["sim_diverged"] = 1.0;
      break;
    }
  }
  return r;
}

std::vector<double> SimEnv::observation() const {
  std::vector<double> obs(spec_.observation_space.dim(), 0.0);
  const mjData* d = data_.get();
  object_observation(obs.data());
  double* p = obs.data() + object_names_.size();
  const size_t n = arm_->dof();
  const auto& qadr = arm_->qpos_address();
  const auto& vadr = arm_->dof_address();
  for (size_t i = 0; i < n; ++i) p[i] = std::cos(d->qpos[qadr[i]]);
  for (size_t i = 0; i < n; ++i) p[n + i] = std::sin(d->qpos[qadr[i]]);
  for (size_t i = 0; i < n; ++i) p[2 * n + i] = d->qvel[vadr[i]];
  p += 3 * n;
  const int site = arm_->eef_site();
  for (int k = 0; k < 3; ++k) p[k] = d->site_xpos[3 * site + k];
  const double* q = d->xquat + 4 * arm_->hand_body();  // (w, x, y, z) -> (x, y, z, w)
  p[3] = q[1];
  p[4] = q[2];
  p[5] = q[3];
  p[6] = q[0];
  proprio_tail(p + 7);
  return obs;
}

}  // namespace qavatar_sim
