#pragma once

// The simulator's arm: ArmInterface (arm_interface.hpp) on a MuJoCo model.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "qavatar_sim/arm_interface.hpp"
#include "qavatar_sim/controllers/gripper_controller.hpp"
#include "qavatar_sim/controllers/joint_velocity_controller.hpp"
#include "qavatar_sim/mujoco_handles.hpp"
#include "qavatar_sim/robots.hpp"

namespace qavatar_sim {

// MuJoCo implementation. Borrows the model and data (the task owns them). Per control period
// the caller does write() (or hold()), then for each physics step:
//   mj_step1(m, d); arm.apply_control(); mj_step2(m, d);
class MujocoArm : public ArmInterface {
 public:
  static constexpr double kMaxJointVelocity = kActionVelocityScale;  // rad/s

  // eef_site: the site reported as eef_position ("grip_site" or "wipe_site"); controller: see
  // JointVelocityController (robosuite's by default).
  MujocoArm(const mjModel* model, mjData* data, RobotSpec spec, bool with_gripper,
            std::string eef_site, ArmController controller = ArmController::kRobosuite);

  ReturnType on_configure() override;
  ReturnType on_activate() override;
  ReturnType on_deactivate() override;
  ReturnType read(ArmState* state) override;
  ReturnType write(const ArmCommand& command) override;
  void hold() override;
  const std::vector<std::string>& joint_names() const override { return spec_.joints; }
  const std::string& last_error() const override { return error_; }

  // Physics-step hook (between mj_step1 and mj_step2): controllers -> d->ctrl. Real-time path.
  void apply_control();

  size_t dof() const { return spec_.joints.size(); }
  size_t gripper_dof() const { return with_gripper_ ? spec_.gripper.joints.size() : 0; }
  bool has_gripper() const { return with_gripper_; }
  bool active() const { return active_; }
  const RobotSpec& spec() const { return spec_; }
  const JointVelocityController& velocity_controller() const { return *velocity_; }
  const GripperController* gripper_controller() const { return gripper_.get(); }
  // Model indices, valid after on_configure.
  const std::vector<int>& qpos_address() const { return qpos_adr_; }                  // [n]
  const std::vector<int>& dof_address() const { return dof_adr_; }                    // [n]
  const std::vector<int>& gripper_qpos_address() const { return gripper_qpos_adr_; }  // [g]
  const std::vector<int>& gripper_dof_address() const { return gripper_dof_adr_; }    // [g]
  const std::vector<int>& joint_ids() const { return joint_id_; }                     // [n]
  int hand_body() const { return hand_body_; }
  int eef_site() const { return eef_site_id_; }
  // Bodies of the arm proper (base to hand/flange), not the gripper or tool.
  const std::vector<int>& arm_bodies() const { return arm_bodies_; }

 private:
  ReturnType fail(const std::string& message);
  // on_configure's steps: each binds its part of the model and returns what is wrong ("" when
  // nothing): the arm's joints and actuators (their control ranges into `tmin`, `tmax`), the
  // gripper's, and the hand, end-effector site and arm bodies.
  std::string bind_joints(std::vector<double>* tmin, std::vector<double>* tmax);
  std::string bind_gripper();
  std::string bind_bodies();

  const mjModel* m_;
  mjData* d_;
  RobotSpec spec_;
  bool with_gripper_;
  std::string eef_site_name_;
  ArmController controller_;
  std::string error_;
  bool configured_ = false;
  bool active_ = false;

  std::vector<int> joint_id_, qpos_adr_, dof_adr_, actuator_id_;  // [n]
  std::vector<int> gripper_qpos_adr_, gripper_dof_adr_;           // [g]
  std::vector<int> gripper_actuator_id_;
  std::vector<int> arm_bodies_;
  int hand_body_ = -1;
  int eef_site_id_ = -1;
  std::unique_ptr<JointVelocityController> velocity_;
  std::unique_ptr<GripperController> gripper_;
  std::vector<double> qvel_, bias_, torque_, target_;  // [n] scratch, preallocated
};

}  // namespace qavatar_sim
