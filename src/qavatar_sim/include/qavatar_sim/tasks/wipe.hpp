#pragma once

// Wipe: wipe 100 dirt markers off a table with a flat pad (tasks_and_robots.md section 5).
// Observation = object state (8) then proprio with a contact flag; action = n joint velocities.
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
  static constexpr double kMarkerHalfHeight_m = 0.0015;  // marker centre above the table top
  static constexpr double kWipeDepth_m = 0.02;           // marker centre 0..0.02 above the pad face
  static constexpr double kJointLimitMargin_rad = 0.1;
  static constexpr double kUnitWipedReward = 50.0, kTaskCompleteReward = 25.5;
  static constexpr double kArmPenalty = -10.0;
  static constexpr double kContactForce_n = 1.0;  // |tool force - bias| above this is "contact"

  WipeEnv(const RobotSpec& robot, const TaskConfig& config);

  // Robosuite's Wipe reward (see tasks_and_robots.md 5); metrics: "reward_unscaled",
  // "new_wiped", "wiped", "arm_contact", "joint_limit", "tool_contacts", "force_n".
  Evaluation evaluate() override;

  // The reward multiplier H / (100*50 + H*(0.01 + 25.5)) * reward_scale.
  double reward_factor() const;
  int wiped_count() const;
  bool wiped(int i) const { return wiped_[i]; }
  const std::array<double, 3>& marker(int i) const { return markers_[i]; }  // world centre, m
  // Test hook: moves marker i (world centre) and marks it unwiped (call forward() to render it).
  void set_marker(int i, const std::array<double, 3>& world);
  bool tool_in_contact() const;  // geometric: the tool touches anything
  // The `contact` observation: |tool force - bias| > 1 N (false until the bias is taken).
  bool force_contact() const;
  // World centre of the pad's contact face and its outward normal (toward the wiped surface).
  void pad_face(double centre[3], double normal[3]) const;

 protected:
  void randomize(std::mt19937_64& rng) override;
  void after_reset() override;
  void object_observation(double* out) const override;
  void proprio_tail(double* out) const override;
  std::vector<std::string> proprio_tail_names() const override;

 private:
  enum GeomRole : unsigned char { kOther = 0, kArm = 1, kTool = 2 };
  struct ContactSummary {
    int tool = 0;      // contacts involving the tool
    bool arm = false;  // any arm-link contact
  };
  ContactSummary contacts() const;
  void show_marker(int i, bool visible);
  // Centroid and spread (max distance to the centroid) of unwiped markers; false when none.
  bool unwiped_stats(double centroid[3], double* radius) const;

  int pad_geom_, force_sensor_adr_;
  std::array<int, kMarkers> marker_mocap_{};  // mocap index of each marker body
  int first_marker_geom_;
  std::vector<unsigned char> geom_role_;  // [ngeom]
  std::array<std::array<double, 3>, kMarkers> markers_{};
  std::array<bool, kMarkers> wiped_{};
  std::array<double, 3> force_bias_{};  // N, sensor reading after the first controlled step
  bool force_bias_pending_ = true;      // set at reset; the first evaluate() takes the bias
};

}  // namespace qavatar_sim
