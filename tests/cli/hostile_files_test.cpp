// Files that real tools write (a byte-order mark, CRLF, a pipe, standard input) are read; reads
// that would never end (a device, a FIFO nobody writes to, an endless line) are refused; and no
// output replaces an input, a symbolic link, a device, a FIFO or a directory, or appears without
// the run's other outputs.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "foresight/core/error.hpp"
#include "foresight/io/atomic_file.hpp"
#include "io/csv_reader.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

namespace fs = std::filesystem;
using test::quoted;

const std::string kRun = "data/sample/repeats/healthy_00.tracking.csv";
const std::string kLong = "data/sample/long/fault_at_60s_a.tracking.csv";

std::vector<std::vector<std::string>> rows_of(const std::string& path) {
  io::CsvReader in(path);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> f;
  while (in.next(f)) rows.push_back(f);
  return rows;
}

TEST(TextInput, AByteOrderMarkAndCrlfReadAsThePlainFile) {
  const test::ScratchDir dir;
  const std::string plain = dir.write("plain.csv", "t_s,x_m\n0,1\n0.5,2\n");
  const std::string bom = dir.write("bom.csv", "\xEF\xBB\xBFt_s,x_m\r\n0,1\r\n0.5,2\r\n");
  EXPECT_EQ(rows_of(bom), rows_of(plain));
  EXPECT_EQ(rows_of(plain).front().front(), "t_s");
}

TEST(TextInput, ReadsAFifoItsWriterFillsSlowly) {
  const test::ScratchDir dir;
  const std::string fifo = dir.file("frames");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream out(fifo);
    out << "a,b\n" << std::flush;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    out << "1,2\n";
  });
  const auto rows = rows_of(fifo);
  writer.join();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][1], "2");
}

TEST(TextInput, RefusesAnEndlessLineAndADirectory) {
  test::expect_input_error([] { rows_of("/dev/zero"); }, "/dev/zero", 1, "line longer than");
  const test::ScratchDir dir;
  test::expect_input_error_message([&] { rows_of(dir.path()); },
                                   dir.path() + ": is a directory, not a file");
  const std::string line(io::kMaxLineBytes + 10, 'x');
  const std::string big = dir.write("big.csv", "a\n" + line + "\n");
  test::expect_input_error([&] { rows_of(big); }, big, 2, "line longer than");
}

TEST(HostileFiles, TrackingFromStandardInputAPipeOrWithABomGivesTheSameTrack) {
  const std::string file = quoted(test::repo_path(kRun));
  const auto plain = test::run_foresight("track --body epuck --tracking " + file + " --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto from_stdin = test::run_foresight("track --tracking - --json < " + file);
  ASSERT_EQ(from_stdin.exit_code, 0) << from_stdin.err;
  const auto from_pipe =
      test::run_foresight("track --tracking /dev/stdin --json < " + file + " | cat");
  EXPECT_EQ(from_pipe.exit_code, 0) << from_pipe.err;
  const test::ScratchDir dir;
  const std::string bom =
      dir.write("bom.csv", "\xEF\xBB\xBF" + test::read_file(test::repo_path(kRun)));
  const auto with_bom =
      test::run_foresight("track --body epuck --tracking " + quoted(bom) + " --json");
  ASSERT_EQ(with_bom.exit_code, 0) << with_bom.err;
  // The same frames: everything but the file's name agrees.
  const auto body = [](const std::string& json) {
    const std::size_t from = json.find("\"bodies");
    return json.substr(from, json.find("\"source_file") - from);
  };
  EXPECT_EQ(body(from_stdin.out), body(plain.out));
  EXPECT_EQ(body(with_bom.out), body(plain.out));
}

TEST(HostileFiles, DetectReadsItsTrackingFromAPipeWithTheSameResult) {
  const std::string file = quoted(test::repo_path(kLong));
  const std::string flags = " --period 10 --samples 8 --seed 3 --json";
  const auto plain = test::run_foresight("detect --tracking " + file + flags);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto piped = test::run_foresight("detect --tracking -" + flags + " < " + file);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  const auto windows = [](const std::string& json) { return json.substr(json.find("\"windows")); };
  EXPECT_EQ(windows(piped.out), windows(plain.out));
}

TEST(HostileFiles, EndlessOrSilentStreamsAreRefused) {
  test::expect_refused(test::run_foresight("track --tracking /dev/zero"), "/dev/zero");
  const test::ScratchDir dir;
  const std::string manifest = dir.write("runs.csv", "file,fault_onset_s\n/dev/zero,60\n");
  test::expect_refused(test::run_foresight("roc --runs " + quoted(manifest)), "/dev/zero");
  const std::string fifo = dir.file("silent");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Nobody ever writes to the FIFO: refused after the read timeout instead of waiting for ever.
  const std::string cmd = "FORESIGHT_READ_TIMEOUT_S=0.2 '" + std::string(FORESIGHT_CLI_PATH) +
                          "' track --tracking " + quoted(fifo) + " 2>" + quoted(dir.file("err"));
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  EXPECT_NE(test::read_file(dir.file("err")).find("no data for 0.2 s"), std::string::npos)
      << test::read_file(dir.file("err"));
}

TEST(HostileFiles, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const test::ScratchDir dir;
  const std::string run = dir.write("run.csv", test::read_file(test::repo_path(kRun)));
  const std::string before = test::read_file(run);
  test::expect_refused(
      test::run_foresight("track --body epuck --tracking " + quoted(run) + " --out " + quoted(run)),
      "it is an input of this run (--tracking)");
  // The same file under another spelling, and through detect.
  test::expect_refused(
      test::run_foresight("detect --tracking " + quoted(run) + " --period 5 --out " +
                          quoted(dir.path() + "/./run.csv")),
      "it is an input of this run");
  const std::string calibration =
      dir.write("c.yaml", test::read_file(test::repo_path("calibration/epuck.yaml")));
  test::expect_refused(
      test::run_foresight("calibrate ir --sweep " +
                          quoted(test::repo_path("data/sample/ir_sweep.csv")) + " --calibration " +
                          quoted(calibration) + " --out " + quoted(calibration)),
      "it is an input of this run (--calibration)");
  // Standard input redirected from the file that --out names.
  test::expect_refused(test::run_foresight("track --body epuck --tracking - --out " + quoted(run) +
                                           " < " + quoted(run)),
                       "it is an input of this run");
  EXPECT_EQ(test::read_file(run), before);
}

TEST(HostileFiles, OutputsOntoALinkAFifoOrADirectoryAreRefusedAndLeftAsTheyWere) {
  const test::ScratchDir dir;
  const std::string target = dir.write("precious.csv", "keep me\n");
  const std::string link = dir.file("link.csv");
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string run = quoted(test::repo_path(kRun));
  const std::string before = test::tree_listing(dir.path());
  test::expect_refused(
      test::run_foresight("track --body epuck --tracking " + run + " --out " + quoted(link)),
      "symbolic link");
  test::expect_refused(
      test::run_foresight("predict --pose 0.2,-0.2,45 --samples 2 --horizon 1 --out " +
                          quoted(fifo)),
      "not a regular file");
  test::expect_refused(
      test::run_foresight("simulate --pose 0.2,-0.2,45 --duration 1 --out " + quoted(dir.path())),
      "is a directory");
  test::expect_refused(test::run_foresight("detect --tracking " + quoted(test::repo_path(kLong)) +
                                           " --period 10 --samples 4 --figures " + quoted(link)),
                       "symbolic link");
  EXPECT_EQ(test::read_file(target), "keep me\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(test::tree_listing(dir.path()), before);
}

TEST(HostileFiles, TwoOutputsThatAreOneFileSpelledDifferentlyAreRefusedAndNothingWritten) {
  const test::ScratchDir dir;
  fs::create_directory(dir.file("a"));
  const std::string before = test::tree_listing(dir.path());
  const std::string in_dir = "cd " + quoted(dir.path()) + " && true";  // fed: runs in `dir`
  const std::string simulate = "simulate --pose 0.2,-0.2,45 --duration 1 ";
  for (const std::string& other : {std::string("./a/k.csv"), dir.path() + "/a/k.csv",
                                   std::string("a//k.csv"), std::string("a/../a/k.csv")}) {
    const auto r =
        test::run_foresight_fed(in_dir, simulate + "--out a/k.csv --tracking-out " + quoted(other));
    test::expect_refused(r, "it is the same file as --out a/k.csv");
  }
  // An existing file under two names (a hard link is one file too).
  const std::string k = dir.write("a/k.csv", "keep\n");
  ASSERT_EQ(::link(k.c_str(), dir.file("hard.csv").c_str()), 0);
  test::expect_refused(test::run_foresight(simulate + "--out " + quoted(k) + " --onboard-out " +
                                           quoted(dir.file("hard.csv"))),
                       "it is the same file as");
  // --out naming a file of the --figures folder, either way round.
  test::expect_refused(
      test::run_foresight("detect --tracking " + quoted(test::repo_path(kLong)) +
                          " --period 10 --samples 4 --figures " + quoted(dir.file("a")) +
                          " --out " + quoted(dir.file("a/detect.png"))),
      "another output, is inside it");
  EXPECT_EQ(test::read_file(k), "keep\n");
  fs::remove(dir.file("hard.csv"));
  fs::remove(k);
  EXPECT_EQ(test::tree_listing(dir.path()), before);
}

TEST(HostileFiles, SweepPlanOutNamingAFileItsSpecListsIsRefusedAndTheFileKept) {
  const test::ScratchDir dir;
  const std::string run = dir.write("run.csv", test::read_file(test::repo_path(kLong)));
  const std::string calibration =
      dir.write("c.yaml", test::read_file(test::repo_path("calibration/epuck.yaml")));
  const std::string fidelity = dir.write("f.yaml", "preset: minimal\n");
  const std::string listed = dir.write("listed.csv", test::read_file(test::repo_path(kLong)));
  const std::string manifest = dir.write("runs.csv", "file,fault_onset_s\nlisted.csv,60\n");
  const std::string spec =
      dir.write("s.yaml",
                "sweep: t\naxes:\n  calibration: [c.yaml]\n  fidelity: [./f.yaml]\n"
                "  run:\n    - {file: run.csv, fault_onset_s: 60}\n    - {manifest: runs.csv}\n");
  for (const std::string& victim : {run, calibration, fidelity, listed, manifest, spec}) {
    const std::string before = test::read_file(victim);
    for (const std::string& spelling :
         {victim, dir.path() + "/./" + fs::path(victim).filename().string()}) {
      test::expect_refused(
          test::run_foresight("sweep plan " + quoted(spec) + " --out " + quoted(spelling)),
          "it is an input of this run");
    }
    EXPECT_EQ(test::read_file(victim), before) << victim;
  }
  const auto ok = test::run_foresight("sweep plan " + quoted(spec) + " --out " +
                                      quoted(dir.file("jobs.jsonl")));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(HostileFiles, AFifoWhereASweepResultOrItsMarkerGoesIsRefusedWithoutBlocking) {
  const test::ScratchDir dir;
  const std::string spec = dir.write(
      "s.yaml", "sweep: t\naxes:\n  samples: [5]\n  run:\n    - {file: " + test::repo_path(kLong) +
                    ", fault_onset_s: 60}\n");
  const std::string jobs = dir.file("jobs.jsonl");
  ASSERT_EQ(test::run_foresight("sweep plan " + quoted(spec) + " --out " + quoted(jobs)).exit_code,
            0);
  const std::string id = nlohmann::json::parse(test::read_file(jobs)).at("id");
  for (const std::string& name : {std::string("sweep.json"), id + ".json"}) {
    const std::string results = dir.file("results-" + name);
    fs::create_directory(results);
    ASSERT_EQ(::mkfifo((results + "/" + name).c_str(), 0600), 0);
    // Nobody writes to the FIFO: a read of it would wait for ever (the test's time-out).
    test::expect_refused(test::run_foresight("sweep run " + quoted(jobs) + " --results " +
                                             quoted(results) + " --job 0"),
                         results + "/");
    EXPECT_TRUE(fs::is_fifo(results + "/" + name));
  }
}

TEST(HostileFiles, APredictionHasTheSameBitsWithADamagedOrSpecialMeshCache) {
  const test::ScratchDir dir;
  const std::string args =
      "predict --pose 0.2,-0.2,45 --samples 8 --horizon 2 --fidelity raycast --json";
  const char* const was = std::getenv("FORESIGHT_CACHE_DIR");
  const std::string previous = was == nullptr ? "" : was;
  const auto cache = [&](const std::string& value) {
    ::setenv("FORESIGHT_CACHE_DIR", value.c_str(), 1);
    return test::run_foresight(args);
  };
  const auto off = cache("off");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  ASSERT_EQ(cache(dir.path()).exit_code, 0);  // fills the cache
  int damaged = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path())) {
    std::string bytes = test::read_file(e.path().string());
    ASSERT_GT(bytes.size(), 40u);
    // The top mantissa bit of the first coordinates: still finite, far from the sound values.
    for (std::size_t at = 32 + 6; at < 32 + 8 * 30 && at < bytes.size(); at += 8)
      bytes[at] = static_cast<char>(bytes[at] ^ 0x08);
    std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << bytes;
    ++damaged;
  }
  ASSERT_GT(damaged, 0);
  const auto again = cache(dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto prediction = [](const std::string& out) {  // all but the wall time
    nlohmann::json j = nlohmann::json::parse(out);
    j.erase("wall_time_s");
    return j.dump();
  };
  EXPECT_EQ(prediction(again.out), prediction(off.out));
  // Entries that are a FIFO, a link to a device or a folder: misses, which end at once.
  std::vector<fs::path> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path()))
    entries.push_back(e.path());
  for (std::size_t k = 0; k < entries.size(); ++k) {
    fs::remove(entries[k]);
    if (k % 3 == 0) ASSERT_EQ(::mkfifo(entries[k].c_str(), 0600), 0);
    if (k % 3 == 1) ASSERT_EQ(::symlink("/dev/zero", entries[k].c_str()), 0);
    if (k % 3 == 2) fs::create_directory(entries[k]);
  }
  const auto special = cache(dir.path());
  ::setenv("FORESIGHT_CACHE_DIR", previous.c_str(), 1);
  if (was == nullptr) ::unsetenv("FORESIGHT_CACHE_DIR");
  ASSERT_EQ(special.exit_code, 0) << special.err;
  EXPECT_EQ(prediction(special.out), prediction(off.out));
}

TEST(StagedOutputs, NothingAppearsUnlessEveryOutputIsWritten) {
  const test::ScratchDir dir;
  {
    StagedOutputs out;
    out.file(dir.file("a.csv"), "a\n");
    const std::string figures = out.directory(dir.file("figs/nested"));
    std::ofstream(figures + "/plot.svg") << "<svg/>";
    EXPECT_THROW(out.file(dir.file("missing/b.csv"), "b\n"), InputError);
  }  // destroyed without commit
  EXPECT_EQ(test::tree_listing(dir.path()), "");
  StagedOutputs out;
  out.file(dir.file("a.csv"), "a\n");
  const std::string figures = out.directory(dir.file("figs/nested"));
  std::ofstream(figures + "/plot.svg") << "<svg/>";
  EXPECT_EQ(test::tree_listing(dir.path()).find("/a.csv\n"), std::string::npos);
  out.commit();
  EXPECT_EQ(test::read_file(dir.file("a.csv")), "a\n");
  EXPECT_EQ(test::read_file(dir.file("figs/nested/plot.svg")), "<svg/>");
}

TEST(HostileFiles, AFailingOutputLeavesNoFiguresAndFailingFiguresLeaveNoOutput) {
  const test::ScratchDir dir;
  const std::string run = quoted(test::repo_path(kLong));
  const std::string flags = " --period 10 --samples 4";
  // --out in a directory that does not exist: refused before any work, no figures folder.
  test::expect_refused(test::run_foresight("detect --tracking " + run + flags + " --figures " +
                                           quoted(dir.file("figs")) + " --out " +
                                           quoted(dir.file("no/such/out.csv"))),
                       "does not exist");
  // The plotting fails (a python that cannot draw): neither the CSV nor the figures appear.
  const std::string python =
      dir.write("python", "#!/bin/sh\ncase \"$1\" in -c) exit 0;; esac\nexit 3\n");
  ASSERT_EQ(::chmod(python.c_str(), 0755), 0);
  const std::string cmd = "FORESIGHT_PYTHON=" + quoted(python) + " '" + FORESIGHT_CLI_PATH +
                          "' detect --tracking " + run + flags + " --figures " +
                          quoted(dir.file("figs2")) + " --out " + quoted(dir.file("out2.csv")) +
                          " >/dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  EXPECT_FALSE(fs::exists(dir.file("out2.csv")));
  EXPECT_FALSE(fs::exists(dir.file("figs2")));
  EXPECT_EQ(test::tree_listing(dir.path()).find(".tmp."), std::string::npos)
      << test::tree_listing(dir.path());
}

}  // namespace
}  // namespace foresight
