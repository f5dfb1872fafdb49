#pragma once

// Common part of the MuJoCo arm tasks: model loading, the arm, the 20 Hz control loop over
// 25 physics steps of 0.002 s, the proprio observation block, reset noise, horizon.
// Door and Wipe add their objects, object-state block, reward and success.
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "qavatar_core/env.hpp"
#include "qavatar_sim/arm.hpp"
#include "qavatar_sim/mujoco_handles.hpp"
#include "qavatar_sim/robots.hpp"
#include "qavatar_sim/tasks/task_config.hpp"

namespace qavatar_sim {

// What a task's evaluation of the current state yields.
struct Evaluation {
  double reward = 0.0;
  bool terminated = false;
  bool success = false;
  std::map<std::string, double> metrics;
};

class SimEnv : public qavatar_core::Env {
 public:
  static constexpr int kSubsteps = 25;              // physics steps per control period
  static constexpr double kTimestep_s = 0.002;      // physics step
  static constexpr double kControlPeriod_s = 0.05;  // 20 Hz
  // Version of the Door and Wipe tasks (EnvSpec::task_version). 1: the first re-creation
  // (door head-on in front of the arm); 2: Door composed as robosuite composes it, robosuite's
  // controller/gripper semantics, force-based Wipe contact, 0.91 m mounts (tag task-v2);
  // 3: robosuite v1.3.1 as the paper ran it (robosuite_v131.md): the default controller
  // (kp 0.03 x torque range, no velocity clip), its grippers, arms, mount, door_lock.xml,
  // wiping tool, physics options and observation timing.
  static constexpr int kTaskVersion = 3;

  ~SimEnv() override;

  const qavatar_core::EnvSpec& spec() const override { return spec_; }
  std::vector<double> reset(uint64_t seed) override;
  // A finite action of the right size is clipped to [-1, 1] and applied. A wrong-size or
  // non-finite action never throws: it is rejected, counted, and the step runs as hold()
  // (info.metrics["action_rejected"] = 1).
  qavatar_core::StepResult step(const std::vector<double>& action) override;
  // Watchdog step: zero joint velocity, gripper held where it is.
  qavatar_core::StepResult hold();

  bool valid_action(const std::vector<double>& action) const;
  uint64_t rejected_actions() const { return rejected_actions_; }
  // The action as applied in the last step ([act_dim], after clipping; zeros for the arm on hold).
  const std::vector<double>& applied_action() const { return applied_action_; }
  bool success_seen() const { return success_seen_; }

  // Inspection and test hooks. After editing qpos or the model call forward().
  mjModel* model() { return model_.get(); }
  mjData* data() { return data_.get(); }
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  MujocoArm& arm() { return *arm_; }
  const MujocoArm& arm() const { return *arm_; }
  const RobotSpec& robot() const { return robot_; }
  const TaskConfig& config() const { return config_; }
  void forward();
  std::vector<double> observation() const;
  // Evaluates the current state: reward, termination, success (may update task state, e.g.
  // mark wiped markers). step() calls it once after the physics.
  virtual Evaluation evaluate() = 0;
  // Physics only: `kSubsteps` x (mj_step1, control, mj_step2) with the current command; no
  // mj_forward after the last one (robosuite's observation timing, see sim_env.cpp).
  void physics_step();

 protected:
  // scene: "door_scene.xml" or "wipe_scene.xml"; eef_site: the site reported as eef_pos.
  SimEnv(const std::string& task, const RobotSpec& robot, const TaskConfig& config,
         const std::string& scene, bool with_gripper, const std::string& eef_site,
         double mount_height_m, double base_x_m, std::vector<std::string> object_names);

  // Task objects at reset (after the arm state is set, before mj_forward).
  virtual void randomize(std::mt19937_64& rng) = 0;
  // After the reset state is computed (mj_forward done).
  virtual void after_reset() {}
  // At the start of every control step, before its first substep (the command is set).
  virtual void before_control_step() {}
  // At the end of every control step, after evaluate() and the observation.
  virtual void after_control_step() {}
  // Object-state block, [object_dim].
  virtual void object_observation(double* out) const = 0;
  // Proprio tail after eef_quat: Door writes gripper qpos/qvel, Wipe the contact flag.
  virtual void proprio_tail(double* out) const = 0;
  virtual std::vector<std::string> proprio_tail_names() const = 0;
  // Called by derived constructors once the model exists.
  void finish_spec();
  int id(int type, const std::string& name) const;  // mj_name2id or ConfigError

  RobotSpec robot_;
  TaskConfig config_;
  qavatar_core::EnvSpec spec_;
  ModelPtr model_;
  DataPtr data_;
  std::unique_ptr<MujocoArm> arm_;
  std::vector<std::string> object_names_;  // [object_dim]

 private:
  qavatar_core::StepResult finish_step();
  qavatar_core::StepResult hold_impl_rejected();

  std::vector<double> applied_action_;  // [act_dim]
  uint64_t rejected_actions_ = 0;
  int elapsed_steps_ = 0;
  bool success_seen_ = false;
};

}  // namespace qavatar_sim
