#include "qavatar_sim/controllers/gripper_controller.hpp"

#include <algorithm>

namespace qavatar_sim {

void GripperController::reset(double position) {
  position_ = std::clamp(position, -1.0, 1.0);
  command_ = 0.0;
}

void GripperController::set_command(double g) { command_ = std::clamp(g, -1.0, 1.0); }

void GripperController::tick() {
  const double sign = command_ > 0.0 ? 1.0 : (command_ < 0.0 ? -1.0 : 0.0);
  position_ = std::clamp(position_ + kStepPerPhysicsStep * sign, -1.0, 1.0);
}

}  // namespace qavatar_sim
