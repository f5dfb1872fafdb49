#pragma once

// Door: open a latched door (tasks_and_robots.md section 4). Observation = object state (14)
// then proprio with gripper qpos/qvel; action = n joint velocities + 1 gripper command.
#include "qavatar_sim/tasks/sim_env.hpp"

namespace qavatar_sim {

class DoorEnv : public SimEnv {
 public:
  static constexpr double kBaseX_m = -0.56;  // arm base, facing +x
  static constexpr double kSuccessHinge_rad = 0.3;
  // Door placement (robosuite's sampler): the table's top centre (-0.2, -0.35, 0.8) plus
  // x U[0.07, 0.09], y U[-0.01, 0.01], yaw U[-pi/2 - 0.25, -pi/2], applied to the object's
  // root, whose bottom (0.3 below it) stands on the table top.
  static constexpr double kRefX_m = -0.2, kRefY_m = -0.35, kRootZ_m = 1.1;

  DoorEnv(const RobotSpec& robot, const TaskConfig& config);

  // reward = 1 on success (hinge > 0.3), else reach + handle terms (metrics "reach_reward",
  // "handle_reward", "hinge_qpos", "handle_qpos", "handle_distance"). Never terminates.
  Evaluation evaluate() override;

  // Test hooks: the door root's world placement (x, y, yaw about z) and the joint addresses.
  void place_door(double x, double y, double yaw);
  std::array<double, 3> door_placement() const { return placement_; }  // x, y, yaw
  int hinge_qpos_address() const;
  int latch_qpos_address() const;
  int latch_dof_address() const;
  int door_body() const { return door_body_; }

 protected:
  void randomize(std::mt19937_64& rng) override;
  void object_observation(double* out) const override;
  void proprio_tail(double* out) const override;
  std::vector<std::string> proprio_tail_names() const override;

 private:
  int root_body_, door_body_, hinge_joint_, latch_joint_, handle_site_;
  std::array<double, 3> placement_{};
};

}  // namespace qavatar_sim
