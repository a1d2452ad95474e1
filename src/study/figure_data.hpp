#pragma once
// Reading a KIND_data.json that `detect [--swarm]|repeats|roc --figures` wrote, for
// `foresight figures`: bounded in size and nesting, and checked against what
// scripts/plot_figures.py draws for its kind, so that a hostile or damaged file is refused with one
// line instead of crashing the JSON parser, exhausting memory or ending in a Python traceback.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace foresight {

/// Largest data file read (32 MiB; detect's data over an hour at a 10 s period is ~10 MB).
inline constexpr std::uintmax_t kMaxFigureDataBytes = std::uintmax_t{32} << 20;
/// Deepest nesting of arrays and objects (the top-level object is level 1; the data is at most
/// 7 levels deep).
inline constexpr int kMaxFigureDataDepth = 32;
/// Most detect windows: the per-window panel figure is four panels wide and 480 px a row, and
/// matplotlib draws at most 2^16 px, about 540 windows.
inline constexpr std::size_t kMaxFigureWindows = 500;
/// Most points of one cloud of predicted endpoints or positions (one per rollout).
inline constexpr std::size_t kMaxFigureCloudPoints = 100000;
/// Most points of one path (detect's observed path holds one every 0.1 s: 36 000 an hour).
inline constexpr std::size_t kMaxFigurePathPoints = 1000000;
/// Most rollout paths drawn for one window (detect draws 5).
inline constexpr std::size_t kMaxFigureRolloutPaths = 100;
/// Most time steps of repeats (its longest horizon, 1 h, at its finest step, 10 ms).
inline constexpr std::size_t kMaxFigureTimes = 360001;
/// Most endpoint panels of repeats (it draws 3).
inline constexpr std::size_t kMaxFigurePanels = 16;
/// Most runs of repeats, of one ROC curve, or robots of a swarm's detection (detect_swarm).
inline constexpr std::size_t kMaxFigureRuns = 1000;
/// Most windows of one run of an ROC curve.
inline constexpr std::size_t kMaxFigureRunWindows = 100000;
/// Most ROC curves (periods), each one a row of panels.
inline constexpr std::size_t kMaxFigureCurves = 16;
/// Most points of one ROC curve (one per distinct score, and one more).
inline constexpr std::size_t kMaxFigureRocPoints = 100000;
/// Longest text drawn in a title or label (a file name).
inline constexpr std::size_t kMaxFigureTextBytes = 4096;

/// Reads the data file `path` and checks it for its figure_kind (detect, detect_swarm, repeats or
/// roc): every key the figures draw present with its type, arrays no longer than the maxima above
/// and of consistent lengths, numbers finite and in range. Throws InputError `path: not a JSON
/// object
/// (...): line L: ...` for bad JSON, `path: JSON nested deeper than 32 levels`, `path: file is
/// larger than 32 MiB ...`, and `path: 'windows[3].endpoints_m' ...` naming the key at fault.
nlohmann::json read_figure_data(const std::string& path);

}  // namespace foresight
