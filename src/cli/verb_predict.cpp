// `foresight predict`: N rollouts from one pose; the distribution of the pose after a horizon.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/verbs.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "io/atomic_file.hpp"

namespace foresight::cli {
namespace {
namespace predict_verb {

struct PredictOptions {
  CommonOptions common;
  std::string pose;
  double horizon_s = 5.0;
  int samples = 100;
  std::vector<std::string> faults;
  double t0_s = 0.0;
  std::string start_sigma;
  std::string out_csv;
};

std::string endpoints_csv(const Prediction& p) {
  std::ostringstream s;
  s.precision(17);
  s << "sample,x_m,y_m,theta_rad\n";
  for (std::size_t i = 0; i < p.endpoints.size(); ++i)
    s << i << "," << p.endpoints[i].x_m << "," << p.endpoints[i].y_m << ","
      << p.endpoints[i].theta_rad << "\n";
  return s.str();
}

void run(const PredictOptions& o) {
  if (!o.out_csv.empty()) require_writable(o.out_csv);
  PredictionRequest request{parse_pose(o.pose, "--pose"), o.horizon_s, o.samples, o.common.seed,
                            o.common.threads};
  request.t0_s = o.t0_s;
  validate(request);
  Scene scene = load_scene(o.common);
  warn_without_process_noise(scene);
  scene.faults = parse_faults(o.faults);
  const StartSigma sigma = start_sigma(o.start_sigma, scene.calibration);
  request.start_position_sd_m = sigma.position_sd_m;
  request.start_heading_sd_rad = sigma.heading_sd_rad;
  const auto simulator = make_simulator(scene);
  const auto t0 = std::chrono::steady_clock::now();
  const Prediction p = predict(*simulator, request);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.out_csv.empty()) write_file_atomically(o.out_csv, endpoints_csv(p));

  if (o.common.json) {
    nlohmann::json j = settings_json(o.common, scene);
    j["start"] = {request.start.x_m, request.start.y_m, request.start.theta_rad};
    j["mean_m"] = p.mean_m;
    j["cov_m2"] = p.cov_m2;
    j["mean_theta_rad"] = p.mean_theta_rad;
    j["samples"] = request.samples;
    j["start_sigma"] = {request.start_position_sd_m, request.start_heading_sd_rad};
    j["horizon_s"] = p.horizon_s;
    j["t0_s"] = request.t0_s;
    j["fidelity"] = scene.fidelity.name;
    j["threads"] = p.threads_used;
    j["wall_time_s"] = wall_s;
    print_json(j);
  } else {
    std::printf("predicted pose after %.2f s (%d rollouts, fidelity %s, seed %llu):\n", p.horizon_s,
                request.samples, scene.fidelity.name.c_str(), o.common.seed);
    std::printf("  mean position  x = %.4f m, y = %.4f m, heading %.1f deg\n", p.mean_m[0],
                p.mean_m[1], p.mean_theta_rad * 180.0 / M_PI);
    std::printf("  std deviation  x = %.4f m, y = %.4f m\n", std::sqrt(p.cov_m2[0][0]),
                std::sqrt(p.cov_m2[1][1]));
    std::printf("  %.3f s on %d thread(s)\n", wall_s, p.threads_used);
  }
}

void add_predict_verb(CLI::App& app) {
  auto [cmd, o] = add_model_verb<PredictOptions>(
      app, "predict", "N noisy rollouts from one pose: the predicted distribution", run);
  add_start_flags(*cmd, o->pose, "start pose", o->faults,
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
