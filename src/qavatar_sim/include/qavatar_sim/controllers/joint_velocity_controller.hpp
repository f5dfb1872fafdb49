#pragma once

// Joint-velocity controller with robosuite v1.3's JOINT_VELOCITY semantics (default_*.json),
// run at every physics step on torque-motor actuators:
//   e = v_des - qdot;
//   tau = kp e + ki sum(e) + kd mean(last 5 de) + qfrc_bias;  tau clipped to the actuator range
// with kp_i = g (tau_max_i - tau_min_i), ki = 0.005 kp, kd = 0.001 kp. The gain factor g is
// robosuite's kp: 0.03 in the default controller the paper's environments load. The integral
// sums e per physics step (no dt); the derivative averages the de entries filled since the
// reset (the first step after a reset has de = e); anti-windup: after any joint's torque was
// clipped, no joint's error is integrated on the next step.
// The other loops are for comparison and for a real arm's stand-in:
//   kTracking:   g = 3, e from the measured velocity: a stiff loop that tracks its setpoint the
//                way a real arm's own controller does (sim_node standing in for a driver);
//   kStiffClipped: task version 2's loop (g = 3, measured velocity clipped to +-0.5 rad/s
//                before the error), kept so its effect can be measured apart (ablation).
#include <array>
#include <cstddef>
#include <vector>

namespace qavatar_sim {

enum class ArmController {
  kRobosuite,     // robosuite v1.3 default: g = 0.03, e = v_des - qdot
  kTracking,      // g = 3, e = v_des - qdot
  kStiffClipped,  // task version 2: g = 3, e = v_des - clip(qdot, -0.5, 0.5)
};

// "robosuite", "tracking", "stiff_clipped".
const char* arm_controller_name(ArmController c);

class JointVelocityController {
 public:
  static constexpr size_t kDerivativeWindow = 5;
  static constexpr double kRobosuiteGain = 0.03;  // default_panda.json / default_ur5e.json kp
  static constexpr double kStiffGain = 3.0;       // joint_velocity.json kp (not the default)

  // torque_min/max: [n] N m, the actuator control ranges; velocity_limit: the clip of
  // kStiffClipped, rad/s (unused by the other loops).
  JointVelocityController(std::vector<double> torque_min, std::vector<double> torque_max,
                          double velocity_limit, ArmController kind = ArmController::kRobosuite);

  size_t size() const { return kp_.size(); }
  const std::vector<double>& kp() const { return kp_; }
  const std::vector<double>& ki() const { return ki_; }
  const std::vector<double>& kd() const { return kd_; }
  ArmController kind() const { return kind_; }
  // Clears the integral and derivative history and sets the target to zero.
  void reset();
  // Desired joint velocities, [n] rad/s (held until the next call).
  void set_target(const double* velocity);
  const std::vector<double>& target() const { return target_; }
  // One physics step. qvel, bias (MuJoCo qfrc_bias of the arm dofs), torque: [n].
  // Real-time path: no allocation.
  void update(const double* qvel, const double* bias, double* torque);

 private:
  std::vector<double> kp_, ki_, kd_;                                 // [n]
  std::vector<double> torque_min_, torque_max_;                      // [n] N m
  std::vector<double> target_;                                       // [n] rad/s
  std::vector<double> summed_error_;                                 // [n] rad/s * steps
  std::vector<double> last_error_;                                   // [n] rad/s
  std::vector<std::array<double, kDerivativeWindow>> error_deltas_;  // [n][5] ring buffer
  double velocity_limit_;
  ArmController kind_;
  size_t delta_head_ = 0;
  size_t delta_count_ = 0;  // filled entries of the ring, <= kDerivativeWindow
  bool saturated_ = false;
};

}  // namespace qavatar_sim
