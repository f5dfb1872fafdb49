#include "qavatar_sim/controllers/joint_velocity_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace qavatar_sim {

const char* arm_controller_name(ArmController c) {
  switch (c) {
    case ArmController::kRobosuite:
      return "robosuite";
    case ArmController::kTracking:
      return "tracking";
    case ArmController::kStiffClipped:
      return "stiff_clipped";
  }
  return "?";
}

JointVelocityController::JointVelocityController(std::vector<double> torque_min,
                                                 std::vector<double> torque_max,
                                                 double velocity_limit, ArmController kind)
    : torque_min_(std::move(torque_min)),
      torque_max_(std::move(torque_max)),
      velocity_limit_(velocity_limit),
      kind_(kind) {
  if (torque_min_.size() != torque_max_.size() || torque_min_.empty()) {
    throw std::invalid_argument(
        "JointVelocityController: torque ranges must be non-empty and equal in size");
  }
  const size_t n = torque_min_.size();
  kp_.resize(n);
  ki_.resize(n);
  kd_.resize(n);
  const double gain = kind_ == ArmController::kRobosuite ? kRobosuiteGain : kStiffGain;
  for (size_t i = 0; i < n; ++i) {
    kp_[i] = gain * (torque_max_[i] - torque_min_[i]);
    ki_[i] = 0.005 * kp_[i];
    kd_[i] = 0.001 * kp_[i];
  }
  target_.assign(n, 0.0);
  summed_error_.assign(n, 0.0);
  last_error_.assign(n, 0.0);
  error_deltas_.assign(n, {});
  reset();
}

void JointVelocityController::reset() {
  std::fill(target_.begin(), target_.end(), 0.0);
  std::fill(summed_error_.begin(), summed_error_.end(), 0.0);
  std::fill(last_error_.begin(), last_error_.end(), 0.0);
  for (auto& d : error_deltas_) d.fill(0.0);
  delta_head_ = 0;
  delta_count_ = 0;
  saturated_ = false;
}

void JointVelocityController::set_target(const double* velocity) {
  std::copy(velocity, velocity + target_.size(), target_.begin());
}

void JointVelocityController::update(const double* qvel, const double* bias, double* torque) {
  bool saturated = false;
  delta_count_ = std::min(delta_count_ + 1, kDerivativeWindow);
  for (size_t i = 0; i < kp_.size(); ++i) {
    const double measured = kind_ == ArmController::kStiffClipped
                                ? std::clamp(qvel[i], -velocity_limit_, velocity_limit_)
                                : qvel[i];
    const double error = target_[i] - measured;
    error_deltas_[i][delta_head_] = error - last_error_[i];
    last_error_[i] = error;
    if (!saturated_) summed_error_[i] += error;
    double mean_delta = 0.0;
    for (size_t k = 0; k < delta_count_; ++k) mean_delta += error_deltas_[i][k];
    mean_delta /= static_cast<double>(delta_count_);
    const double raw = kp_[i] * error + ki_[i] * summed_error_[i] + kd_[i] * mean_delta + bias[i];
    torque[i] = std::clamp(raw, torque_min_[i], torque_max_[i]);
    if (torque[i] != raw) saturated = true;
  }
  delta_head_ = (delta_head_ + 1) % kDerivativeWindow;
  saturated_ = saturated;
}

}  // namespace qavatar_sim
