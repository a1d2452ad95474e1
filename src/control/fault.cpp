// Faults as data: their text form, and what the faults of a schedule do together (see
// foresight/control/fault.hpp).
#include "foresight/control/fault.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <iterator>
#include <sstream>

#include "control/fault_runtime.hpp"
#include "foresight/core/error.hpp"

namespace foresight {

namespace {

constexpr double kMaxBiasStepsS = 2000.0;

[[noreturn]] void refuse(const std::string& item, const std::string& why) {
  throw FieldError("fault", why + ", got '" + item + "'");
}

/// The whole of `text` as a finite number, else false.
bool parse_number(const std::string& text, double& value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

/// The shortest text that reads back as `value` (fixed or scientific, whichever is shorter).
std::string exact_text(double value) {
  char buffer[40];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

int wheel_of(const std::string& name) {
  if (name == "left") return kLeftWheel;
  if (name == "right") return kRightWheel;
  return -1;
}

/// A sensor's name irI, I in 0..7, as its index; -1 otherwise.
int sensor_of(const std::string& name) {
  if (name.size() != 3 || name.compare(0, 2, "ir") != 0 || name[2] < '0' ||
      name[2] >= '0' + kIrSensorCount)
    return -1;
  return name[2] - '0';
}

const char* kGrammar =
    "expected left|right=SCALE, left|right=stuck, bias=left|right:STEPS, irI=dead|stuck|noisy:SD "
    "(I in 0..7), each with an optional @ONSET in seconds";

/// The robot a fault's "epuckK:" prefix names (0-based), taking it off `what`; kEveryRobot
/// without one.
int robot_prefix(const std::string& item, std::string& what) {
  const auto colon = what.find(':');
  if (what.compare(0, 5, "epuck") != 0 || colon == std::string::npos) return kEveryRobot;
  const std::string k = what.substr(5, colon - 5);
  const bool digits = !k.empty() && k.size() <= 6 && k[0] != '0' &&
                      k.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(k) > kMaxFaultRobot)
    refuse(item, "a fault's robot is epuckK: with K a whole number from 1 (the first start)");
  what.erase(0, colon + 1);
  return std::stoi(k) - 1;
}

Fault parse_item(const std::string& item) {
  std::string what = item;
  Fault f;
  f.robot = robot_prefix(item, what);
  if (const auto at = what.find('@'); at != std::string::npos) {
    std::string onset = what.substr(at + 1);
    what = what.substr(0, at);
    if (!onset.empty() && onset.back() == 's') onset.pop_back();
    if (!parse_number(onset, f.onset_s) || f.onset_s < 0.0)
      refuse(item, "the onset after @ must be a finite number of seconds >= 0");
  }
  const auto eq = what.find('=');
  if (eq == std::string::npos) refuse(item, kGrammar);
  const std::string target = what.substr(0, eq), value = what.substr(eq + 1);
  if (const int wheel = wheel_of(target); wheel >= 0) {
    f.target = wheel;
    if (value == "stuck") {
      f.kind = FaultKind::wheel_stuck;
      f.value = 0.0;
    } else {
      f.kind = FaultKind::wheel_scale;
      if (!parse_number(value, f.value) || f.value < 0.0 || f.value > 2.0)
        refuse(item, "a wheel's scale must be a number in [0, 2] (or stuck)");
    }
  } else if (target == "bias") {
    const auto colon = value.find(':');
    f.kind = FaultKind::wheel_bias;
    f.target = colon == std::string::npos ? -1 : wheel_of(value.substr(0, colon));
    if (f.target < 0) refuse(item, "expected bias=left:STEPS or bias=right:STEPS");
    std::string steps = value.substr(colon + 1);
    if (steps.size() > 1 && steps[0] == '+' && steps[1] != '+' && steps[1] != '-')
      steps.erase(0, 1);
    if (!parse_number(steps, f.value) || std::abs(f.value) > kMaxBiasStepsS)
      refuse(item, "a bias must be a number of steps/s within +-2000");
  } else if (const int sensor = sensor_of(target); sensor >= 0) {
    f.target = sensor;
    f.value = 0.0;
    if (value == "dead") {
      f.kind = FaultKind::ir_dead;
    } else if (value == "stuck") {
      f.kind = FaultKind::ir_stuck;
    } else if (value.compare(0, 6, "noisy:") == 0) {
      f.kind = FaultKind::ir_noisy;
      if (!parse_number(value.substr(6), f.value) || !(f.value > 0.0) || f.value > kIrMaxReading)
        refuse(item, "a noisy sensor's SD must be a number of counts in (0, 4095]");
    } else {
      refuse(item, "a sensor's fault is dead, stuck or noisy:SD");
    }
  } else {
    refuse(item, kGrammar);
  }
  return f;
}

void add_items(const std::string& text, Faults& faults) {
  if (text.empty() || text == "none") return;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) faults.list.push_back(parse_item(item));
  if (text.back() == ',') refuse(text, kGrammar);  // getline drops the empty last item
  if (faults.list.size() > std::size_t(kMaxFaults))
    throw FieldError("fault", "at most " + std::to_string(kMaxFaults) + " faults, got " +
                                  std::to_string(faults.list.size()));
}

}  // namespace

Faults parse_faults(const std::string& text) {
  Faults faults;
  add_items(text, faults);
  return faults;
}

Faults parse_faults(const std::vector<std::string>& texts) {
  Faults faults;
  for (const std::string& text : texts) add_items(text, faults);
  return faults;
}

void validate(const Faults& faults) {
  if (faults.list.size() > std::size_t(kMaxFaults))
    throw FieldError("fault", "at most " + std::to_string(kMaxFaults) + " faults, got " +
                                  std::to_string(faults.list.size()));
  for (const Fault& f : faults.list) {
    const bool wheel = f.kind == FaultKind::wheel_scale || f.kind == FaultKind::wheel_stuck ||
                       f.kind == FaultKind::wheel_bias;
    const bool target_ok = wheel ? (f.target == kLeftWheel || f.target == kRightWheel)
                                 : (f.target >= 0 && f.target < kIrSensorCount);
    bool value_ok = true;
    if (f.kind == FaultKind::wheel_scale) value_ok = f.value >= 0.0 && f.value <= 2.0;
    if (f.kind == FaultKind::wheel_bias)
      value_ok = std::isfinite(f.value) && std::abs(f.value) <= kMaxBiasStepsS;
    if (f.kind == FaultKind::ir_noisy) value_ok = f.value > 0.0 && f.value <= kIrMaxReading;
    const bool robot_ok = f.robot == kEveryRobot || (f.robot >= 0 && f.robot < kMaxFaultRobot);
    if (!target_ok || !value_ok || !robot_ok || !std::isfinite(f.onset_s) || f.onset_s < 0.0)
      throw FieldError("fault", std::string("a ") + fault_kind_name(f.kind) +
                                    " fault with target " + std::to_string(f.target) + ", value " +
                                    exact_text(f.value) + " and onset " + exact_text(f.onset_s) +
                                    " s is out of range");
  }
}

const char* fault_kind_name(FaultKind kind) {
  // The enumerators' names, in their order.
  static constexpr const char* kNames[] = {"wheel_scale", "wheel_stuck", "wheel_bias",
                                           "ir_dead",     "ir_stuck",    "ir_noisy"};
  static_assert(std::size(kNames) == std::size_t(FaultKind::ir_noisy) + 1);
  const auto k = static_cast<std::size_t>(kind);
  return k < std::size(kNames) ? kNames[k] : "?";
}

std::string fault_target_name(const Fault& f) {
  switch (f.kind) {
    case FaultKind::wheel_scale:
    case FaultKind::wheel_stuck:
    case FaultKind::wheel_bias:
      return f.target == kLeftWheel ? "left" : "right";
    default:
      return "ir" + std::to_string(f.target);
  }
}

std::string swarm_robot_name(int robot) { return "epuck" + std::to_string(robot + 1); }

void require_fault_robots(const Faults& faults, int robots) {
  for (const Fault& f : faults.list)
    if (f.robot != kEveryRobot && f.robot >= robots)
      throw FieldError(
          "fault", "'" + format_fault(f) + "' names " + swarm_robot_name(f.robot) +
                       ", but the scene has " + std::to_string(robots) +
                       (robots == 1 ? " robot (epuck1)"
                                    : " robots (epuck1 to " + swarm_robot_name(robots - 1) + ")"));
}

std::string format_fault(const Fault& f) {
  const std::string target = fault_target_name(f);
  std::string text;
  if (f.robot != kEveryRobot) text = swarm_robot_name(f.robot) + ":";
  switch (f.kind) {
    case FaultKind::wheel_scale:
      text += target + "=" + exact_text(f.value);
      break;
    case FaultKind::wheel_stuck:
      text += target + "=stuck";
      break;
    case FaultKind::wheel_bias:
      text += "bias=" + target + ":" + (f.value >= 0.0 ? "+" : "") + exact_text(f.value);
      break;
    case FaultKind::ir_dead:
      text += target + "=dead";
      break;
    case FaultKind::ir_stuck:
      text += target + "=stuck";
      break;
    case FaultKind::ir_noisy:
      text += target + "=noisy:" + exact_text(f.value);
      break;
  }
  if (f.onset_s != 0.0) text += "@" + exact_text(f.onset_s);
  return text;
}

std::string format_faults(const Faults& faults) {
  if (faults.healthy()) return "none";
  std::string text;
  for (const Fault& f : faults.list) text += (text.empty() ? "" : ",") + format_fault(f);
  return text;
}

void FaultEffect::apply_to_readings(ProximityReadings& readings, const ProximityReadings& before,
                                    bool has_before, Rng& fault_rng) const {
  for (int i = 0; i < kIrSensorCount; ++i) {
    const std::size_t s = std::size_t(i);
    switch (ir[s]) {
      case IrFaultMode::none:
        break;
      case IrFaultMode::dead:
        readings[s] = kDeadIrReading;
        break;
      case IrFaultMode::stuck:
        if (has_before) readings[s] = before[s];
        break;
      case IrFaultMode::noisy: {
        const double noisy = double(readings[s]) + ir_noise_sd[s] * fault_rng.normal();
        readings[s] = round_half_away_from_zero(std::clamp(noisy, 0.0, double(kIrMaxReading)));
        break;
      }
    }
  }
}

FaultSchedule::FaultSchedule(const Faults& faults) {
  validate(faults);
  for (const Fault& f : faults.list) onsets_s_.push_back(f.onset_s);
  std::sort(onsets_s_.begin(), onsets_s_.end());
  onsets_s_.erase(std::unique(onsets_s_.begin(), onsets_s_.end()), onsets_s_.end());
  for (const double onset_s : onsets_s_) {
    FaultEffect e;
    for (const Fault& f : faults.list) {  // in the order given
      if (f.onset_s > onset_s) continue;
      const std::size_t t = std::size_t(f.target);
      switch (f.kind) {
        case FaultKind::wheel_scale:
          e.wheel_scale[t] *= f.value;
          break;
        case FaultKind::wheel_bias:
          e.wheel_bias_steps_s[t] += f.value;
          break;
        case FaultKind::wheel_stuck:
          e.wheel_stuck[t] = true;
          break;
        case FaultKind::ir_dead:
          e.ir[t] = IrFaultMode::dead;
          break;
        case FaultKind::ir_stuck:
          e.ir[t] = std::max(e.ir[t], IrFaultMode::stuck);
          break;
        case FaultKind::ir_noisy:
          e.ir[t] = std::max(e.ir[t], IrFaultMode::noisy);
          e.ir_noise_sd[t] = std::hypot(e.ir_noise_sd[t], f.value);
          break;
      }
    }
    for (int w = 0; w < 2; ++w) {
      e.changes_commands = e.changes_commands || e.wheel_scale[std::size_t(w)] != 1.0 ||
                           e.wheel_bias_steps_s[std::size_t(w)] != 0.0;
      e.stops_a_wheel = e.stops_a_wheel || e.wheel_stuck[std::size_t(w)];
    }
    for (const IrFaultMode m : e.ir)
      e.changes_readings = e.changes_readings || m != IrFaultMode::none;
    effects_.push_back(e);
  }
}

const FaultEffect& FaultSchedule::at_time(double t_s) const {
  const auto after = std::upper_bound(onsets_s_.begin(), onsets_s_.end(), t_s);
  if (after == onsets_s_.begin()) return none_;
  return effects_[std::size_t(after - onsets_s_.begin()) - 1];
}

std::int64_t FaultSchedule::onset_step(double onset_s, double t0_s) {
  const double steps = (onset_s - t0_s) / kControlPeriodS - 1e-7;  // 1 ns in steps of 10 ms
  if (!(steps > 0.0)) return 0;
  if (steps >= 9e18) return std::numeric_limits<std::int64_t>::max();
  return static_cast<std::int64_t>(std::ceil(steps));
}

}  // namespace foresight
