#include "qavatar_sim/tasks/door.hpp"

#include <algorithm>
#include <cmath>

namespace qavatar_sim {
namespace {

std::vector<std::string> door_object_names() {
  std::vector<std::string> names;
  for (const char* block : {"door_pos", "handle_pos", "door_to_eef_pos", "handle_to_eef_pos"}) {
    for (const char* c : {"_x", "_y", "_z"}) names.push_back(std::string(block) + c);
  }
  names.push_back("hinge_qpos");
  names.push_back("handle_qpos");
  return names;
}

}  // namespace

DoorEnv::DoorEnv(const RobotSpec& robot, const TaskConfig& config)
    : SimEnv("door", robot, config, "door_scene.xml", true, "grip_site", robot.mount_height_m,
             kBaseX_m, door_object_names()) {
  root_body_ = id(mjOBJ_BODY, "door_root");
  door_body_ = id(mjOBJ_BODY, "door");
  hinge_joint_ = id(mjOBJ_JOINT, "door_hinge");
  latch_joint_ = id(mjOBJ_JOINT, "latch");
  handle_site_ = id(mjOBJ_SITE, "handle");
  finish_spec();
  place_door(kRefX_m + 0.08, kRefY_m, -M_PI / 2);
}

int DoorEnv::hinge_qpos_address() const { return model_->jnt_qposadr[hinge_joint_]; }
int DoorEnv::latch_qpos_address() const { return model_->jnt_qposadr[latch_joint_]; }
int DoorEnv::latch_dof_address() const { return model_->jnt_dofadr[latch_joint_]; }

void DoorEnv::place_door(double x, double y, double yaw) {
  placement_ = {x, y, yaw};
  double* pos = model_->body_pos + 3 * root_body_;
  pos[0] = x;
  pos[1] = y;
  pos[2] = kRootZ_m;
  double* q = model_->body_quat + 4 * root_body_;
  q[0] = std::cos(0.5 * yaw);
  q[1] = 0.0;
  q[2] = 0.0;
  q[3] = std::sin(0.5 * yaw);
}

void DoorEnv::randomize(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> dx(0.07, 0.09), dy(-0.01, 0.01),
      yaw(-M_PI / 2 - 0.25, -M_PI / 2);
  const double x = kRefX_m + dx(rng);
  const double y = kRefY_m + dy(rng);
  place_door(x, y, yaw(rng));
}

Evaluation DoorEnv::evaluate() {
  const mjData* d = data_.get();
  Evaluation e;
  const double hinge = d->qpos[hinge_qpos_address()];
  const double handle = d->qpos[latch_qpos_address()];
  const double* hs = d->site_xpos + 3 * handle_site_;
  const double* gs = d->site_xpos + 3 * arm_->eef_site();
  const double dist =
      std::sqrt((hs[0] - gs[0]) * (hs[0] - gs[0]) + (hs[1] - gs[1]) * (hs[1] - gs[1]) +
                (hs[2] - gs[2]) * (hs[2] - gs[2]));
  const double reach = 0.25 * (1.0 - std::tanh(10.0 * dist));
  const double turn = std::clamp(0.25 * std::abs(handle) / (M_PI / 2), -0.25, 0.25);
  e.success = hinge > kSuccessHinge_rad;
  if (e.success) {
    e.reward = 1.0;
  } else if (config_.reward_shaping) {
    e.reward = reach + turn;
  }
  e.reward *= config_.reward_scale;
  e.metrics["reach_reward"] = reach;
  e.metrics["handle_reward"] = turn;
  e.metrics["hinge_qpos"] = hinge;
  e.metrics["handle_qpos"] = handle;
  e.metrics["handle_distance"] = dist;
  return e;
}

void DoorEnv::object_observation(double* out) const {
  const mjData* d = data_.get();
  const double* door = d->xpos + 3 * door_body_;
  const double* handle = d->site_xpos + 3 * handle_site_;
  const double* eef = d->site_xpos + 3 * arm_->eef_site();
  for (int k = 0; k < 3; ++k) {
    out[k] = door[k];
    out[3 + k] = handle[k];
    out[6 + k] = door[k] - eef[k];
    out[9 + k] = handle[k] - eef[k];
  }
  out[12] = d->qpos[hinge_qpos_address()];
  out[13] = d->qpos[latch_qpos_address()];
}

void DoorEnv::proprio_tail(double* out) const {
  const mjData* d = data_.get();
  const auto& qa = arm_->gripper_qpos_address();
  const auto& va = arm_->gripper_dof_address();
  for (size_t i = 0; i < qa.size(); ++i) out[i] = d->qpos[qa[i]];
  for (size_t i = 0; i < va.size(); ++i) out[qa.size() + i] = d->qvel[va[i]];
}

std::vector<std::string> DoorEnv::proprio_tail_names() const {
  std::vector<std::string> names;
  const size_t g = robot_.gripper.joints.size();
  for (size_t i = 0; i < g; ++i) names.push_back("gripper_qpos_" + std::to_string(i));
  for (size_t i = 0; i < g; ++i) names.push_back("gripper_qvel_" + std::to_string(i));
  return names;
}

}  // namespace qavatar_sim
