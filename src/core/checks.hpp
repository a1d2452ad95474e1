#pragma once
/// \file The checks that settings share, each throwing FieldError naming the field: counts,
/// thread counts, durations in whole control steps, finite non-negative values.
#include <string>

namespace foresight {

/// Throws FieldError(`field`, "must be in [lo, hi]") unless lo <= value <= hi.
void require_count(const std::string& field, long value, long lo, long hi);

/// Throws FieldError unless `threads` is in [0, 1024] (0: all cores).
void require_threads(const std::string& field, int threads);

/// Throws FieldError unless 0 < `value_s` <= `max_s` and it is a whole number of at least one
/// 10 ms control step (within 1e-6 of a step).
void require_whole_steps(const std::string& field, double value_s, double max_s);

/// Throws FieldError(`field`, "must be a finite number >= 0" + `unit_words`) otherwise.
void require_non_negative(const std::string& field, double value, const std::string& unit_words);

/// Throws FieldError unless lo < value <= hi (`unit`: shown after the interval, e.g. "m").
void require_in_open_closed(const std::string& field, double value, double lo, double hi,
                            const std::string& unit);

/// Throws FieldError unless `value` is finite.
void require_finite(const std::string& field, double value);

}  // namespace foresight
