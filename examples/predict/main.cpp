// Predicts where the e-puck will be 5 s after it starts at (0.2 m, -0.2 m, 45 deg): 100 rollouts
// of the shipped robot, arena and calibration, and prints their mean position and covariance.
// usage: predict_example [FIDELITY]   (a preset, e.g. minimal, raycast, dynamic; or a .yaml file)
#include <cmath>
#include <cstdio>
#include <exception>

#include "foresight/model/scene.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/sim/make_simulator.hpp"

int main(int argc, char** argv) {
  try {
    foresight::SceneFiles files;  // empty paths: the shipped robot, arena and calibration
    if (argc > 1) files.fidelity = argv[1];
    const foresight::Scene scene = foresight::load_scene(files);
    const auto simulator = foresight::make_simulator(scene);
    foresight::PredictionRequest request;
    request.start = {0.2, -0.2, 45.0 * M_PI / 180.0};
    request.horizon_s = 5.0;
    request.samples = 100;
    request.seed = 1;
    const foresight::Prediction p = foresight::predict(*simulator, request);
    std::printf("mean_m %.17g %.17g\n", p.mean_m[0], p.mean_m[1]);
    std::printf("cov_m2 %.17g %.17g %.17g\n", p.cov_m2[0][0], p.cov_m2[0][1], p.cov_m2[1][1]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "predict_example: %s\n", e.what());
    return 2;
  }
}
