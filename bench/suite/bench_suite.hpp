#pragma once
/// \file The whole speed-versus-accuracy suite: every level measured against one data directory,
/// the cost of one level against samples, horizon and threads, and the machine it ran on.
#include <functional>
#include <string>
#include <vector>

#include "foresight/model/scene.hpp"
#include "suite/bench_report.hpp"

namespace foresight {

/// A report of `data` and `settings` before its levels: the data directory, the long runs and
/// their manifest, the settings, the start of the speed measurements and the machine now.
/// Throws FieldError for bad settings.
BenchReport begin_bench_report(const BenchData& data, const BenchSettings& settings);

/// Measures every level of `levels`: each with `base` (robot, arena, calibration) and the
/// level's fidelity; a level whose simulator cannot be built is reported unavailable with why.
/// The scaling is measured on the level named `scaling_level` ("" or an unknown name: none).
/// The report lists the long runs and where their onsets came from (the data's manifest).
/// `on_level` (optional) sees each level's result as soon as it is measured. The report's
/// command line is left for the caller to fill in. Throws FieldError for bad settings.
BenchReport run_bench_suite(const Scene& base, const std::vector<BenchLevel>& levels,
                            const BenchData& data, const BenchSettings& settings,
                            const std::string& scaling_level,
                            const std::function<void(const LevelResult&)>& on_level = {});

}  // namespace foresight
