// The command line contract of `simulate` and `predict` (../shared/spec/cli.md) and its bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace foresight {
namespace {

using test::BadCase;
using test::run_foresight;

TEST(PredictCli, PrintsTheContractFields) {
  const auto r = run_foresight("predict --pose 0.2,-0.2,45 --horizon 5 --samples 20 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mean_m"].size(), 2u);
  EXPECT_EQ(j["cov_m2"].size(), 2u);
  EXPECT_EQ(j["samples"], 20);
  EXPECT_DOUBLE_EQ(j["horizon_s"].get<double>(), 5.0);
  EXPECT_EQ(j["fidelity"], "minimal");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_TRUE(j["wall_time_s"].is_number());
  EXPECT_EQ(j["fidelity_settings"]["dt_s"], 0.01);
}

TEST(PredictCli, SameSeedSameResultWhateverTheThreads) {
  const auto a = run_foresight(
      "predict --pose 0.2,-0.2,45 --horizon 12 --samples 9 --threads 1 --seed 5 --json");
  const auto b = run_foresight(
      "predict --pose 0.2,-0.2,45 --horizon 12 --samples 9 --threads 2 --seed 5 --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["mean_m"], jb["mean_m"]);
  EXPECT_EQ(ja["cov_m2"], jb["cov_m2"]);
}

TEST(SimulateCli, WritesTheTraceAndTheFinalPose) {
  test::ScratchDir dir;
  const auto r = run_foresight(
      "simulate --pose 0,0,0 --duration 1 --fault left=0.85 --json --out " + dir.file("t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["final_pose"].size(), 3u);
  EXPECT_GT(j["final_pose"][0].get<double>(), 0.02);  // it drove forwards
  EXPECT_GT(j["final_pose"][2].get<double>(), 0.0);   // and turned left: slow left wheel
  const std::string trace = test::read_file(dir.file("t.csv"));
  EXPECT_EQ(std::count(trace.begin(), trace.end(), '\n'), 1 + 1 + 100);  // header, start, 100 steps
  EXPECT_NE(trace.find(",170,200\n"), std::string::npos);                // the faulty left command
}

TEST(PredictCli, OnePoseGivesTheFieldsOfOneRobotAndNoRobots) {
  test::ScratchDir dir;
  const auto r = run_foresight("predict --pose 0.2,-0.2,45 --horizon 1 --samples 3 --json --out " +
                               dir.file("e.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> keys;
  const auto j = nlohmann::json::parse(r.out);
  for (const auto& item : j.items()) keys.push_back(item.key());
  const std::vector<std::string> expected{
      "arena",    "calibration",       "controller", "cov_m2", "fault",
      "fidelity", "fidelity_settings", "horizon_s",  "mean_m", "mean_theta_rad",
      "robot",    "samples",           "seed",       "start",  "start_sigma",
      "t0_s",     "threads",           "wall_time_s"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(test::lines_of(test::read_file(dir.file("e.csv"))).front(), "sample,x_m,y_m,theta_rad");
}

TEST(PredictCli, AFaultNamingItsRobotIsRecordedWithItAndActsAsWithoutTheName) {
  const std::string args = "predict --pose 0.2,-0.2,45 --horizon 2 --samples 4 --json --fault ";
  const auto named = run_foresight(args + "epuck1:left=0.5@1");
  const auto plain = run_foresight(args + "left=0.5@1");
  ASSERT_EQ(named.exit_code, 0) << named.err;
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto jn = nlohmann::json::parse(named.out), jp = nlohmann::json::parse(plain.out);
  EXPECT_EQ(jn["fault"]["faults"][0]["robot"], "epuck1");
  EXPECT_FALSE(jp["fault"]["faults"][0].contains("robot"));
  EXPECT_EQ(jn["fault"]["left_scale"], 0.5);
  EXPECT_EQ(jn["mean_m"], jp["mean_m"]);
  EXPECT_EQ(jn["cov_m2"], jp["cov_m2"]);
}

/// `predict` of two robots facing away from each other, with `extra` flags, as JSON.
nlohmann::json swarm_prediction(const std::string& extra) {
  const auto r = run_foresight(
      "predict --pose 0.2,-0.2,45 --pose -0.2,0.2,-135 --horizon 3 --samples 6 --seed 4 --json " +
      extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

TEST(PredictCli, ASwarmHasOneRobotAPoseAndRobotOneIsTheTopLevelPrediction) {
  test::ScratchDir dir;
  const nlohmann::json j = swarm_prediction("--out " + dir.file("e.csv"));
  ASSERT_EQ(j["robots"].size(), 2u);
  const nlohmann::json& first = j["robots"][0];
  EXPECT_EQ(first["robot"], "epuck1");
  EXPECT_EQ(j["robots"][1]["robot"], "epuck2");
  for (const char* key : {"mean_m", "cov_m2", "mean_theta_rad", "start"})
    EXPECT_EQ(first[key], j[key]) << key;
  EXPECT_NEAR(j["robots"][1]["start"][0].get<double>(), -0.2, 1e-12);
  EXPECT_NEAR(j["robots"][1]["mean_m"][0].get<double>(), -0.2, 0.2);  // it drove from its start
  EXPECT_LT(j["robots"][1]["mean_m"][0].get<double>(), -0.22);        // away from the other
  EXPECT_EQ(j["robots"][1]["cov_m2"].size(), 2u);
  EXPECT_TRUE(j["wall_time_s"].is_number());
  // The endpoints CSV: robot by robot, each its samples.
  const std::vector<std::string> lines = test::lines_of(test::read_file(dir.file("e.csv")));
  ASSERT_EQ(lines.size(), 1u + 2u * 6u);
  EXPECT_EQ(lines[0], "robot,sample,x_m,y_m,theta_rad");
  EXPECT_EQ(lines[1].rfind("epuck1,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[12].rfind("epuck2,5,", 0), 0u) << lines[12];
  // The same seed gives the same swarm whatever the threads; a fault naming a robot hits it only.
  const nlohmann::json one = swarm_prediction("--threads 1"), two = swarm_prediction("--threads 2");
  EXPECT_EQ(one["robots"], two["robots"]);
  EXPECT_EQ(one["robots"], j["robots"]);
  const nlohmann::json faulty = swarm_prediction("--fault epuck2:left=0.5");
  EXPECT_EQ(faulty["robots"][0], j["robots"][0]);
  EXPECT_NE(faulty["robots"][1]["mean_m"], j["robots"][1]["mean_m"]);
  EXPECT_EQ(faulty["fault"]["faults"][0]["robot"], "epuck2");
  EXPECT_EQ(faulty["fault"]["left_scale"], 1.0);  // the first robot's wheels
}

TEST(PredictCli, TheFirstPoseOfASwarmFarFromTheOthersIsPredictedAsARobotAlone) {
  test::ScratchDir dir;
  const std::string args = "predict --pose 0.2,-0.2,45 --horizon 1 --samples 9 --out ";
  const auto alone = run_foresight(args + dir.file("a.csv"));
  const auto swarm = run_foresight(args + dir.file("s.csv") + " --pose -0.25,0.1,180");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  ASSERT_EQ(swarm.exit_code, 0) << swarm.err;
  const std::vector<std::string> a = test::lines_of(test::read_file(dir.file("a.csv")));
  const std::vector<std::string> s = test::lines_of(test::read_file(dir.file("s.csv")));
  ASSERT_EQ(s.size(), 1u + 2u * 9u);
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_EQ(s[i], "epuck1," + a[i]);
}

TEST(SimulateCli, ASwarmsTraceHasARobotColumnAndEachRobotsFinalPose) {
  test::ScratchDir dir;
  const auto r = run_foresight(
      "simulate --pose 0.2,-0.2,45 --pose -0.2,0.2,-135 --pose 0,0,90 --duration 1 --json "
      "--out " +
      dir.file("t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["robots"].size(), 3u);
  EXPECT_EQ(j["robots"][0]["final_pose"], j["final_pose"]);
  const std::vector<std::string> lines = test::lines_of(test::read_file(dir.file("t.csv")));
  ASSERT_EQ(lines.size(), 1u + 3u * 101u);  // the header, then each robot's start and 100 steps
  EXPECT_EQ(lines[0].rfind("robot,t_s,x_m,y_m,theta_rad,", 0), 0u) << lines[0];
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string name = "epuck" + std::to_string(k + 1);
    EXPECT_EQ(j["robots"][k]["robot"], name);
    const std::vector<std::string> start = test::split_fields(lines[1 + 101 * k]);
    const std::vector<std::string> end = test::split_fields(lines[101 * (k + 1)]);
    EXPECT_EQ(start[0], name);
    EXPECT_EQ(start[1], "0");
    EXPECT_NEAR(std::stod(start[2]), j["robots"][k]["start"][0].get<double>(), 1e-9);
    EXPECT_EQ(end[0], name);
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_NEAR(std::stod(end[2 + c]), j["robots"][k]["final_pose"][c].get<double>(), 1e-8);
  }
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsTwoWithOneLineAndNoOutputFile) {
  test::ScratchDir dir;
  dir.write("broken.urdf", "<robot name='x'><link name='a'/>");
  dir.write("bad.yaml", "motor: {steps_per_revolution: 1000}\nextra: 1\n");
  test::expect_bad_input_refused(dir, GetParam().args, GetParam().fragment);
}

INSTANTIATE_TEST_SUITE_P(
    Predict, BadInput,
    ::testing::Values(
        BadCase{"predict --pose 0,0,0 --horizon 1 --samples 0", "--samples"},
        BadCase{"predict --pose 0,0,0 --horizon 1 --samples 100000000", "--samples"},
        BadCase{"predict --pose 0,0,0 --horizon -1", "--horizon"},
        BadCase{"predict --pose 0,0,0 --horizon nan", "--horizon"},
        BadCase{"predict --pose 0.5,0,0 --horizon 1", "outside the arena"},
        BadCase{"predict --pose 0,0 --horizon 1", "--pose"},
        BadCase{"predict --pose 0,0,0 --robot DIR/missing.urdf", "missing.urdf: file not found"},
        BadCase{"predict --pose 0,0,0 --robot DIR/broken.urdf", "broken.urdf: malformed URDF"},
        BadCase{"predict --pose 0,0,0 --calibration DIR/bad.yaml", "bad.yaml:1"},
        BadCase{"predict --pose 0,0,0 --fidelity fancy", "unknown fidelity 'fancy'"},
        BadCase{"predict --pose 0,0,0 --fault left=2.5", "--fault"},
        BadCase{"predict --pose 0,0,0 --start-sigma -0.001,1", "--start-sigma"},
        BadCase{"predict --pose 0,0,0 --start-sigma nan,1", "--start-sigma"},
        BadCase{"predict --pose 0,0,0 --start-sigma 0.001,inf", "--start-sigma"},
        BadCase{"predict --pose 0,0,0 --start-sigma 0.001", "--start-sigma"},
        BadCase{"predict --pose 0,0,0 --pose 0.05,0.01,90 --horizon 1", "--pose: robot 1 at"},
        BadCase{"predict --pose 0,0,0 --pose 0.1,0,0 --pose 0.5,0,0 --horizon 1",
                "--pose: robot 3: start pose (0.5, 0) m is outside the arena"},
        BadCase{"predict --pose 0,0,0 --pose 0.2,0,0 --fault epuck3:left=0.85@60",
                "--fault: 'epuck3:left=0.85@60' names epuck3"},
        BadCase{"predict --pose 0,0,0 --fault epuck2:left=0.85", "--fault: 'epuck2:left=0.85'"},
        BadCase{"simulate --pose 0,0,0 --pose 0,0.05,0 --duration 1", "--pose: robot 1 at"},
        BadCase{"simulate --pose 0,0,0 --pose 0.2,0,0 --fault epuck3:ir2=dead", "--fault"},
        BadCase{"simulate --pose 0,0,0 --pose 0.2,0,0 --tracking-out DIR/run.tracking.csv",
                "--tracking-out: a swarm's run"},
        BadCase{"simulate --pose 0,0,0 --duration 0", "--duration: must be in (0, 3600] s"},
        BadCase{"simulate --pose 0,0,0 --duration 0.001", "--duration: must be at least one"}));

}  // namespace
}  // namespace foresight
