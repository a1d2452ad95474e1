#include "support/test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/rng.hpp"
#include "foresight/sim/make_simulator.hpp"
#include "foresight/track/floor_track.hpp"

namespace foresight::test {

std::string repo_path(const std::string& relative) {
  return std::string(FORESIGHT_SOURCE_DIR) + "/" + relative;
}

std::string shared_path(const std::string& relative) {
  const std::string p = std::string(FORESIGHT_SHARED_DIR) + "/" + relative;
  return std::filesystem::exists(p) ? p : std::string();
}

std::string recorded(const std::string& relative) {
  const std::string sample = repo_path("data/sample/" + relative);
  if (std::filesystem::exists(sample)) return sample;
  return shared_path("data/recorded/" + relative);
}

bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

bool data_present(const std::string& path, const std::string& what) {
  if (!path.empty()) return true;
  if (in_ci()) ADD_FAILURE() << what << " is absent: CI runs every test on every data set";
  return false;
}

std::array<Prediction, 2> predict_on_one_and_two_threads(const Simulator& simulator,
                                                         PredictionRequest request) {
  request.threads = 1;
  Prediction one = predict(simulator, request);
  request.threads = 2;
  return {std::move(one), predict(simulator, request)};
}

void expect_same_endpoint_bits(const Prediction& a, const Prediction& b, const std::string& what) {
  ASSERT_EQ(a.endpoints.size(), b.endpoints.size()) << what;
  EXPECT_EQ(std::memcmp(a.endpoints.data(), b.endpoints.data(), a.endpoints.size() * sizeof(Pose2)),
            0)
      << what;
}

namespace {

/// Appends `seconds` of one rollout of `scene` from the track's last pose (or `start` for an
/// empty track), one frame per 10 ms step.
void simulate_into(RobotTrack& track, const Scene& scene, const Pose2& start, double seconds,
                   std::uint64_t stream) {
  const auto sim = make_simulator(scene);
  const Pose2 from = track.size() ? track.pose.back() : start;
  const double t0 = track.size() ? track.t_s.back() : 0.0;
  if (track.size() == 0) {
    track.t_s.push_back(0.0);
    track.pose.push_back(start);
  }
  std::vector<TraceRow> trace;
  sim->rollout(from, std::llround(seconds / kControlPeriodS), 1234, stream, &trace);
  for (const TraceRow& row : trace) {
    track.t_s.push_back(t0 + double(row.step) * kControlPeriodS);
    track.pose.push_back(row.pose);
  }
}

}  // namespace

RobotTrack simulated_track(const Scene& scene, double healthy_s, double faulty_s,
                           std::uint64_t stream) {
  RobotTrack track;
  track.source = "simulated";
  simulate_into(track, scene, {0.0, 0.0, M_PI / 6}, healthy_s, stream);
  if (faulty_s > 0.0) {
    Scene faulty = scene;
    faulty.faults = parse_faults("left=0.85");
    simulate_into(track, faulty, {}, faulty_s, stream + 1);
  }
  return track;
}

Scene minimal_scene_with(const ProcessNoise& noise) {
  Scene scene = load_scene(SceneFiles{});
  scene.calibration.spread.present = true;
  scene.calibration.spread.process["minimal"] = noise;
  return scene;
}

RobotTrack model_run(const Scene& scene, const Pose2& start, double seconds, std::uint64_t stream,
                     double jitter_m, double jitter_rad, const std::string& source) {
  const auto sim = make_simulator(scene);
  std::vector<TraceRow> trace;
  sim->rollout(start, std::llround(seconds / kControlPeriodS), 99, stream, &trace);
  Rng jitter(98, stream);
  RobotTrack track;
  track.source = source;
  const auto add = [&](double t_s, const Pose2& p) {
    track.t_s.push_back(t_s);
    track.pose.push_back({p.x_m + jitter_m * jitter.normal(), p.y_m + jitter_m * jitter.normal(),
                          wrap_angle(p.theta_rad + jitter_rad * jitter.normal())});
  };
  add(0.0, start);
  for (const TraceRow& row : trace) add(double(row.step) * kControlPeriodS, row.pose);
  return track;
}

std::array<double, 2> healthy_repeats_mean_at(double t_s, int& runs) {
  std::array<double, 2> sum{0.0, 0.0};
  runs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(repo_path("data/sample/repeats"))) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("healthy_", 0) != 0 || name.find(".tracking.csv") == std::string::npos) continue;
    const MotiveTake take = read_motive_csv(entry.path().string());
    const FloorTrack track = to_floor_track(find_body(take, "epuck"), UpAxis::y);
    std::size_t best = track.size();
    for (std::size_t i = 0; i < track.size(); ++i)
      if (track.valid[i] &&
          (best == track.size() || std::abs(track.t_s[i] - t_s) < std::abs(track.t_s[best] - t_s)))
        best = i;
    EXPECT_LT(std::abs(track.t_s[best] - t_s), 0.05) << name;
    sum[0] += track.pose[best].x_m;
    sum[1] += track.pose[best].y_m;
    ++runs;
  }
  if (runs > 0) sum = {sum[0] / runs, sum[1] / runs};
  return sum;
}

ScratchDir::ScratchDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "foresight-test-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string ScratchDir::write(const std::string& name, const std::string& content) const {
  const std::string p = file(name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {

/// Runs `feed` (a shell command, or "") piped into the CLI with `args`.
CommandResult run_cli(const std::string& feed, const std::string& args) {
  ScratchDir dir;
  const std::string out = dir.file("out"), err = dir.file("err");
  const std::string cmd = (feed.empty() ? "" : feed + " | ") + "'" + FORESIGHT_CLI_PATH + "' " +
                          args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace

CommandResult run_foresight(const std::string& args) { return run_cli("", args); }

CommandResult run_foresight_fed(const std::string& producer, const std::string& args) {
  std::string feed = producer;
  for (std::string::size_type p; (p = feed.find("FORESIGHT")) != std::string::npos;)
    feed.replace(p, 9, std::string("'") + FORESIGHT_CLI_PATH + "'");
  return run_cli(feed, args);
}

std::string edited_csv(const std::string& path,
                       const std::function<void(std::vector<std::string>&)>& edit) {
  std::istringstream in(test::read_file(path));
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    edit(f);
    for (std::size_t k = 0; k < f.size(); ++k) out += (k ? "," : "") + f[k];
    out += "\n";
  }
  return out;
}

std::vector<std::string> split_fields(const std::string& text, char sep) {
  std::vector<std::string> pieces;
  std::stringstream s(text);
  for (std::string piece; std::getline(s, piece, sep);) pieces.push_back(piece);
  if (!text.empty() && text.back() == sep) pieces.emplace_back();
  return pieces;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines = split_fields(text, '\n');
  if (!lines.empty() && lines.back().empty() && !text.empty() && text.back() == '\n')
    lines.pop_back();
  return lines;
}

std::string tree_listing(const std::string& dir) {
  std::string names;
  for (const std::filesystem::directory_entry& e :
       std::filesystem::recursive_directory_iterator(dir))
    names += e.path().string() + "\n";
  return names;
}

void expect_refused(const CommandResult& r, const std::string& names) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
}

void expect_bad_input_refused(const ScratchDir& dir, std::string args,
                              const std::string& fragment) {
  for (std::string::size_type p; (p = args.find("DIR")) != std::string::npos;)
    args.replace(p, 3, dir.path());
  const CommandResult r = run_foresight(args + " --out " + dir.file("out.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace foresight::test
