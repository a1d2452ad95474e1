// `foresight predict`: N rollouts from one pose; the distribution of the pose after a horizon.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/verbs.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "io/atomic_file.hpp"

namespace foresight::cli {
namespace {
namespace predict_verb {

struct PredictOptions {
  CommonOptions common;
  std::vector<std::string> poses;
  double horizon_s = 5.0;
  int samples = 100;
  std::vector<std::string> faults;
  double t0_s = 0.0;
  std::string start_sigma;
  std::string out_csv;
};

/// Every rollout's endpoint: `sample,x_m,y_m,theta_rad`, and for a swarm a first column `robot`
/// (epuck1, ...), robot by robot.
std::string endpoints_csv(const Prediction& p) {
  std::ostringstream s;
  s.precision(17);
  const bool swarm = p.robots() > 1;
  s << (swarm ? "robot," : "") << "sample,x_m,y_m,theta_rad\n";
  for (std::size_t j = 0; j < p.robots(); ++j) {
    const std::vector<Pose2>& endpoints = p.robot(j).endpoints;
    for (std::size_t i = 0; i < endpoints.size(); ++i) {
      if (swarm) s << swarm_robot_name(static_cast<int>(j)) << ",";
      s << i << "," << endpoints[i].x_m << "," << endpoints[i].y_m << "," << endpoints[i].theta_rad
        << "\n";
    }
  }
  return s.str();
}

/// A swarm's robots as JSON: name, start and predicted distribution, one a robot in order.
nlohmann::json robots_json(const PredictionRequest& request, const Prediction& p) {
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t j = 0; j < p.robots(); ++j) {
    nlohmann::json r = pose_distribution_json(p.robot(j));
    r["robot"] = swarm_robot_name(static_cast<int>(j));
    r["start"] = pose_json(j == 0 ? request.start : request.others[j - 1]);
    robots.push_back(std::move(r));
  }
  return robots;
}

/// The text report: the mean pose and spread of the robot, or a row a robot of a swarm.
void print_prediction(const PredictOptions& o, const Scene& scene, const Prediction& p,
                      double wall_s) {
  std::printf("predicted pose after %.2f s (%d rollouts, fidelity %s, seed %llu):\n", p.horizon_s,
              o.samples, scene.fidelity.name.c_str(), o.common.seed);
  if (p.robots() == 1) {
    std::printf("  mean position  x = %.4f m, y = %.4f m, heading %.1f deg\n", p.mean_m[0],
                p.mean_m[1], p.mean_theta_rad * 180.0 / M_PI);
    std::printf("  std deviation  x = %.4f m, y = %.4f m\n", std::sqrt(p.cov_m2[0][0]),
                std::sqrt(p.cov_m2[1][1]));
  } else {
    std::printf("  %-8s %10s %10s %13s %9s %9s\n", "robot", "mean x_m", "mean y_m", "heading_deg",
                "sd x_m", "sd y_m");
    for (std::size_t j = 0; j < p.robots(); ++j) {
      const PoseDistribution& d = p.robot(j);
      std::printf("  %-8s %10.4f %10.4f %13.1f %9.4f %9.4f\n",
                  swarm_robot_name(static_cast<int>(j)).c_str(), d.mean_m[0], d.mean_m[1],
                  d.mean_theta_rad * 180.0 / M_PI, std::sqrt(d.cov_m2[0][0]),
                  std::sqrt(d.cov_m2[1][1]));
    }
  }
  std::printf("  %.3f s on %d thread(s)\n", wall_s, p.threads_used);
}

void run(const PredictOptions& o) {
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  const std::vector<Pose2> poses = parse_poses(o.poses, "--pose");
  PredictionRequest request{poses.front(), o.horizon_s, o.samples, o.common.seed, o.common.threads};
  request.others.assign(poses.begin() + 1, poses.end());
  request.t0_s = o.t0_s;
  validate(request);
  Scene scene = load_scene(o.common);
  warn_without_process_noise(scene);
  scene.faults = parse_faults(o.faults);
  require_fault_robots(scene.faults, static_cast<int>(poses.size()));
  const StartSigma sigma = start_sigma(o.start_sigma, scene.calibration);
  request.start_position_sd_m = sigma.position_sd_m;
  request.start_heading_sd_rad = sigma.heading_sd_rad;
  const auto simulator = make_simulator(scene);
  require_swarm_start(*simulator, request);
  const auto t0 = std::chrono::steady_clock::now();
  const Prediction p = predict(*simulator, request);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.out_csv.empty()) write_file_atomically(o.out_csv, endpoints_csv(p));

  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["start"] = pose_json(request.start);
    j.update(pose_distribution_json(p));
    if (p.robots() > 1) j["robots"] = robots_json(request, p);
    j["samples"] = request.samples;
    j["start_sigma"] = {request.start_position_sd_m, request.start_heading_sd_rad};
    j["horizon_s"] = p.horizon_s;
    j["t0_s"] = request.t0_s;
    j["fidelity"] = scene.fidelity.name;
    j["threads"] = p.threads_used;
    j["wall_time_s"] = wall_s;
    print_json(j);
  } else {
    print_prediction(o, scene, p, wall_s);
  }
}

void add_predict_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<PredictOptions>(
      app, "predict",
      "N noisy rollouts from one pose (or a swarm's poses): the predicted distribution", run);
  add_start_flags(*cmd, o->poses, "start pose", o->faults,
                  "simulate a faulty robot, e.g. left=0.85@60");
  cmd->add_option("--t0", o->t0_s,
                  "run time at which the rollouts start (s): a fault's onset is a run time")
      ->capture_default_str();
  cmd->add_option("--horizon", o->horizon_s, "prediction horizon (s)")->capture_default_str();
  add_int_option(*cmd, "--samples", o->samples, "number of rollouts");
  add_start_sigma_flag(*cmd, o->start_sigma);
  add_output_flags(*cmd, o->out_csv, "write every rollout's endpoint to FILE.csv");
}

const bool kRegistered = register_verb(20, add_predict_verb);

}  // namespace predict_verb
}  // namespace

}  // namespace foresight::cli
