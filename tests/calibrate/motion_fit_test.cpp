#include "foresight/calibrate/motion_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"
#include "foresight/core/error.hpp"
#include "rollout/planar_motion.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

struct Truth {
  WheelGeometry wheels{0.0203, 0.0201, 0.0525};
  double lag_s = 0.04;
  double pivot_x_m = 0.003, pivot_y_m = -0.0015;
  double noise_half_width_steps_s = 16.0;
  double tracking_sd_m = 0.0002, tracking_sd_rad = 0.002;
};

// A run of the motion model itself: straight stretches and turns of random length, the wheels
// noisy as in the minimal model, tracked at 100 Hz (with noise) at the pivot.
MotionRun synthetic_run(const Truth& truth, std::uint64_t seed, double duration_s) {
  MotorCalibration motor;
  motor.wheel_speed_noise_steps_s = truth.noise_half_width_steps_s;
  motor.lag_time_constant_s = truth.lag_s;
  MotorResponse response(motor, true, kControlPeriodS);
  Rng rng(seed, 0), track_rng(seed, 1), plan(seed, 2);
  MotionRun run;
  Pose2 pose{0.0, 0.0, 0.3};
  HeadingCosSin heading = heading_cos_sin(pose.theta_rad);
  const BodyVelocityFactors velocity(truth.wheels);
  WheelCommand cmd{200, 200};
  int hold = 0;
  const auto steps = std::int64_t(std::lround(duration_s / kControlPeriodS));
  for (std::int64_t k = 0; k <= steps; ++k) {
    const double t = double(k) * kControlPeriodS;
    const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
    run.pivot_track.t_s.push_back(t);
    run.pivot_track.pose.push_back(
        {pose.x_m + c * truth.pivot_x_m - s * truth.pivot_y_m +
             truth.tracking_sd_m * track_rng.normal(),
         pose.y_m + s * truth.pivot_x_m + c * truth.pivot_y_m +
             truth.tracking_sd_m * track_rng.normal(),
         wrap_angle(pose.theta_rad + truth.tracking_sd_rad * track_rng.normal())});
    if (hold-- <= 0) {
      const bool straight = plan.uniform01() < 0.6;
      const int turn = int(std::lround(plan.uniform_symmetric(250.0)));
      cmd = straight ? WheelCommand{200, 200} : WheelCommand{200 - turn, 200 + turn};
      hold = int(50 + 150 * plan.uniform01());
    }
    run.log.t_s.push_back(t);
    run.log.ir.push_back({});
    run.log.left_steps_s.push_back(cmd.left_steps_s);
    run.log.right_steps_s.push_back(cmd.right_steps_s);
    response.set_command(cmd, rng);
    response.advance();
    double v, w;
    velocity.apply(response.left_rad_s(), response.right_rad_s(), v, w);
    advance_arc(pose, heading, v, w, kControlPeriodS);
  }
  run.pivot_track.source = "synthetic";
  run.log.source_file = "synthetic";
  return run;
}

TEST(MotionFit, RecoversTheParametersOfRunsOfTheModel) {
  const Truth truth;
  std::vector<MotionRun> runs;
  for (std::uint64_t s = 1; s <= 6; ++s) runs.push_back(synthetic_run(truth, s, 60.0));
  RobotModel nominal;
  nominal.wheel_radius_m = 0.0205;
  nominal.wheel_separation_m = 0.053;
  const MotionFit f =
      fit_motion(runs, nominal, MotorCalibration{}, 100.0, MotionFitOptions{}, "synthetic");
  EXPECT_TRUE(f.converged);
  const auto check = [](double fitted, double true_value, double se, const char* what) {
    EXPECT_GT(se, 0.0) << what;
    EXPECT_LE(std::abs(fitted - true_value), 4.0 * se)
        << what << ": " << fitted << " vs " << true_value << " +- " << se;
  };
  check(f.wheels.left_wheel_radius_m, truth.wheels.left_radius_m, f.wheels_se.left_wheel_radius_m,
        "left radius");
  check(f.wheels.right_wheel_radius_m, truth.wheels.right_radius_m,
        f.wheels_se.right_wheel_radius_m, "right radius");
  check(f.wheels.wheel_separation_m, truth.wheels.separation_m, f.wheels_se.wheel_separation_m,
        "separation");
  check(f.lag_time_constant_s, truth.lag_s, f.lag_time_constant_se_s, "lag");
  check(f.pivot.pivot_x_m, truth.pivot_x_m, f.pivot_se.pivot_x_m, "pivot x");
  check(f.pivot.pivot_y_m, truth.pivot_y_m, f.pivot_se.pivot_y_m, "pivot y");
  check(f.wheel_speed_noise_steps_s, truth.noise_half_width_steps_s, f.wheel_speed_noise_se_steps_s,
        "noise");
  EXPECT_LT(f.wheel_speed_noise_se_steps_s, 0.25 * truth.noise_half_width_steps_s);
  EXPECT_NEAR(f.tracking_heading_sd_rad, truth.tracking_sd_rad, 0.001);
}

TEST(MotionFit, RefusesMismatchedLogsAndTooLittleData) {
  const Truth truth;
  MotionRun a = synthetic_run(truth, 1, 20.0), b = synthetic_run(truth, 2, 120.0);
  EXPECT_NO_THROW(check_matching_logs(a.pivot_track, a.log));
  EXPECT_THROW(check_matching_logs(a.pivot_track, b.log), InputError);
  RobotModel nominal;
  nominal.wheel_radius_m = 0.0205;
  nominal.wheel_separation_m = 0.053;
  const std::vector<MotionRun> short_run{synthetic_run(truth, 3, 5.0)};
  EXPECT_THROW(fit_motion(short_run, nominal, MotorCalibration{}, 100.0, MotionFitOptions{}, "s"),
               InputError);
}

// The command's refusals: a one-line reason, exit 2, no calibration file.
void expect_refused(const std::string& args, const std::string& fragment, const std::string& out) {
  const test::CommandResult r = test::run_foresight(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(test::read_file(out).empty()) << "wrote " << out;
}

TEST(CalibrateCommand, RefusesBadInput) {
  test::ScratchDir dir;
  const std::string out = dir.file("c.yaml");
  const std::string head = "sensor,distance_mm,angle_deg,surface,reading\n";
  expect_refused("calibrate ir --sweep " + dir.write("a.csv", head + "0,near,0,arena_wall,500\n") +
                     " --out " + out,
                 "a.csv:2: distance_mm is not a finite number", out);
  expect_refused("calibrate ir --sweep " + dir.write("b.csv", head + "0,-2,0,arena_wall,500\n") +
                     " --out " + out,
                 "b.csv:2: distance_mm is negative", out);
  expect_refused("calibrate ir --sweep " + dir.write("c.csv", head + "9,2,0,arena_wall,500\n") +
                     " --out " + out,
                 "c.csv:2: sensor index 9 is outside 0..7", out);
  std::string few = head;
  for (int s = 0; s < 8; ++s)
    for (int d : {10, 20, 30})
      few += std::to_string(s) + "," + std::to_string(d) + ",0,arena_wall,500\n";
  expect_refused("calibrate ir --model ray --sweep " + dir.write("d.csv", few) + " --out " + out,
                 "d.csv: too few points to fit the ray model", out);
  const std::string s = test::repo_path("data/sample/repeats/healthy_00");
  const std::string l = test::repo_path("data/sample/long/fault_at_60s_a");
  expect_refused("calibrate motion --tracking " + s + ".tracking.csv --onboard " + l +
                     ".onboard.csv --out " + out,
                 "does not match", out);
  expect_refused("calibrate motion --tracking " + s + ".tracking.csv " + l +
                     ".tracking.csv --onboard " + s + ".onboard.csv --out " + out,
                 "--onboard: must name as many files as the tracking", out);
}

TEST(CalibrateCommand, FitsTheSampleRunsAndEvaluatesTheShippedSweep) {
  test::ScratchDir dir;
  const std::string out = dir.file("m.yaml");
  std::string tracking, onboard;
  for (int i = 0; i < 5; ++i) {
    const std::string base = test::repo_path("data/sample/repeats/healthy_0" + std::to_string(i));
    tracking += " " + base + ".tracking.csv";
    onboard += " " + base + ".onboard.csv";
  }
  const test::CommandResult r =
      test::run_foresight("calibrate motion --tracking" + tracking + " --onboard" + onboard +
                          " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"residual_rms\""), std::string::npos);
  EXPECT_NE(r.out.find("\"wheel_separation_m\""), std::string::npos);
  const Calibration c = load_calibration(out);
  EXPECT_TRUE(c.wheels.present);
  EXPECT_TRUE(c.has_ir_ray);  // kept from the shipped calibration
  EXPECT_NE(c.produced_by.find("&& foresight calibrate motion"), std::string::npos);
  const test::CommandResult e = test::run_foresight(
      "evaluate ir --sweep " + test::repo_path("data/sample/ir_sweep.csv") + " --json");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find("\"rms_counts\""), std::string::npos);
  EXPECT_NE(e.out.find("\"per_sensor\""), std::string::npos);
}

}  // namespace
}  // namespace foresight
