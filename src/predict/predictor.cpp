#include "foresight/predict/predictor.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/checks.hpp"
#include "foresight/control/controller.hpp"
#include "foresight/core/error.hpp"
#include "predict/parallel_chunks.hpp"

namespace foresight {

void require_start_uncertainty(double position_sd_m, double heading_sd_rad) {
  if (!(position_sd_m >= 0.0 && position_sd_m <= kMaxStartPositionSdM))
    throw FieldError("start_position_sd_m", "must be in [0, 0.1] m");
  if (!(heading_sd_rad >= 0.0 && heading_sd_rad <= kMaxStartHeadingSdRad))
    throw FieldError("start_heading_sd_rad", "must be in [0, pi] rad");
}

SwarmStart PredictionRequest::swarm_start() const {
  SwarmStart s;
  s.robots.push_back(start_pose());
  for (const Pose2& p : others) s.robots.push_back(start_pose_of(p));
  s.replayed = replayed;
  return s;
}

namespace {
bool finite(const Pose2& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad);
}

/// Mean, covariance and circular mean heading of `d.endpoints`.
void summarise(PoseDistribution& d) {
  position_statistics(d.endpoints, d.mean_m, d.cov_m2);
  double s = 0.0, c = 0.0;
  for (const Pose2& p : d.endpoints) {
    s += std::sin(p.theta_rad);
    c += std::cos(p.theta_rad);
  }
  d.mean_theta_rad = std::atan2(s, c);
}
}  // namespace

void validate(const PredictionRequest& r) {
  if (!finite(r.start)) throw FieldError("start", "must be a finite pose");
  for (const Pose2& p : r.others)
    if (!finite(p)) throw FieldError("others", "must be finite poses");
  require_in_open_closed("horizon_s", r.horizon_s, 0.0, 3600.0, "s");
  if (std::llround(r.horizon_s / kControlPeriodS) < 1)
    throw FieldError("horizon_s", "must be at least one 10 ms control step");
  require_count("samples", r.samples, 1, 1000000);
  require_threads("threads", r.threads);
  require_start_uncertainty(r.start_position_sd_m, r.start_heading_sd_rad);
  if (!(r.t0_s >= 0.0 && r.t0_s <= 1e9)) throw FieldError("t0_s", "must be in [0, 1e9] s");
}

std::array<double, 2> median_position(const std::vector<Pose2>& poses) {
  if (poses.empty()) return {0.0, 0.0};
  std::array<double, 2> m{};
  std::vector<double> v(poses.size());
  for (int axis = 0; axis < 2; ++axis) {
    for (std::size_t i = 0; i < poses.size(); ++i) v[i] = axis == 0 ? poses[i].x_m : poses[i].y_m;
    const std::size_t half = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(half), v.end());
    m[axis] = v[half];
    if (v.size() % 2 == 0)
      m[axis] = 0.5 * (m[axis] + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(half)));
  }
  return m;
}

int resolve_threads(int threads, int samples) {
  int n =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(n, samples));
}

void position_statistics(const std::vector<Pose2>& poses, std::array<double, 2>& mean_m,
                         std::array<std::array<double, 2>, 2>& cov_m2) {
  mean_m = {0.0, 0.0};
  cov_m2 = {{{0.0, 0.0}, {0.0, 0.0}}};
  const double n = static_cast<double>(poses.size());
  if (poses.empty()) return;
  for (const Pose2& p : poses) {
    mean_m[0] += p.x_m;
    mean_m[1] += p.y_m;
  }
  mean_m[0] /= n;
  mean_m[1] /= n;
  if (poses.size() < 2) return;
  for (const Pose2& p : poses) {
    const double dx = p.x_m - mean_m[0], dy = p.y_m - mean_m[1];
    cov_m2[0][0] += dx * dx;
    cov_m2[0][1] += dx * dy;
    cov_m2[1][1] += dy * dy;
  }
  for (auto* c : {&cov_m2[0][0], &cov_m2[0][1], &cov_m2[1][1]}) *c /= (n - 1.0);
  cov_m2[1][0] = cov_m2[0][1];
}

void require_swarm_start(const Simulator& simulator, const PredictionRequest& request) {
  if (!request.swarm()) return;
  try {
    simulator.check_swarm_start(request.swarm_start());
  } catch (const FieldError&) {
    throw;
  } catch (const InputError& e) {
    throw FieldError("start", e.what());
  }
}

Prediction predict(const Simulator& simulator, const PredictionRequest& request) {
  validate(request);
  const bool swarm = request.swarm();
  const SwarmStart swarm_start = swarm ? request.swarm_start() : SwarmStart{};
  if (swarm)
    simulator.check_swarm_start(swarm_start);
  else
    simulator.check_start(request.start);
  Prediction out;
  out.control_steps = std::llround(request.horizon_s / kControlPeriodS);
  out.horizon_s = double(out.control_steps) * kControlPeriodS;
  const auto samples = static_cast<std::size_t>(request.samples);
  out.threads_used = resolve_threads(request.threads, request.samples);

  // Chunks of eight, the kinematic simulator's widest lanes (smaller chunks would leave its
  // threads running pairs), while each thread gets at least 16 of them; fewer rollouts are shared
  // out evenly, so that no thread waits long on another's last chunk and each runs its own tail
  // of fewer than eight (bench/results/README.md, "Measured choices in the code").
  const int per_thread = (request.samples + out.threads_used - 1) / out.threads_used;
  const int chunk = per_thread >= 16 * 8 ? 8 : per_thread;
  if (swarm) {
    // Rollout-major (out[i * R + j]: robot j of rollout i), then each robot's endpoints.
    const std::size_t robots = swarm_start.robots.size();
    std::vector<Pose2> all(samples * robots);
    run_in_chunks(
        request.samples, chunk, out.threads_used,
        [&](int, int begin, int end) {
          simulator.swarm_rollouts(swarm_start, out.control_steps, request.seed,
                                   static_cast<std::uint64_t>(begin), end - begin,
                                   all.data() + std::size_t(begin) * robots);
        },
        request.cancel);
    out.others.resize(robots - 1);
    for (std::size_t j = 0; j < robots; ++j) {
      PoseDistribution& d = j == 0 ? out : out.others[j - 1];
      d.endpoints.resize(samples);
      for (std::size_t i = 0; i < samples; ++i) d.endpoints[i] = all[i * robots + j];
      summarise(d);
    }
    return out;
  }
  out.endpoints.resize(samples);
  run_in_chunks(
      request.samples, chunk, out.threads_used,
      [&](int, int begin, int end) {
        simulator.rollouts(request.start_pose(), out.control_steps, request.seed,
                           static_cast<std::uint64_t>(begin), end - begin,
                           out.endpoints.data() + begin);
      },
      request.cancel);

  summarise(out);
  return out;
}

}  // namespace foresight
