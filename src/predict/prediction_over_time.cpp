// Predicted distributions over a horizon (see predict/prediction_over_time.hpp).
#include "predict/prediction_over_time.hpp"

#include <cmath>

#include "foresight/control/controller.hpp"
#include "foresight/core/error.hpp"
#include "predict/parallel_chunks.hpp"
#include "rollout/rollout_draw.hpp"

namespace foresight {
namespace {

/// Control steps per sampling step; throws InputError unless step_s is a whole number of
/// control steps that divides `horizon_steps`.
std::int64_t steps_per_sample(double step_s, std::int64_t horizon_steps) {
  const double steps = step_s / kControlPeriodS;
  const std::int64_t n = std::llround(steps);
  if (!std::isfinite(step_s) || n < 1 || std::abs(steps - double(n)) > 1e-6)
    throw FieldError("step_s", "must be a whole number of 10 ms control steps");
  if (horizon_steps % n != 0)
    throw FieldError("step_s", "must divide the horizon into whole steps");
  return n;
}

}  // namespace

PredictionOverTime predict_over_time(const Simulator& simulator, const PredictionRequest& request,
                                     double step_s) {
  validate(request);
  simulator.check_start(request.start);
  const std::int64_t horizon_steps = std::llround(request.horizon_s / kControlPeriodS);
  const std::int64_t every = steps_per_sample(step_s, horizon_steps);
  const std::size_t times = static_cast<std::size_t>(horizon_steps / every) + 1;
  const std::size_t samples = static_cast<std::size_t>(request.samples);

  PredictionOverTime out;
  out.times_s.resize(times);
  for (std::size_t k = 0; k < times; ++k)
    out.times_s[k] = double(std::int64_t(k) * every) * kControlPeriodS;
  out.poses.assign(times, std::vector<Pose2>(samples));
  out.threads_used = resolve_threads(request.threads, request.samples);

  std::vector<std::vector<TraceRow>> traces(static_cast<std::size_t>(out.threads_used));
  run_in_chunks(request.samples, 1, out.threads_used, [&](int worker, int begin, int end) {
    std::vector<TraceRow>& trace = traces[static_cast<std::size_t>(worker)];
    trace.reserve(static_cast<std::size_t>(horizon_steps));
    for (int i = begin; i < end; ++i) {
      const std::size_t column = static_cast<std::size_t>(i);
      trace.clear();
      simulator.rollout(request.start_pose(), horizon_steps, request.seed, std::uint64_t(i),
                        &trace);
      out.poses[0][column] =
          draw_rollout(request.start_pose(), ProcessNoise{}, request.seed, std::uint64_t(i)).start;
      for (std::size_t k = 1; k < times; ++k)
        out.poses[k][column] = trace[static_cast<std::size_t>(std::int64_t(k) * every) - 1].pose;
    }
  });
  out.mean_m.resize(times);
  out.cov_m2.resize(times);
  for (std::size_t k = 0; k < times; ++k)
    position_statistics(out.poses[k], out.mean_m[k], out.cov_m2[k]);
  return out;
}

}  // namespace foresight
