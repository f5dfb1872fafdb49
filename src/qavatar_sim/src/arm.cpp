#include "qavatar_sim/arm.hpp"

#include <algorithm>
#include <cmath>

namespace qavatar_sim {

MujocoArm::MujocoArm(const mjModel* model, mjData* data, RobotSpec spec, bool with_gripper,
                     std::string eef_site, ArmController controller)
    : m_(model),
      d_(data),
      spec_(std::move(spec)),
      with_gripper_(with_gripper),
      eef_site_name_(std::move(eef_site)),
      controller_(controller) {}

ReturnType MujocoArm::fail(const std::string& message) {
  error_ = message;
  return ReturnType::kError;
}

ReturnType MujocoArm::on_configure() {
  const size_t n = spec_.joints.size();
  if (spec_.actuators.size() != n || spec_.rest_pose.size() != n) {
    return fail("robot '" + spec_.name + "': expected " + std::to_string(n) +
                " actuators and rest angles, found " + std::to_string(spec_.actuators.size()) +
                " and " + std::to_string(spec_.rest_pose.size()));
  }
  std::vector<double> tmin, tmax;
  std::string why = bind_joints(&tmin, &tmax);
  if (why.empty()) why = bind_gripper();
  if (why.empty()) why = bind_bodies();
  if (!why.empty()) return fail(why);
  velocity_ = std::make_unique<JointVelocityController>(tmin, tmax, kMaxJointVelocity, controller_);
  qvel_.assign(n, 0.0);
  bias_.assign(n, 0.0);
  torque_.assign(n, 0.0);
  target_.assign(n, 0.0);
  configured_ = true;
  return ReturnType::kOk;
}

std::string MujocoArm::bind_joints(std::vector<double>* tmin, std::vector<double>* tmax) {
  const size_t n = spec_.joints.size();
  joint_id_.clear();
  qpos_adr_.clear();
  dof_adr_.clear();
  actuator_id_.clear();
  for (size_t i = 0; i < n; ++i) {
    const int j = mj_name2id(m_, mjOBJ_JOINT, spec_.joints[i].c_str());
    if (j < 0) return "expected joint '" + spec_.joints[i] + "' in the model, found none";
    if (m_->jnt_type[j] != mjJNT_HINGE)
      return "expected joint '" + spec_.joints[i] + "' to be a hinge";
    const int a = mj_name2id(m_, mjOBJ_ACTUATOR, spec_.actuators[i].c_str());
    if (a < 0) return "expected actuator '" + spec_.actuators[i] + "' in the model, found none";
    if (m_->actuator_trnid[2 * a] != j) {
      return "expected actuator '" + spec_.actuators[i] + "' to drive joint '" + spec_.joints[i] +
             "'";
    }
    if (!m_->actuator_ctrllimited[a])
      return "expected actuator '" + spec_.actuators[i] + "' to be ctrllimited";
    joint_id_.push_back(j);
    qpos_adr_.push_back(m_->jnt_qposadr[j]);
    dof_adr_.push_back(m_->jnt_dofadr[j]);
    actuator_id_.push_back(a);
    tmin->push_back(m_->actuator_ctrlrange[2 * a]);
    tmax->push_back(m_->actuator_ctrlrange[2 * a + 1]);
  }
  return "";
}

std::string MujocoArm::bind_gripper() {
  gripper_qpos_adr_.clear();
  gripper_dof_adr_.clear();
  gripper_actuator_id_.clear();
  if (with_gripper_) {
    for (const auto& name : spec_.gripper.joints) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
      if (j < 0) return "expected gripper joint '" + name + "' in the model, found none";
      gripper_qpos_adr_.push_back(m_->jnt_qposadr[j]);
      gripper_dof_adr_.push_back(m_->jnt_dofadr[j]);
    }
    for (const auto& name : spec_.gripper.actuators) {
      const int a = mj_name2id(m_, mjOBJ_ACTUATOR, name.c_str());
      if (a < 0) return "expected gripper actuator '" + name + "' in the model, found none";
      gripper_actuator_id_.push_back(a);
    }
    if (spec_.gripper.open_ctrl.size() != gripper_actuator_id_.size() ||
        spec_.gripper.closed_ctrl.size() != gripper_actuator_id_.size()) {
      return "robot '" + spec_.name + "': expected open/closed setpoints for " +
             std::to_string(gripper_actuator_id_.size()) + " gripper actuators";
    }
    gripper_ = std::make_unique<GripperController>();
  }
  return "";
}

std::string MujocoArm::bind_bodies() {
  hand_body_ = mj_name2id(m_, mjOBJ_BODY, spec_.hand_body.c_str());
  if (hand_body_ < 0) return "expected body '" + spec_.hand_body + "' in the model, found none";
  eef_site_id_ = mj_name2id(m_, mjOBJ_SITE, eef_site_name_.c_str());
  if (eef_site_id_ < 0) return "expected site '" + eef_site_name_ + "' in the model, found none";
  const int base = mj_name2id(m_, mjOBJ_BODY, spec_.base_body.c_str());
  if (base < 0) return "expected body '" + spec_.base_body + "' in the model, found none";
  // Arm bodies: the chain from the hand up to the base.
  arm_bodies_.clear();
  for (int b = hand_body_; b > 0; b = m_->body_parentid[b]) {
    arm_bodies_.push_back(b);
    if (b == base) break;
  }
  if (arm_bodies_.back() != base)
    return "expected body '" + spec_.hand_body + "' below '" + spec_.base_body + "'";
  return "";
}

ReturnType MujocoArm::on_activate() {
  if (!configured_) return fail("activate before configure");
  velocity_->reset();
  if (gripper_) gripper_->reset();
  std::fill(torque_.begin(), torque_.end(), 0.0);
  active_ = true;
  return ReturnType::kOk;
}

ReturnType MujocoArm::on_deactivate() {
  hold();
  active_ = false;
  return ReturnType::kOk;
}

ReturnType MujocoArm::read(ArmState* s) {
  if (!configured_) return fail("read before configure");
  const size_t n = dof();
  s->position.resize(n);
  s->velocity.resize(n);
  s->effort.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s->position[i] = d_->qpos[qpos_adr_[i]];
    s->velocity[i] = d_->qvel[dof_adr_[i]];
    s->effort[i] = d_->ctrl[actuator_id_[i]];
  }
  const size_t g = gripper_dof();
  s->gripper_position.resize(g);
  s->gripper_velocity.resize(g);
  for (size_t i = 0; i < g; ++i) {
    s->gripper_position[i] = d_->qpos[gripper_qpos_adr_[i]];
    s->gripper_velocity[i] = d_->qvel[gripper_dof_adr_[i]];
  }
  for (int k = 0; k < 3; ++k) s->eef_position[k] = d_->site_xpos[3 * eef_site_id_ + k];
  for (int k = 0; k < 4; ++k) s->eef_orientation[k] = d_->xquat[4 * hand_body_ + k];
  return ReturnType::kOk;
}

ReturnType MujocoArm::write(const ArmCommand& c) {
  if (!active_) return fail("write while not active");
  if (c.joint_velocity.size() != dof()) {
    hold();
    return fail("expected " + std::to_string(dof()) + " joint velocities, found " +
                std::to_string(c.joint_velocity.size()));
  }
  for (size_t i = 0; i < dof(); ++i) {
    const double v = c.joint_velocity[i];
    if (!std::isfinite(v)) {
      hold();
      return fail("non-finite joint velocity command");
    }
    target_[i] = std::clamp(v, -kMaxJointVelocity, kMaxJointVelocity);
  }
  velocity_->set_target(target_.data());
  if (gripper_ && std::isfinite(c.gripper)) gripper_->set_command(c.gripper);
  return ReturnType::kOk;
}

void MujocoArm::hold() {
  std::fill(target_.begin(), target_.end(), 0.0);
  if (velocity_) velocity_->set_target(target_.data());
  if (gripper_) gripper_->set_command(0.0);  // sign 0: the fingers stay where they are
}

void MujocoArm::apply_control() {
  const size_t n = dof();
  for (size_t i = 0; i < n; ++i) {
    qvel_[i] = d_->qvel[dof_adr_[i]];
    bias_[i] = d_->qfrc_bias[dof_adr_[i]];
  }
  velocity_->update(qvel_.data(), bias_.data(), torque_.data());
  for (size_t i = 0; i < n; ++i) d_->ctrl[actuator_id_[i]] = torque_[i];
  if (gripper_) {
    gripper_->tick();  // robosuite moves the gripper command at every physics step
    for (size_t k = 0; k < gripper_actuator_id_.size(); ++k) {
      d_->ctrl[gripper_actuator_id_[k]] =
          gripper_->servo_setpoint(spec_.gripper.open_ctrl[k], spec_.gripper.closed_ctrl[k]);
    }
  }
}

}  // namespace qavatar_sim
