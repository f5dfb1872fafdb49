#pragma once

// Wipe: wipe 100 dirt markers off a table with robosuite's wiping tool (robosuite_v131.md
// section 6). Observation = object state (8) then proprio with a contact flag; action = n joint
// velocities.
#include <array>

#include "qavatar_sim/tasks/sim_env.hpp"

namespace qavatar_sim {

class WipeEnv : public SimEnv {
 public:
  static constexpr int kMarkers = 100;
  static constexpr double kBaseX_m = -0.41;
  static constexpr double kTableX_m = 0.15, kTableTop_m = 0.9;
  static constexpr double kTableHalfX_m = 0.25, kTableHalfY_m = 0.4;
  static constexpr double kMarkerStep_m = 0.005;
  static constexpr double kWipeDepth_m = 0.02;  // marker centre (0, 0.02) above the tool's face
  static constexpr double kJointLimitMargin_rad = 0.1;
  static constexpr double kUnitWipedReward = 50.0, kTaskCompleteReward = 25.5;
  static constexpr double kArmPenalty = -10.0;
  static constexpr double kContactForce_n = 1.0;   // |F - bias| above this is "contact"
  static constexpr double kPressureForce_n = 0.5;  // raw |F| above this earns the pressing term
  static constexpr double kMaxForce_n = 60.0;      // raw |F| above this is penalised

  WipeEnv(const RobotSpec& robot, const TaskConfig& config);

  // Robosuite's Wipe reward (robosuite_v131.md section 6); metrics: "reward_unscaled",
  // "new_wiped", "wiped", "arm_contact", "joint_limit", "contacts" (the whole scene's),
  // "force_n" (raw |F| at the start of the step), "force_reward".
  Evaluation evaluate() override;

  // The reward multiplier H / (100*50 + H*(0.01 + 25.5)) * reward_scale.
  double reward_factor() const;
  int wiped_count() const;
  bool wiped(int i) const { return wiped_[i]; }
  const std::array<double, 3>& marker(int i) const { return markers_[i]; }  // world centre, m
  // Test hook: moves marker i (world centre) and marks it unwiped (call forward() to render it).
  void set_marker(int i, const std::array<double, 3>& world);
  bool tool_in_contact() const;  // geometric: the tool touches anything
  // The `contact` observation: |F - bias| > 1 N, F the tool's force sensor now; the bias is 0
  // until the first control step's reward and observation are done, then that step's F.
  bool force_contact() const;
  // World centre of the tool's contact face (the four corner spheres' centre) and its unit
  // normal n = (c1 - c2) x (c4 - c2), pointing from the face toward the hand.
  void pad_face(double centre[3], double normal[3]) const;
  // Raw |F| read at the start of the last control step (what the force terms use).
  double step_start_force() const { return step_start_force_; }

 protected:
  void randomize(std::mt19937_64& rng) override;
  void after_reset() override;
  void before_control_step() override;
  void after_control_step() override;
  void object_observation(double* out) const override;
  void proprio_tail(double* out) const override;
  std::vector<std::string> proprio_tail_names() const override;

 private:
  enum GeomRole : unsigned char { kOther = 0, kArm = 1, kTool = 2 };
  struct ContactSummary {
    int tool = 0;      // contacts involving the tool
    bool arm = false;  // any arm-link contact
  };
  bool inside_face(const double normal[3], const std::array<double, 3>& marker) const;
  ContactSummary contacts() const;
  void show_marker(int i, bool visible);
  // Centroid and spread (max distance to the centroid) of unwiped markers; false when none.
  bool unwiped_stats(double centroid[3], double* radius) const;
  // evaluate()'s parts: an arm joint within kJointLimitMargin_rad of its range's ends; the
  // markers the pad newly covers (marked wiped, hidden; how many); the shaped force reward.
  bool near_joint_limit() const;
  int wipe_covered_markers();
  double force_reward(double force, int ncon) const;

  std::array<int, 4> corner_geom_{};  // robosuite's wiping_corner1..4
  int force_sensor_adr_;
  std::array<int, kMarkers> marker_mocap_{};  // mocap index of each marker body
  int first_marker_geom_;
  std::vector<unsigned char> geom_role_;  // [ngeom]
  std::array<std::array<double, 3>, kMarkers> markers_{};
  std::array<bool, kMarkers> wiped_{};
  std::array<double, 3> force_bias_{};  // N; 0 until the first control step has ended
  bool force_bias_pending_ = true;      // set at reset; the first step's end takes the bias
  double step_start_force_ = 0.0;       // raw |F| at the start of the current control step
};

}  // namespace qavatar_sim
