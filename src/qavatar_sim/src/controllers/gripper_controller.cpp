#include "qavatar_sim/controllers/gripper_controller.hpp"

#include <algorithm>

namespace qavatar_sim {

GripperController::GripperController(double open_ctrl, double closed_ctrl, double max_step)
    : open_ctrl_(open_ctrl), closed_ctrl_(closed_ctrl), max_step_(max_step) {}

void GripperController::reset(double normalised) {
  command_ = std::clamp(normalised, -1.0, 1.0);
  setpoint_ = command_;
}

void GripperController::set_command(double normalised) { command_ = std::clamp(normalised, -1.0, 1.0); }

void GripperController::tick() {
  setpoint_ += std::clamp(command_ - setpoint_, -max_step_, max_step_);
}

double GripperController::servo_setpoint() const {
  return open_ctrl_ + 0.5 * (setpoint_ + 1.0) * (closed_ctrl_ - open_ctrl_);
}

}  // namespace qavatar_sim
