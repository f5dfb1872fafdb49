#pragma once

// Gripper command with robosuite's semantics: the policy's g in [-1, 1] is read for its SIGN
// only. At every physics step the internal command c (-1 fully open, +1 fully closed) moves by
// kStepPerPhysicsStep * sign(g), clipped to [-1, 1] (0.25 per 20 Hz control step, so full travel
// takes 8 control steps). c maps linearly onto each finger servo's [open, closed] setpoint.
// c starts at 0 (half open) after a reset, as robosuite's gripper does.
namespace qavatar_sim {

class GripperController {
 public:
  static constexpr double kStepPerPhysicsStep = 0.01;

  // c to `position` (default: half open, robosuite's reset state); command to 0 (hold).
  void reset(double position = 0.0);
  // g in [-1, 1]; only its sign is used. Held until the next call.
  void set_command(double g);
  double command() const { return command_; }
  // Once per physics step: c += kStepPerPhysicsStep * sign(g), clipped.
  void tick();
  double position() const { return position_; }  // c, in [-1, 1]
  // Servo setpoint for an actuator whose open and closed setpoints are given (m or rad).
  double servo_setpoint(double open_ctrl, double closed_ctrl) const {
    return open_ctrl + 0.5 * (position_ + 1.0) * (closed_ctrl - open_ctrl);
  }

 private:
  double command_ = 0.0;
  double position_ = 0.0;
};

}  // namespace qavatar_sim
