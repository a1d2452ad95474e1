#include "rollout/planar_motion.hpp"

namespace foresight {

WheelGeometry effective_wheels(const RobotModel& robot, const Calibration& calibration) {
  if (calibration.wheels.present)
    return {calibration.wheels.left_wheel_radius_m, calibration.wheels.right_wheel_radius_m,
            calibration.wheels.wheel_separation_m};
  return {robot.wheel_radius_m, robot.wheel_radius_m, robot.wheel_separation_m};
}

MotorSettings::MotorSettings(const MotorCalibration& motor, bool noise, double step_s)
    : rad_per_step(2.0 * M_PI / motor.steps_per_revolution),
      max_speed_steps_s(motor.max_speed_steps_s),
      noise_steps_s(noise ? motor.wheel_speed_noise_steps_s : 0.0),
      lag_factor(motor.lag_time_constant_s > 0.0 ? -std::expm1(-step_s / motor.lag_time_constant_s)
                                                 : 1.0) {}

}  // namespace foresight
