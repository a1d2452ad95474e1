#include "core/checks.hpp"

#include <cmath>
#include <sstream>

#include "foresight/core/error.hpp"
#include "foresight/core/robot_io.hpp"

namespace foresight {
void require_count(const std::string& field, long value, long lo, long hi) {
  if (value < lo || value > hi)
    throw FieldError(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void require_threads(const std::string& field, int threads) {
  if (threads < 0 || threads > 1024) throw FieldError(field, "must be in [0, 1024] (0: all cores)");
}

void require_whole_steps(const std::string& field, double value_s, double max_s) {
  if (!(value_s > 0.0 && value_s <= max_s))
    throw FieldError(field,
                     "must be in (0, " + number_text(max_s) + "] s, got " + number_text(value_s));
  const double steps = value_s / kControlPeriodS;
  if (std::llround(steps) < 1 || std::abs(steps - double(std::llround(steps))) > 1e-6)
    throw FieldError(
        field, "must be a whole number of 10 ms control steps, got " + number_text(value_s) + " s");
}

void require_non_negative(const std::string& field, double value, const std::string& unit_words) {
  if (!std::isfinite(value) || value < 0.0)
    throw FieldError(field, "must be a finite number" + unit_words + " >= 0");
}

void require_in_open_closed(const std::string& field, double value, double lo, double hi,
                            const std::string& unit) {
  if (!(value > lo && value <= hi))
    throw FieldError(field, "must be in (" + number_text(lo) + ", " + number_text(hi) + "]" +
                                (unit.empty() ? "" : " " + unit));
}

void require_finite(const std::string& field, double value) {
  if (!std::isfinite(value)) throw FieldError(field, "must be finite");
}

}  // namespace foresight
