// The `foresight` Python module (pybind11, NumPy arrays): scenes, predictions, single rollouts,
// fault detection and calibration, through the library the `foresight` command uses, with the
// same defaults, so the same seed gives the command's bits. Units are SI as in the library
// (poses are (x_m, y_m, theta_rad)). Computation runs with the GIL released. Bad input raises
// ValueError with the command's message, naming the Python argument where the command names
// its flag. The only file that sees pybind11.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "control/controllers.hpp"
#include "detect/run_manifest.hpp"
#include "detect/swarm_detector.hpp"
#include "detect/window_fields.hpp"
#include "foresight/calibrate/ir_sweep.hpp"
#include "foresight/calibrate/refit.hpp"
#include "foresight/control/fault.hpp"
#include "foresight/core/error.hpp"
#include "foresight/detect/detector.hpp"
#include "foresight/model/calibration.hpp"
#include "foresight/model/fidelity.hpp"
#include "foresight/model/scene.hpp"
#include "foresight/predict/predictor.hpp"
#include "foresight/rollout/simulator.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"
#include "foresight/track/pose_csv.hpp"
#include "foresight/track/track_stream.hpp"
#include "foresight/track/tracked_pose.hpp"
#include "io/shipped_files.hpp"
#include "track/body_stream.hpp"

namespace py = pybind11;

namespace foresight::python {
namespace {

/// The Python argument that sets a library field, where its name is not the field's.
std::string argument_of(const std::string& field) {
  if (field == "start" || field == "others") return "pose";
  if (field == "start_position_sd_m" || field == "start_heading_sd_rad") return "start_sigma";
  return field;
}

/// A bad argument: ValueError `argument: problem`.
[[noreturn]] void bad_argument(const std::string& argument, const std::string& problem) {
  throw py::value_error(argument + ": " + problem);
}

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// How often a long call looks for Ctrl-C (and other signals Python handles).
constexpr std::chrono::milliseconds kSignalPoll{50};

/// Runs `work(cancel)` (which must not touch Python objects) on a thread of its own while this
/// one, the GIL released, looks every kSignalPoll for a signal Python handles: a Ctrl-C sets
/// `cancel` (which the rollouts poll), waits for the work to stop and raises the handler's
/// exception (KeyboardInterrupt). Called with the GIL held, from any Python thread (only the main
/// thread's calls see signals, as in Python itself).
template <class Work>
auto interruptible(const Work& work) {
  std::atomic<bool> cancel{false};
  auto result = std::async(std::launch::async, [&work, &cancel] { return work(&cancel); });
  for (;;) {
    {
      py::gil_scoped_release release;
      if (result.wait_for(kSignalPoll) == std::future_status::ready) break;
    }
    if (PyErr_CheckSignals() != 0) {
      cancel.store(true);
      {
        py::gil_scoped_release release;
        result.wait();
      }
      try {
        result.get();
      } catch (...) {  // Cancelled, or whatever it ended with: the interrupt is the answer
      }
      throw py::error_already_set();
    }
  }
  return result.get();
}

/// `value` as a C-contiguous array of doubles; ValueError naming `argument` when it is not a
/// number array (or a sequence of numbers), holds complex numbers (whose imaginary part the
/// conversion to double would drop) or holds a value that is not finite.
DoubleArray finite_array(const py::handle& value, const std::string& argument) {
  // As NumPy reads it, before any cast: its kind tells real numbers from complex ones.
  const py::array as_read = py::array::ensure(value);
  if (as_read && as_read.dtype().kind() == 'c')
    bad_argument(argument, "expected real numbers, got complex ones");
  DoubleArray a;
  try {
    a = py::cast<DoubleArray>(value);
  } catch (const py::cast_error&) {
    bad_argument(argument, "expected an array of numbers");
  } catch (const py::error_already_set&) {  // NumPy could not convert it
    bad_argument(argument, "expected an array of numbers");
  }
  if (!a) bad_argument(argument, "expected an array of numbers");
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(p[i])) bad_argument(argument, "every value must be finite");
  return a;
}

/// An integer argument (an int, or a NumPy integer: anything with __index__ but a bool):
/// TypeError naming `argument` otherwise. Beyond the range of `Int` it raises ValueError naming
/// it, as the library does for a value out of its own range (pybind11's conversion raised
/// TypeError, as if it were no integer); within, the library checks its range.
template <class Int>
Int integer_argument(const py::handle& value, const std::string& argument) {
  if (py::isinstance<py::bool_>(value) || !PyIndex_Check(value.ptr()))
    throw py::type_error(argument + ": expected an integer");
  const py::int_ n = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  if (!n) throw py::error_already_set();
  const auto refuse = [&] {
    bad_argument(argument, "must be in [" + std::to_string(std::numeric_limits<Int>::min()) + ", " +
                               std::to_string(std::numeric_limits<Int>::max()) + "]");
  };
  if constexpr (std::is_signed_v<Int>) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(n.ptr(), &overflow);
    if (overflow != 0 || v < std::numeric_limits<Int>::min() || v > std::numeric_limits<Int>::max())
      refuse();
    return static_cast<Int>(v);
  } else {
    if (PyObject_RichCompareBool(n.ptr(), py::int_(0).ptr(), Py_LT) == 1) refuse();
    const unsigned long long v = PyLong_AsUnsignedLongLong(n.ptr());
    if (v == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
      PyErr_Clear();
      refuse();
    }
    if (v > std::numeric_limits<Int>::max()) refuse();
    return static_cast<Int>(v);
  }
}

std::string shape_text(const DoubleArray& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d > 0 ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// A pose (x_m, y_m, theta_rad) from any sequence or array of shape (3,).
Pose2 pose_argument(const py::handle& value, const std::string& argument) {
  const DoubleArray a = finite_array(value, argument);
  if (a.ndim() != 1 || a.shape(0) != 3)
    bad_argument(argument,
                 "expected (x_m, y_m, theta_rad), shape (3,), got shape " + shape_text(a));
  return {a.data()[0], a.data()[1], wrap_angle(a.data()[2])};
}

/// The robots of a `pose` argument: one pose (x_m, y_m, theta_rad) of shape (3,), a robot alone
/// (`swarm` false), or a swarm's poses of shape (R, 3), R >= 1, robot j in row j (`swarm` true).
std::vector<Pose2> robot_poses_argument(const py::handle& value, const std::string& argument,
                                        bool& swarm) {
  const DoubleArray a = finite_array(value, argument);
  swarm = a.ndim() == 2;
  if (!swarm) return {pose_argument(value, argument)};
  if (a.shape(1) != 3 || a.shape(0) < 1)
    bad_argument(argument,
                 "expected (x_m, y_m, theta_rad), shape (3,), or a swarm's poses, "
                 "shape (R, 3), got shape " +
                     shape_text(a));
  std::vector<Pose2> poses;
  for (py::ssize_t j = 0; j < a.shape(0); ++j) {
    const double* q = a.data() + 3 * j;
    poses.push_back({q[0], q[1], wrap_angle(q[2])});
  }
  return poses;
}

/// A path argument: None (the shipped file), a string or an os.PathLike (pathlib.Path).
std::string path_argument(const py::handle& value, const std::string& argument) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::hasattr(value, "__fspath__")) {  // a pathlib.Path or another os.PathLike
    const py::object path = py::module_::import("os").attr("fspath")(value);
    if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  }
  bad_argument(argument, "expected a file name (str or os.PathLike) or None");
}

/// A list of names: a sequence of str (not one str, which would be a sequence of letters).
std::vector<std::string> names_argument(const py::handle& value, const std::string& argument) {
  if (py::isinstance<py::str>(value) || !py::isinstance<py::sequence>(value))
    bad_argument(argument, "expected a list of body names (str)");
  std::vector<std::string> names;
  for (const py::handle item : py::reinterpret_borrow<py::sequence>(value)) {
    if (!py::isinstance<py::str>(item))
      bad_argument(argument, "expected a list of body names (str)");
    names.push_back(item.cast<std::string>());
  }
  return names;
}

/// A list of paths: a sequence of them, or one.
std::vector<std::string> paths_argument(const py::handle& value, const std::string& argument) {
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
    return {path_argument(value, argument)};
  if (!py::isinstance<py::sequence>(value)) bad_argument(argument, "expected a list of file names");
  std::vector<std::string> paths;
  for (const py::handle item : py::reinterpret_borrow<py::sequence>(value)) {
    if (item.is_none()) bad_argument(argument, "expected a list of file names");
    paths.push_back(path_argument(item, argument));
  }
  return paths;
}

/// Sets the axis `a` of `f` from the Python value `v` (raising ValueError naming `where` for a
/// value of the wrong type or out of the axis' range).
void set_fidelity_field(Fidelity& f, const FidelityField& a, const py::handle& v,
                        const std::string& where) {
  const bool is_bool = py::isinstance<py::bool_>(v);
  const bool is_int = py::isinstance<py::int_>(v) && !is_bool;
  switch (a.type) {
    case FidelityFieldType::choice: {
      const std::string s = py::isinstance<py::str>(v) ? v.cast<std::string>() : "";
      if (!py::isinstance<py::str>(v)) bad_argument(where, "expected a string");
      if (s != a.choices[0] && s != a.choices[1])
        bad_argument(where, "expected " + accepted_values(a) + ", got '" + s + "'");
      a.set_choice(f, s == a.choices[0] ? 0 : 1);
      break;
    }
    case FidelityFieldType::integer: {
      if (!is_int) bad_argument(where, "expected an integer");
      const long long n = integer_argument<long long>(v, where);
      if (n < static_cast<long long>(a.lo) || n > static_cast<long long>(a.hi))
        bad_argument(where, "must be " + accepted_values(a));
      f.*a.integer = static_cast<int>(n);
      break;
    }
    case FidelityFieldType::number:
      if (!is_int && !py::isinstance<py::float_>(v)) bad_argument(where, "expected a number");
      f.*a.number = v.cast<double>();
      if (!in_range(a, f.*a.number)) bad_argument(where, "must be " + accepted_values(a));
      break;
    case FidelityFieldType::flag:
      if (!is_bool) bad_argument(where, "expected True or False");
      f.*a.flag = v.cast<bool>();
      break;
  }
}

/// The fidelity of a preset name, a fidelity YAML file, or a dict of the keys of a fidelity file
/// (`preset` first, then any axis); an unknown key, a value of the wrong type or out of range
/// raises ValueError naming `fidelity`.
Fidelity fidelity_argument(const py::handle& value) {
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
    return load_fidelity(path_argument(value, "fidelity"));
  if (!py::isinstance<py::dict>(value))
    bad_argument("fidelity", "expected a preset name, a fidelity YAML file or a dict");
  const py::dict d = py::reinterpret_borrow<py::dict>(value);
  const auto text = [&](const char* key, const std::string& fallback) {
    if (!d.contains(key)) return fallback;
    if (!py::isinstance<py::str>(d[key]))
      bad_argument(std::string("fidelity['") + key + "']", "expected a string");
    return d[key].cast<std::string>();
  };
  Fidelity f = fidelity_preset(text("preset", "minimal"));
  for (const auto& item : d) {
    if (!py::isinstance<py::str>(item.first)) bad_argument("fidelity", "keys must be strings");
    const std::string key = item.first.cast<std::string>();
    if (key == "preset") continue;
    const FidelityField* a = find_fidelity_field(key);
    if (!a) {
      std::string known = "preset";
      for (const FidelityField& k : kFidelityFields) known += std::string(", ") + k.key;
      bad_argument("fidelity", "unknown key '" + key + "' (known: " + known + ")");
    }
    set_fidelity_field(f, *a, item.second, "fidelity['" + key + "']");
  }
  f.name = d.size() == (d.contains("preset") ? 1u : 0u) ? f.preset : f.preset + " (modified)";
  validate(f, "fidelity");
  return f;
}

/// kFidelityFields as a list of dicts: key, unit, type, meaning, and for the numeric ones lo,
/// hi and zero_means (None or what a 0 means), for the choices their two names.
py::list fidelity_fields() {
  static const char* const kTypes[] = {"choice", "integer", "number", "flag"};
  py::list rows;
  for (const FidelityField& a : kFidelityFields) {
    py::dict row;
    row["key"] = a.key;
    row["unit"] = a.unit;
    row["type"] = kTypes[static_cast<int>(a.type)];
    row["meaning"] = a.meaning;
    if (a.type == FidelityFieldType::integer || a.type == FidelityFieldType::number) {
      row["lo"] = a.lo;
      row["hi"] = a.hi;
      row["zero_means"] = a.zero_means ? py::object(py::str(a.zero_means)) : py::none();
    }
    if (a.type == FidelityFieldType::choice)
      row["choices"] = py::make_tuple(a.choices[0], a.choices[1]);
    rows.append(row);
  }
  return rows;
}

/// A 1-D array of n doubles (copied).
py::array_t<double> vector_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// Poses as an (n, 3) array.
py::array_t<double> poses_array(const std::vector<Pose2>& poses) {
  py::array_t<double> a({static_cast<py::ssize_t>(poses.size()), py::ssize_t(3)});
  double* p = a.mutable_data();
  for (const Pose2& q : poses) {
    *p++ = q.x_m;
    *p++ = q.y_m;
    *p++ = q.theta_rad;
  }
  return a;
}

py::array_t<double> matrix_array(const std::array<std::array<double, 2>, 2>& m) {
  py::array_t<double> a({py::ssize_t(2), py::ssize_t(2)});
  double* p = a.mutable_data();
  for (const auto& row : m)
    for (double v : row) *p++ = v;
  return a;
}

/// The distributions of a swarm's robots, robot j at index j: endpoints (N, R, 3), mean_m
/// (R, 2), cov_m2 (R, 2, 2) and mean_theta_rad (R,) into `out`.
void add_swarm_prediction(py::dict& out, const Prediction& p) {
  const auto robots = static_cast<py::ssize_t>(p.robots());
  const auto samples = static_cast<py::ssize_t>(p.endpoints.size());
  py::array_t<double> endpoints({samples, robots, py::ssize_t(3)});
  py::array_t<double> mean({robots, py::ssize_t(2)}), theta(robots);
  py::array_t<double> cov({robots, py::ssize_t(2), py::ssize_t(2)});
  double* e = endpoints.mutable_data();
  for (py::ssize_t i = 0; i < samples; ++i)
    for (py::ssize_t j = 0; j < robots; ++j) {
      const Pose2& q = p.robot(std::size_t(j)).endpoints[std::size_t(i)];
      *e++ = q.x_m;
      *e++ = q.y_m;
      *e++ = q.theta_rad;
    }
  double *m = mean.mutable_data(), *c = cov.mutable_data(), *t = theta.mutable_data();
  for (py::ssize_t j = 0; j < robots; ++j) {
    const PoseDistribution& d = p.robot(std::size_t(j));
    *m++ = d.mean_m[0];
    *m++ = d.mean_m[1];
    for (const auto& row : d.cov_m2)
      for (double v : row) *c++ = v;
    *t++ = d.mean_theta_rad;
  }
  out["endpoints"] = endpoints;
  out["mean_m"] = mean;
  out["cov_m2"] = cov;
  out["mean_theta_rad"] = theta;
}

/// A calibration as a dict: the YAML that load_calibration reads, parsed by PyYAML.
py::dict calibration_dict(const Calibration& c) {
  const std::string text = format_calibration_yaml(c);
  return py::module_::import("yaml").attr("safe_load")(text);
}

/// A loaded scene with the simulator of its fidelity (for the healthy robot; a fault makes its
/// own). Immutable once made, so it can be shared by Python threads.
class PyScene {
 public:
  PyScene(const py::handle& fidelity, const py::handle& robot, const py::handle& arena,
          const py::handle& calibration, const std::string& controller) {
    SceneFiles files{path_argument(robot, "robot"), path_argument(arena, "arena"),
                     path_argument(calibration, "calibration"), "minimal", controller};
    std::optional<Fidelity> f;
    if (py::isinstance<py::str>(fidelity) || py::hasattr(fidelity, "__fspath__"))
      files.fidelity = path_argument(fidelity, "fidelity");
    else
      f = fidelity_argument(fidelity);
    auto scene = std::make_shared<Scene>();
    {
      py::gil_scoped_release release;
      *scene = load_scene(files);
      if (f) scene->fidelity = *f;
      scene_ = scene;
      healthy_ = make_simulator(scene_);
    }
  }

  const Scene& scene() const { return *scene_; }

  py::dict fidelity() const {
    py::dict d;
    visit_axes(scene_->fidelity, [&d](const char* key, const auto& v) { d[key] = v; });
    return d;
  }

  py::dict predict(const py::handle& pose, double horizon_s, const py::handle& samples,
                   const py::handle& seed, const py::handle& threads, const py::handle& start_sigma,
                   const py::handle& fault, double t0_s) const {
    bool swarm = false;
    const std::vector<Pose2> poses = robot_poses_argument(pose, "pose", swarm);
    PredictionRequest request{poses.front(), horizon_s, integer_argument<int>(samples, "samples"),
                              integer_argument<std::uint64_t>(seed, "seed"),
                              integer_argument<int>(threads, "threads")};
    request.others.assign(poses.begin() + 1, poses.end());
    request.t0_s = t0_s;
    request.start_position_sd_m = scene_->calibration.spread.placed_start_position_sd_m;
    request.start_heading_sd_rad = scene_->calibration.spread.placed_start_heading_sd_rad;
    if (!start_sigma.is_none()) {
      const DoubleArray s = finite_array(start_sigma, "start_sigma");
      if (s.ndim() != 1 || s.shape(0) != 2)
        bad_argument(
            "start_sigma",
            "expected (position_sd_m, heading_sd_rad), shape (2,), got shape " + shape_text(s));
      request.start_position_sd_m = s.data()[0];
      request.start_heading_sd_rad = s.data()[1];
    }
    validate(request);
    const Faults faults = faults_argument(fault);
    require_fault_robots(faults, static_cast<int>(poses.size()));
    const Prediction p = interruptible([&](const std::atomic<bool>* cancel) {
      PredictionRequest r = request;
      r.cancel = cancel;
      const auto faulty = simulator_with(faults);
      const Simulator& simulator = faulty ? *faulty : *healthy_;
      require_swarm_start(simulator, r);
      return foresight::predict(simulator, r);
    });
    py::dict out;
    if (swarm) {
      add_swarm_prediction(out, p);
    } else {
      out["endpoints"] = poses_array(p.endpoints);
      out["mean_m"] = vector_array({p.mean_m[0], p.mean_m[1]});
      out["cov_m2"] = matrix_array(p.cov_m2);
      out["mean_theta_rad"] = p.mean_theta_rad;
    }
    out["horizon_s"] = p.horizon_s;
    out["threads"] = p.threads_used;
    return out;
  }

  py::object simulate(const py::handle& pose, double duration_s, const py::handle& seed_value,
                      const py::handle& fault) const {
    const auto seed = integer_argument<std::uint64_t>(seed_value, "seed");
    bool swarm = false;
    const std::vector<Pose2> poses = robot_poses_argument(pose, "pose", swarm);
    PredictionRequest request;  // one rollout: the checks of a prediction of one sample
    request.start = poses.front();
    request.others.assign(poses.begin() + 1, poses.end());
    request.horizon_s = duration_s;
    request.samples = 1;
    try {
      validate(request);
    } catch (const FieldError& e) {
      if (e.field() == "horizon_s") bad_argument("duration_s", e.problem());
      throw;
    }
    const Faults faults = faults_argument(fault);
    require_fault_robots(faults, static_cast<int>(poses.size()));
    std::vector<std::vector<TraceRow>> traces;
    {
      py::gil_scoped_release release;
      const auto faulty = simulator_with(faults);
      const Simulator& simulator = faulty ? *faulty : *healthy_;
      if (swarm) {
        require_swarm_start(simulator, request);
        traces = swarm_rollout_trace(simulator, poses, duration_s, seed);
      } else {
        traces.push_back(rollout_trace(simulator, request.start, duration_s, seed));
      }
    }
    if (!swarm) return trace_dict(request.start, traces.front());
    py::list out;  // a trace a robot
    for (std::size_t j = 0; j < traces.size(); ++j) out.append(trace_dict(poses[j], traces[j]));
    return std::move(out);
  }

  py::dict detect(const py::handle& tracking, const py::handle& t_s, const py::handle& poses,
                  double period_s, const py::handle& samples, const py::handle& smooth_windows,
                  const std::string& score, std::optional<double> threshold,
                  std::optional<double> false_alarm_rate_per_h, double max_gap_s,
                  std::optional<double> position_noise_m, std::optional<double> start_s,
                  const py::handle& seed, const py::handle& threads, const std::string& body,
                  const std::string& up, bool endpoints) const {
    const DetectorSettings s =
        settings_of({period_s, samples, smooth_windows, score, threshold, false_alarm_rate_per_h,
                     max_gap_s, position_noise_m, start_s, seed, threads, endpoints});
    const bool from_file = !tracking.is_none();
    if (from_file == (!t_s.is_none() || !poses.is_none()))
      bad_argument("tracking", "give a tracking file, or the arrays t_s and poses, not both");
    DetectionRun run;
    if (from_file) {
      const std::string path = path_argument(tracking, "tracking");
      const UpAxis axis = parse_up_axis(up);
      run = interruptible([&](const std::atomic<bool>* cancel) {
        DetectorSettings settings = s;
        settings.cancel = cancel;
        const std::unique_ptr<TrackStream> stream =
            open_track_stream(path, body, axis, scene_->calibration.tracking);
        return foresight::detect(*healthy_, *stream, settings);
      });
    } else {
      const RobotTrack track = track_argument(t_s, poses);
      run = interruptible([&](const std::atomic<bool>* cancel) {
        DetectorSettings settings = s;
        settings.cancel = cancel;
        return foresight::detect(*healthy_, track, settings);
      });
    }
    return windows_dict(run, endpoints);
  }

  py::dict detect_swarm(const py::handle& tracking, const py::handle& bodies,
                        const std::string& neighbours, double period_s, const py::handle& samples,
                        const py::handle& smooth_windows, const std::string& score,
                        std::optional<double> threshold,
                        std::optional<double> false_alarm_rate_per_h, double max_gap_s,
                        std::optional<double> position_noise_m, std::optional<double> start_s,
                        const py::handle& seed, const py::handle& threads, const std::string& up,
                        bool endpoints) const {
    const DetectorSettings s =
        settings_of({period_s, samples, smooth_windows, score, threshold, false_alarm_rate_per_h,
                     max_gap_s, position_noise_m, start_s, seed, threads, endpoints});
    const NeighbourModel model = parse_neighbour_model(neighbours);
    const std::string path = path_argument(tracking, "tracking");
    if (path.empty()) bad_argument("tracking", "expected a tracking file");
    BodyStreamOptions options;
    options.bodies = names_argument(bodies, "bodies");
    check_swarm_bodies(options.bodies);  // before the stream's own checks, which name --body
    options.up = parse_up_axis(up);
    options.pivot = scene_->calibration.tracking;
    const SwarmDetectionRun run = interruptible([&](const std::atomic<bool>* cancel) {
      DetectorSettings settings = s;
      settings.cancel = cancel;
      const std::unique_ptr<BodyStream> stream = open_body_stream(path, options);
      return foresight::detect_swarm(*healthy_, *stream, options.bodies, settings, model);
    });
    py::dict out;
    for (std::size_t k = 0; k < run.bodies.size(); ++k)
      out[py::str(run.bodies[k])] = windows_dict(run.robots[k], endpoints);
    return out;
  }

 private:
  /// The detector's arguments of detect and detect_swarm, as Python gave them.
  struct DetectArguments {
    double period_s;
    const py::handle& samples;
    const py::handle& smooth_windows;
    const std::string& score;
    std::optional<double> threshold, false_alarm_rate_per_h;
    double max_gap_s;
    std::optional<double> position_noise_m, start_s;
    const py::handle& seed;
    const py::handle& threads;
    bool endpoints;
  };

  /// The validated settings of `a` with the scene's calibration (ValueError naming the argument
  /// at fault).
  DetectorSettings settings_of(const DetectArguments& a) const {
    DetectorChoices c;
    c.period_s = a.period_s;
    c.samples = integer_argument<int>(a.samples, "samples");
    c.smooth_windows = integer_argument<int>(a.smooth_windows, "smooth_windows");
    c.score = parse_detection_score(a.score);
    c.threshold = a.threshold;
    c.false_alarm_rate_per_h = a.false_alarm_rate_per_h;
    c.max_gap_s = a.max_gap_s;
    c.position_noise_m = a.position_noise_m;
    c.seed = integer_argument<std::uint64_t>(a.seed, "seed");
    c.threads = integer_argument<int>(a.threads, "threads");
    DetectorSettings s = detector_settings(c, scene_->calibration.spread);
    s.start_s = a.start_s;
    s.keep_endpoints = a.endpoints;
    validate(s);
    return s;
  }

  /// The faults of a `fault` argument: one text of the `--fault` grammar, or a sequence of
  /// them (as `--fault` repeated).
  static Faults faults_argument(const py::handle& fault) {
    if (fault.is_none()) return {};
    if (py::isinstance<py::str>(fault)) return parse_faults(fault.cast<std::string>());
    if (!py::isinstance<py::sequence>(fault))
      bad_argument("fault", "expected a str such as 'left=0.85@60' or a sequence of them");
    std::vector<std::string> texts;
    for (const py::handle item : fault) {
      if (!py::isinstance<py::str>(item))
        bad_argument("fault", "expected a str such as 'left=0.85@60' or a sequence of them");
      texts.push_back(item.cast<std::string>());
    }
    return parse_faults(texts);
  }

  /// The simulator of the scene with `faults`, or null for a healthy robot.
  std::unique_ptr<Simulator> simulator_with(const Faults& faults) const {
    if (faults.healthy()) return nullptr;
    Scene faulty = *scene_;
    faulty.faults = faults;
    return make_simulator(faulty);
  }

  /// The robot track of tracked poses (the tracker's pivot, as a pose CSV holds them) moved to
  /// the robot centre with the calibration's pivot.
  RobotTrack track_argument(const py::handle& t_s, const py::handle& poses) const {
    if (t_s.is_none() || poses.is_none()) bad_argument("poses", "give both t_s and poses");
    const DoubleArray t = finite_array(t_s, "t_s");
    const DoubleArray p = finite_array(poses, "poses");
    if (t.ndim() != 1) bad_argument("t_s", "expected shape (n,), got shape " + shape_text(t));
    if (p.ndim() != 2 || p.shape(1) != 3 || p.shape(0) != t.shape(0)) {
      bad_argument("poses", "expected shape (n, 3) with n = len(t_s) = " +
                                std::to_string(t.shape(0)) + ", got shape " + shape_text(p));
    }
    if (t.shape(0) < 2) bad_argument("t_s", "needs at least two frames");
    std::vector<TimedPose> tracked;
    for (py::ssize_t i = 0; i < t.shape(0); ++i) {
      const double* q = p.data() + 3 * i;
      if (i > 0 && !(t.data()[i] > t.data()[i - 1]))
        bad_argument("t_s", "times must increase strictly (t_s[" + std::to_string(i) + "])");
      tracked.push_back({t.data()[i], {q[0], q[1], q[2]}});
    }
    return robot_track(tracked, scene_->calibration.tracking, "poses");
  }

  /// A trace as arrays, one per TraceField::array (trace_fields()): t_s and pose with the
  /// start as row 0 (n + 1 rows), the integer ones (ir, command_steps_s) n rows.
  static py::dict trace_dict(const Pose2& start, const std::vector<TraceRow>& trace) {
    const auto n = static_cast<py::ssize_t>(trace.size());
    std::vector<std::string> arrays;
    for (const TraceField& f : trace_fields())
      if (arrays.empty() || arrays.back() != f.array) arrays.emplace_back(f.array);
    py::dict out;
    for (const std::string& name : arrays) {
      std::vector<const TraceField*> columns;
      for (const TraceField& f : trace_fields())
        if (name == f.array) columns.push_back(&f);
      const bool at_start = columns.front()->at_start, integer = columns.front()->integer;
      const py::ssize_t rows = n + (at_start ? 1 : 0);
      std::vector<py::ssize_t> shape{rows};
      if (columns.front()->column >= 0) shape.push_back(static_cast<py::ssize_t>(columns.size()));
      TraceRow first;
      first.pose = start;
      const auto fill = [&](auto array) {
        auto* p = array.mutable_data();
        for (py::ssize_t k = 0; k < rows; ++k) {
          const TraceRow& r =
              at_start ? (k == 0 ? first : trace[std::size_t(k - 1)]) : trace[std::size_t(k)];
          for (const TraceField* f : columns) *p++ = static_cast<decltype(+*p)>(f->value(r));
        }
        return py::object(std::move(array));
      };
      out[name.c_str()] =
          integer ? fill(py::array_t<int>(shape)) : fill(py::array_t<double>(shape));
    }
    return out;
  }

  /// The fields of window_fields() that the module returns (kWindowPython), an array each
  /// (a list for a text): float arrays NaN where a skipped window has no value, int64 for an
  /// integer, uint64 for the seed, bool for a flag.
  static py::object window_column(const WindowField& f, const std::vector<DetectionWindow>& ws) {
    const auto n = static_cast<py::ssize_t>(ws.size());
    const auto fill = [&](auto array, auto get) {
      auto* p = array.mutable_data();
      for (py::ssize_t i = 0; i < n; ++i) p[i] = get(ws[static_cast<std::size_t>(i)]);
      return py::object(std::move(array));
    };
    switch (f.type) {
      case WindowFieldType::integer:
        return fill(py::array_t<std::int64_t>(n), [&](const DetectionWindow& w) {
          return static_cast<std::int64_t>(f.value(w));
        });
      case WindowFieldType::unsigned_integer:
        return fill(py::array_t<std::uint64_t>(n),
                    [&](const DetectionWindow& w) { return unsigned_value(f, w); });
      case WindowFieldType::flag:
        return fill(py::array_t<bool>(n),
                    [&](const DetectionWindow& w) { return f.value(w) != 0.0; });
      case WindowFieldType::number:
        return fill(py::array_t<double>(n), [&](const DetectionWindow& w) {
          const bool blank = w.skipped && f.defined == WindowFieldDefined::scored;
          return blank ? std::nan("") : f.value(w);
        });
      case WindowFieldType::text:
        break;
    }
    py::list texts;
    for (const DetectionWindow& w : ws) texts.append(text_value(f, w));
    return std::move(texts);
  }

  static py::dict windows_dict(const DetectionRun& run, bool endpoints) {
    const auto n = static_cast<py::ssize_t>(run.windows.size());
    const double nan = std::nan("");
    py::dict out;
    out["source"] = run.source;
    out["period_s"] = run.settings.period_s;
    out["horizon_s"] = run.horizon_s;
    out["score_name"] = to_string(run.settings.score);
    out["threshold"] = run.settings.threshold;
    out["first_alarm_s"] = run.first_alarm_s ? py::cast(*run.first_alarm_s) : py::none();
    for (const WindowField& f : window_fields())
      if ((f.writers & kWindowPython) != 0) out[f.name] = window_column(f, run.windows);
    if (endpoints) {
      const auto samples = static_cast<py::ssize_t>(run.settings.samples);
      py::array_t<double> e({n, samples, py::ssize_t(3)});
      double* p = e.mutable_data();
      for (const DetectionWindow& w : run.windows) {
        for (py::ssize_t k = 0; k < samples; ++k) {
          const bool have = static_cast<std::size_t>(k) < w.endpoints.size();
          const Pose2& q = have ? w.endpoints[static_cast<std::size_t>(k)] : Pose2{};
          *p++ = have ? q.x_m : nan;
          *p++ = have ? q.y_m : nan;
          *p++ = have ? q.theta_rad : nan;
        }
      }
      out["endpoints"] = e;
    }
    return out;
  }

  std::shared_ptr<const Scene> scene_;
  std::shared_ptr<const Simulator> healthy_;
};

/// The base calibration of a refit: None (the shipped one), "none" (nothing fitted) or a file.
Calibration base_calibration(const py::handle& value) {
  const std::string path = path_argument(value, "calibration");
  if (path == "none") return Calibration{};
  return load_calibration(or_shipped(path, default_calibration_yaml));
}

/// How a calibration made from Python says where it comes from.
std::string produced_by(const Calibration& base, const std::string& call) {
  const std::string here = "python: foresight." + call;
  return base.produced_by.empty() ? here : base.produced_by + " && " + here;
}

py::dict calibrate_ir(const py::handle& sweep, const std::string& surface, bool pooled,
                      const std::string& model, const py::handle& rays_per_sensor,
                      const py::handle& calibration) {
  const std::string sweep_file = path_argument(sweep, "sweep");
  if (sweep_file.empty()) bad_argument("sweep", "expected a file name");
  IrRefitOptions options;
  options.surface = surface;
  options.pooled = pooled;
  options.models = parse_ir_models(model);
  options.rays_per_sensor = integer_argument<int>(rays_per_sensor, "rays_per_sensor");
  Calibration base = base_calibration(calibration);
  IrRefit refit;
  {
    py::gil_scoped_release release;
    const std::vector<SweepReading> readings = read_sweep(sweep_file);
    refit = refit_ir(readings, options, std::move(base), sweep_file);
  }
  refit.calibration.produced_by =
      produced_by(refit.calibration, "calibrate_ir('" + sweep_file + "', model='" + model + "')");
  return calibration_dict(refit.calibration);
}

py::dict calibrate_motion(const py::handle& tracking_files, const py::handle& onboard_files,
                          const std::string& body, const std::string& up, const py::handle& robot,
                          const py::handle& arena, const py::handle& calibration) {
  const std::vector<std::string> tracking = paths_argument(tracking_files, "tracking");
  const std::vector<std::string> onboard = paths_argument(onboard_files, "onboard");
  const std::string robot_file = path_argument(robot, "robot");
  const std::string arena_file = path_argument(arena, "arena");
  Calibration base = base_calibration(calibration);
  const UpAxis axis = parse_up_axis(up);
  MotionRefit refit;
  {
    py::gil_scoped_release release;
    const std::vector<MotionRun> runs = load_motion_runs(tracking, onboard, body, axis);
    const RobotModel nominal = load_robot(or_shipped(robot_file, default_robot_urdf));
    const Arena walls = load_arena(or_shipped(arena_file, default_arena_urdf));
    refit = refit_motion(runs, nominal, walls, std::move(base), tracking.front());
  }
  refit.calibration.produced_by = produced_by(
      refit.calibration, "calibrate_motion(" + std::to_string(tracking.size()) + " runs)");
  return calibration_dict(refit.calibration);
}

py::dict calibrate_spread(const py::handle& runs, const py::handle& repeats,
                          const py::handle& fidelity, const std::vector<double>& periods_s,
                          const py::handle& samples, const py::handle& seed,
                          const py::handle& threads, double max_gap_s, double gain_time_s,
                          std::optional<double> tail_dof, const std::string& body,
                          const std::string& up, const py::handle& calibration) {
  const std::string manifest = path_argument(runs, "runs");
  const std::vector<std::string> repeat_files =
      repeats.is_none() ? std::vector<std::string>{} : paths_argument(repeats, "repeats");
  if (manifest.empty() && repeat_files.empty())
    bad_argument("runs", "give a manifest of runs, or repeats, or both");
  const SpreadRefitOptions options{periods_s,
                                   integer_argument<int>(samples, "samples"),
                                   integer_argument<std::uint64_t>(seed, "seed"),
                                   integer_argument<int>(threads, "threads"),
                                   max_gap_s,
                                   gain_time_s,
                                   tail_dof};
  const PyScene scene(fidelity, py::none(), py::none(), calibration, "braitenberg");
  const UpAxis axis = parse_up_axis(up);
  SpreadRefit refit;
  {
    py::gil_scoped_release release;
    const std::vector<LabelledTrack> tracks =
        load_labelled_runs(manifest, repeat_files, body, axis, scene.scene().calibration.tracking);
    refit = refit_spread(scene.scene(), tracks, repeat_files.size(), options,
                         manifest.empty() ? repeat_files.front() : manifest,
                         repeat_files.empty() ? std::string() : repeat_files.front());
  }
  refit.calibration.produced_by = produced_by(
      refit.calibration, "calibrate_spread(" + std::to_string(repeat_files.size()) + " repeats" +
                             (manifest.empty() ? "" : ", '" + manifest + "'") + ")");
  return calibration_dict(refit.calibration);
}

/// The Scene class: a loaded scene and its calls.
void add_scene_class(py::module_& m) {
  py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene",
                                                "A robot, arena, calibration, fidelity and "
                                                "controller, loaded once and shared by calls.")
      .def(py::init<const py::handle&, const py::handle&, const py::handle&, const py::handle&,
                    const std::string&>(),
           py::arg("fidelity") = "minimal", py::arg("robot") = py::none(),
           py::arg("arena") = py::none(), py::arg("calibration") = py::none(),
           py::arg("controller") = "braitenberg",
           "fidelity: a preset (minimal, raycast, dynamic), a fidelity YAML file or a dict of "
           "its keys; robot, arena, calibration: files (None: the shipped ones).")
      .def_property_readonly("fidelity", &PyScene::fidelity, "The fidelity's axes, as a dict.")
      .def_property_readonly(
          "robot", [](const PyScene& s) { return s.scene().robot.source; }, "The robot URDF.")
      .def_property_readonly(
          "arena", [](const PyScene& s) { return s.scene().arena.source; }, "The arena URDF.")
      .def_property_readonly(
          "calibration", [](const PyScene& s) { return s.scene().calibration.source; },
          "The calibration file.")
      .def_property_readonly(
          "controller", [](const PyScene& s) { return s.scene().controller->name(); },
          "The controller's name.")
      .def_property_readonly(
          "arena_radius_m", [](const PyScene& s) { return s.scene().arena.radius_m; },
          "Inner radius of the arena wall (m).")
      .def("predict", &PyScene::predict, py::arg("pose"), py::arg("horizon_s") = 5.0,
           py::arg("samples") = 100, py::arg("seed") = 1, py::arg("threads") = 0,
           py::arg("start_sigma") = py::none(), py::arg("fault") = "", py::arg("t0_s") = 0.0,
           "N noisy rollouts from pose (x_m, y_m, theta_rad) over horizon_s: a dict with "
           "endpoints (N, 3), mean_m (2,), cov_m2 (2, 2), mean_theta_rad, horizon_s, threads. "
           "A swarm: pose an (R, 3) array, one robot a row (epuck1, epuck2, ...), simulated "
           "together: endpoints (N, R, 3), mean_m (R, 2), cov_m2 (R, 2, 2), mean_theta_rad (R,). "
           "start_sigma (position_sd_m, heading_sd_rad): the start's uncertainty (None: the "
           "calibration's hand-placed start). fault: the command's --fault text, e.g. "
           "'left=0.85@60' or 'ir3=dead@30', or a list of them (in a swarm 'epuck2:left=0.85' "
           "hits robot 2 only); t0_s: the run time at which the rollouts start (the faults' "
           "onsets are run times).")
      .def("simulate", &PyScene::simulate, py::arg("pose"), py::arg("duration_s") = 10.0,
           py::arg("seed") = 1, py::arg("fault") = "",
           "One rollout: a dict with t_s (n+1,), pose (n+1, 3), ir (n, 8) readings and "
           "command_steps_s (n, 2), one row per 10 ms control step (pose row 0: the start). "
           "A swarm (pose an (R, 3) array): its robots simulated together, a list of R such "
           "dicts, robot j's at index j.")
      .def("detect", &PyScene::detect, py::arg("tracking") = py::none(), py::kw_only(),
           py::arg("t_s") = py::none(), py::arg("poses") = py::none(), py::arg("period_s") = 10.0,
           py::arg("samples") = 100, py::arg("smooth_windows") = 3, py::arg("score") = "surprise",
           py::arg("threshold") = py::none(), py::arg("false_alarm_rate_per_h") = py::none(),
           py::arg("max_gap_s") = 0.2, py::arg("position_noise_m") = py::none(),
           py::arg("start_s") = py::none(), py::arg("seed") = 1, py::arg("threads") = 0,
           py::arg("body") = "epuck", py::arg("up") = "y", py::arg("endpoints") = false,
           "Fault detection over a tracking file (Motive CSV, pose CSV or frame lines) or over "
           "arrays t_s (n,) and poses (n, 3) as the tracker sees them (as a pose CSV holds them: "
           "the "
           "tracked pivot, moved to the robot centre with the calibration's pivot): a dict of the "
           "windows, one "
           "array per field of `foresight detect --out` (NaN where a window is skipped), with "
           "first_alarm_s, threshold and score_name; endpoints=True adds the predicted "
           "endpoints (windows, samples, 3).")
      .def("detect_swarm", &PyScene::detect_swarm, py::arg("tracking"), py::kw_only(),
           py::arg("bodies"), py::arg("neighbours") = to_string(kDefaultNeighbourModel),
           py::arg("period_s") = 10.0, py::arg("samples") = 100, py::arg("smooth_windows") = 3,
           py::arg("score") = "surprise", py::arg("threshold") = py::none(),
           py::arg("false_alarm_rate_per_h") = py::none(), py::arg("max_gap_s") = 0.2,
           py::arg("position_noise_m") = py::none(), py::arg("start_s") = py::none(),
           py::arg("seed") = 1, py::arg("threads") = 0, py::arg("up") = "y",
           py::arg("endpoints") = false,
           "Fault detection over a tracked swarm (`foresight detect --swarm`): the robots named "
           "in bodies (a list of the tracking file's bodies), each window's prediction of a robot "
           "accounting for the others as neighbours says ('replayed': they follow their tracked "
           "paths through the window; 'simulated': they are simulated too). A dict of the "
           "bodies in their order, each the dict of detect for that robot (its windows, "
           "first_alarm_s, threshold, score_name; endpoints=True adds its predicted endpoints).");
}

/// The module-level calls of the contract: predict and simulate with the shipped robot and
/// arena, and the calibrations.
void add_module_calls(py::module_& m) {
  m.def("fidelity_fields", &fidelity_fields,
        "The axes of a fidelity (the keys of a fidelity dict or file): a list of dicts with key, "
        "unit, type, meaning, and lo, hi, zero_means or choices.");
  // The contract's module-level calls: the shipped robot, arena and calibration, or those given.
  m.def(
      "predict",
      [](const py::handle& pose, double horizon_s, const py::handle& samples,
         const py::handle& seed, const py::handle& threads, const py::handle& start_sigma,
         const py::handle& fault, double t0_s, const py::handle& fidelity,
         const py::handle& calibration) {
        const PyScene scene(fidelity, py::none(), py::none(), calibration, "braitenberg");
        return scene.predict(pose, horizon_s, samples, seed, threads, start_sigma, fault, t0_s);
      },
      py::arg("pose"), py::arg("horizon_s") = 5.0, py::arg("samples") = 100, py::arg("seed") = 1,
      py::arg("threads") = 0, py::arg("start_sigma") = py::none(), py::arg("fault") = "",
      py::arg("t0_s") = 0.0, py::arg("fidelity") = "minimal", py::arg("calibration") = py::none(),
      "Scene(fidelity, calibration=calibration).predict(...): the shipped robot and arena.");
  m.def(
      "simulate",
      [](const py::handle& pose, double duration_s, const py::handle& seed, const py::handle& fault,
         const py::handle& fidelity, const py::handle& calibration) {
        const PyScene scene(fidelity, py::none(), py::none(), calibration, "braitenberg");
        return scene.simulate(pose, duration_s, seed, fault);
      },
      py::arg("pose"), py::arg("duration_s") = 10.0, py::arg("seed") = 1, py::arg("fault") = "",
      py::arg("fidelity") = "minimal", py::arg("calibration") = py::none(),
      "Scene(fidelity, calibration=calibration).simulate(...): the shipped robot and arena.");

  m.def("calibrate_ir", &calibrate_ir, py::arg("sweep"), py::arg("surface") = "arena_wall",
        py::arg("pooled") = false, py::arg("model") = "both", py::arg("rays_per_sensor") = 0,
        py::arg("calibration") = py::none(),
        "Fits the IR models (lookup, ray or both) to a sweep CSV, keeping the other sections "
        "of calibration (None: the shipped one; 'none': nothing fitted); returns the "
        "calibration as a dict (the YAML `foresight calibrate ir` writes).");
  m.def("calibrate_motion", &calibrate_motion, py::arg("tracking"), py::arg("onboard"),
        py::arg("body") = "epuck", py::arg("up") = "y", py::arg("robot") = py::none(),
        py::arg("arena") = py::none(), py::arg("calibration") = py::none(),
        "Fits wheel geometry, motor lag, wheel noise and the tracked pivot to tracked runs and "
        "their on-board logs (paired in order); returns the calibration as a dict.");
  m.def("calibrate_spread", &calibrate_spread, py::arg("runs") = py::none(),
        py::arg("repeats") = py::none(), py::arg("fidelity") = "minimal",
        py::arg("periods_s") = std::vector<double>{5.0, 10.0}, py::arg("samples") = 100,
        py::arg("seed") = 1, py::arg("threads") = 0, py::arg("max_gap_s") = 0.2,
        py::arg("gain_time_s") = 0.0, py::arg("tail_dof") = py::none(), py::arg("body") = "epuck",
        py::arg("up") = "y", py::arg("calibration") = py::none(),
        "Fits the spread section (the tracking's noise, the hand-placed start's spread and the "
        "fidelity's process noise) to the healthy windows of a run manifest CSV and of repeats "
        "(healthy runs from one hand-placed start), as `foresight calibrate spread`; tail_dof "
        "None: chosen among the candidates. Returns the calibration as a dict.");
}

}  // namespace
}  // namespace foresight::python

PYBIND11_MODULE(foresight, m) {
  namespace fp = foresight::python;
  m.doc() =
      "foresight: predict an e-puck by simulation, study the reality gap, detect faults.\n"
      "SI units throughout: poses are (x_m, y_m, theta_rad). The same seed gives the same bits "
      "as the foresight command, for any thread count.";
  m.attr("__version__") = "0.1.0";

  // pybind11's translators take the exception_ptr by value.
  py::register_exception_translator([](std::exception_ptr p) {  // NOLINT(performance-*)
    try {
      if (p) std::rethrow_exception(p);
    } catch (const foresight::FieldError& e) {
      PyErr_SetString(PyExc_ValueError, (fp::argument_of(e.field()) + ": " + e.problem()).c_str());
    } catch (const foresight::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("controller_names", &foresight::controller_names, "The controllers a scene can run.");

  foresight::python::add_scene_class(m);
  foresight::python::add_module_calls(m);
}
