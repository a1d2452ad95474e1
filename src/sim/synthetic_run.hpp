#pragma once
/// \file Synthetic labelled runs: one simulated run of a scene (with its faults and their
/// onsets) recorded as the testbed records a real one, a Motive tracking export and the robot's
/// on-board log, so that every verb that reads recorded runs can read it, and the fault's onset
/// is known exactly.
///
/// The run is rollout stream 0 of the seed from the start at rest (what `simulate` runs), over
/// whole 10 ms control steps. The recording:
/// - tracking, at `tracking_rate_hz` from t = 0 to the end (frame f at f / rate s): the robot
///   centre's pose linearly interpolated between control steps (heading along the shorter
///   way), moved to the tracked pivot (the calibration's `tracking` section: tracked position =
///   X_WB * (pivot_x_m, pivot_y_m)), plus white noise of the calibration's spread section
///   (N(0, tracking_position_sd_m^2) on each coordinate, N(0, tracking_heading_sd_rad^2) on the
///   heading), in Motive's default Y-up frame (X = x, Y = the marker height, Z = -y, yaw about +Y),
///   as the body `body`; each frame misses the robot (its cells empty) with probability
///   `dropout_rate`, independently; a static `arena` body at the origin is tracked in every
///   frame. Mean Marker Error: |N(0, tracking_position_sd_m^2)|.
/// - on-board log: per control step k, at t = k * 10 ms, the readings the controller used and
///   the commands it gave (TraceRow: after a fault's scale and bias, with a faulty sensor's
///   readings).
/// The recording's noise and dropouts are drawn from stream 2^61 of the seed, all of them
/// whatever the dropout rate (a frame's noise does not depend on whether others were dropped).
#include <cstdint>
#include <string>
#include <vector>

#include "foresight/core/pose.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/track/motive_csv.hpp"
#include "foresight/track/onboard_log.hpp"

namespace foresight {

/// What to simulate and how to record it.
struct SyntheticRunRequest {
  Pose2 start;                ///< the robot centre at t = 0, at rest
  double duration_s = 120.0;  ///< (0, 3600] s, rounded to whole control steps
  std::uint64_t seed = 1;
  double tracking_rate_hz = 120.0;      ///< (0, 1000] Hz
  double dropout_rate = 0.0;            ///< [0, 1): chance that a frame misses the robot
  std::string take_name = "synthetic";  ///< Motive's `Take Name`
  std::string body = "epuck";           ///< the robot's rigid body
  double marker_height_m = 0.045;       ///< height of the tracked pivot above the floor
};

/// A simulated run and its recording.
struct SyntheticRun {
  std::vector<TraceRow> trace;  ///< the rollout, one row per control step
  MotiveTake tracking;          ///< bodies `arena` and request.body
  OnboardLog onboard;
};

/// Throws FieldError unless `request` is usable: a finite start, duration_s in (0, 3600] s
/// (at least one control step), tracking_rate_hz in (0, 1000], dropout_rate in [0, 1), a take
/// name and body name without commas, quotes or line breaks, a body other than `arena`, and
/// marker_height_m in [0, 1] m.
void validate(const SyntheticRunRequest& request);

/// Simulates the run of `scene` (its fidelity, calibration, controller and faults) that
/// `request` asks for and records it (the file note). The same scene and request give the same
/// bits. Throws InputError for a bad request (validate) or a start the simulator refuses.
SyntheticRun synthesize_run(const Scene& scene, const SyntheticRunRequest& request);

}  // namespace foresight
