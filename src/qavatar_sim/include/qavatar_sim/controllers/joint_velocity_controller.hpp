#pragma once

// Joint-velocity controller with robosuite's JOINT_VELOCITY semantics, run at every physics
// step on torque-motor actuators:
//   e = v_des - clip(qdot, -v_max, v_max);
//   tau = kp e + ki sum(e) + kd mean(last 5 de) + qfrc_bias;  tau clipped to the actuator range
// with kp_i = 3 (tau_max_i - tau_min_i), ki = 0.005 kp, kd = 0.001 kp. The measured velocity is
// clipped to the output limits (v_max = 0.5 rad/s) so that a fast joint is braked no harder than
// one at v_max; the derivative averages only the de entries filled since the reset (the first
// step after a reset uses de = e); anti-windup: the error is integrated only while the previous
// output was not clipped.
// With that clip a joint past v_max is not braked: with v_des = v_max the error is zero and the
// integral keeps pushing (robosuite's behaviour, which the tasks and sources are trained on).
// VelocityFeedback::kMeasured uses the measured velocity as it is, a plain velocity loop that
// tracks the setpoint like an arm's own controller (for sim_node standing in for a driver).
#include <array>
#include <cstddef>
#include <vector>

namespace qavatar_sim {

enum class VelocityFeedback {
  kClippedToLimit,  // robosuite: e = v_des - clip(qdot, -v_max, v_max)
  kMeasured,        // e = v_des - qdot
};

class JointVelocityController {
 public:
  static constexpr size_t kDerivativeWindow = 5;

  // torque_min/max: [n] N m, the actuator control ranges; velocity_limit: v_max, rad/s.
  JointVelocityController(std::vector<double> torque_min, std::vector<double> torque_max,
                          double velocity_limit,
                          VelocityFeedback feedback = VelocityFeedback::kClippedToLimit);

  size_t size() const { return kp_.size(); }
  const std::vector<double>& kp() const { return kp_; }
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
  VelocityFeedback feedback_;
  size_t delta_head_ = 0;
  size_t delta_count_ = 0;  // filled entries of the ring, <= kDerivativeWindow
  bool saturated_ = false;
};

}  // namespace qavatar_sim
