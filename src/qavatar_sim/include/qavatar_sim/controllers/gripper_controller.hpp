#pragma once

// Gripper command g in [-1 open, +1 closed] moved toward at a bounded rate: the normalised
// setpoint changes by at most `max_step` per control period, then maps linearly onto the
// servo range [open_ctrl, closed_ctrl].
namespace qavatar_sim {

class GripperController {
 public:
  GripperController(double open_ctrl, double closed_ctrl, double max_step);

  // Setpoint and command to `normalised` (default: fully open).
  void reset(double normalised = -1.0);
  // Target in [-1, 1] (clipped).
  void set_command(double normalised);
  double command() const { return command_; }
  // Once per control period: moves the setpoint toward the command.
  void tick();
  double setpoint() const { return setpoint_; }  // normalised, [-1, 1]
  double servo_setpoint() const;                 // actuator units (m or rad)

 private:
  double open_ctrl_, closed_ctrl_, max_step_;
  double command_ = -1.0;
  double setpoint_ = -1.0;
};

}  // namespace qavatar_sim
