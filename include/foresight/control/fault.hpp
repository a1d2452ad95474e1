#pragma once
/// \file Faults of the simulated robot, as data: what fails (a wheel, an IR sensor, the
/// controller's output), how, and from which run time on.
///
/// The text form, as `--fault` and the Python module's `fault=` take it (items separated by
/// commas, and `--fault` repeatable; "" or "none" is healthy):
///
///   fault  := [ "epuck" K ":" ] what [ "@" ONSET [ "s" ] ]
///                                                K: the robot of a swarm it hits (1, 2, ... in the
///                                                order of the starts), without it every robot;
///                                                ONSET: run time in seconds, finite, >= 0
///   what   := WHEEL "=" SCALE                    the wheel's command times SCALE, in [0, 2]
///           | WHEEL "=stuck"                     the wheel does not turn, whatever it is told
///           | "bias=" WHEEL ":" STEPS            STEPS steps/s (signed, within +-2000) added to
///                                                the wheel's command after the control law
///           | "ir" I "=dead"                     IR sensor I (0..7) reads kDeadIrReading
///           | "ir" I "=stuck"                    IR sensor I holds the reading it had at the onset
///           | "ir" I "=noisy:" SD                extra Gaussian noise of SD counts, in (0, 4095]
///   WHEEL  := "left" | "right"
///
/// e.g. `left=0.85` (the recorded fault, from t = 0), `left=0.85@60`, `ir3=dead@30`,
/// `bias=right:-40@10s`, `left=0.9,ir5=noisy:25@20`, `epuck3:left=0.85@60`.
///
/// What the faults do at a control step, with the faults whose onset has come:
///   command = clamp(round((law + bias) * scale), -1000, 1000) per wheel (rounded half away
///   from zero, as the firmware does): the command the robot gives and logs (the recorded fault
///   was a firmware scale); several scales of one wheel multiply, biases add;
///   a stuck wheel's speed is 0 (its motor neither turns nor creeps with noise), whatever the
///   command, which the robot still gives and logs;
///   an IR sensor's reading as the controller sees (and logs) it, from the sensor's first refresh
///   at or after the onset: dead wins over stuck, stuck over noisy; noisy SDs add in quadrature:
///     dead:  kDeadIrReading;
///     stuck: the reading it gave at its last refresh before (its first reading when the rollout
///            starts after the onset);
///     noisy: clamp(round(reading + SD n), 0, 4095), n ~ N(0, 1) drawn at each refresh from the
///            rollout's fault stream (a stream of the seed apart from the rollout's own),
///            so that the rollout's other draws are those of the healthy robot, and a seed fixes
///            the bits whatever the thread count.
/// A fault's onset is a run time: a rollout that starts at run time t0 (StartPose::t0_s)
/// applies it from its first control step k with t0 + k * 10 ms >= onset.
#include <string>
#include <vector>

#include "foresight/export.hpp"

namespace foresight {

/// What a dead e-puck proximity sensor reads. The e-puck reports each sensor as the difference
/// between its photodiode's reading with the IR emitter on and with it off (the ambient light
/// cancels): with a dead emitter or a dead receiver the two are equal, so the reading is 0, a
/// constant without noise (below the floor value of a working sensor with nothing in sight).
inline constexpr int kDeadIrReading = 0;

/// At most this many faults in one list.
inline constexpr int kMaxFaults = 64;

enum class FaultKind {
  wheel_scale,  ///< value: the scale of the wheel's command, in [0, 2]
  wheel_stuck,  ///< the wheel does not turn
  wheel_bias,   ///< value: steps/s added to the wheel's command, within +-2000
  ir_dead,      ///< the sensor reads kDeadIrReading
  ir_stuck,     ///< the sensor holds its reading
  ir_noisy,     ///< value: the SD (counts) of extra Gaussian noise, in (0, 4095]
};

/// Which wheel a wheel fault hits (Fault::target).
inline constexpr int kLeftWheel = 0;
inline constexpr int kRightWheel = 1;

/// A fault's robot when it hits every robot of a swarm (Fault::robot).
inline constexpr int kEveryRobot = -1;
/// The most robots a swarm fault may name (epuck1 .. epuck<kMaxFaultRobot>).
inline constexpr int kMaxFaultRobot = 100000;

/// One fault: kind, target (a wheel: kLeftWheel or kRightWheel; a sensor: its index 0..7),
/// value (see FaultKind), onset (run time, s) and robot (0-based index of the robot of a swarm
/// it hits, or kEveryRobot).
struct Fault {
  FaultKind kind = FaultKind::wheel_scale;
  int target = kLeftWheel;
  double value = 1.0;
  double onset_s = 0.0;
  int robot = kEveryRobot;
  bool operator==(const Fault& o) const {
    return kind == o.kind && target == o.target && value == o.value && onset_s == o.onset_s &&
           robot == o.robot;
  }
};

/// The faults of a simulated robot, in the order given; none: the healthy robot.
struct Faults {
  std::vector<Fault> list;
  bool healthy() const { return list.empty(); }
  /// The faults that hit robot `robot` (0-based) of a swarm: those naming it and those naming
  /// none, in order.
  Faults of_robot(int robot) const {
    Faults out;
    for (const Fault& f : list)
      if (f.robot == kEveryRobot || f.robot == robot) out.list.push_back(f);
    return out;
  }
  /// The highest robot index a fault names (kEveryRobot when none names one).
  int highest_robot() const {
    int r = kEveryRobot;
    for (const Fault& f : list) r = f.robot > r ? f.robot : r;
    return r;
  }
};

/// Parses the text form above. Throws FieldError("fault", ...) naming the bad item: an unknown
/// target or kind, a number that is not one or is out of range, a bad onset, more than
/// kMaxFaults faults.
FORESIGHT_API Faults parse_faults(const std::string& text);
/// The faults of every text in turn (a repeated `--fault`), as one list.
FORESIGHT_API Faults parse_faults(const std::vector<std::string>& texts);

/// Throws FieldError("fault", ...) unless every fault of `faults` is one parse_faults could
/// give (targets, values and onsets in range, at most kMaxFaults).
FORESIGHT_API void validate(const Faults& faults);

/// The text form of one fault (parse_faults reads it back to an equal value), e.g.
/// "left=0.85@60" or "epuck3:left=0.85@60"; the onset is left out when it is 0.
FORESIGHT_API std::string format_fault(const Fault& fault);
/// The faults' text forms joined by commas; "none" for none.
FORESIGHT_API std::string format_faults(const Faults& faults);
/// The name of robot `robot` (0-based) of a swarm, as a fault names it: "epuck1" for robot 0.
FORESIGHT_API std::string swarm_robot_name(int robot);
/// Throws FieldError("fault", ...) naming the first fault that names a robot beyond the
/// scene's `robots` (a fault for epuck3 in a scene of 2 robots).
FORESIGHT_API void require_fault_robots(const Faults& faults, int robots);
/// "wheel_scale", "wheel_stuck", ... (the enumerator's name).
FORESIGHT_API const char* fault_kind_name(FaultKind kind);
/// "left", "right", or "ir0".."ir7": what the fault hits.
FORESIGHT_API std::string fault_target_name(const Fault& fault);

}  // namespace foresight
