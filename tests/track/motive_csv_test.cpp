// Reading OptiTrack Motive CSV exports: a third-party export, the recorded sample, the floor
// mapping, and every kind of broken file the importer must refuse with `file:line: what`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "foresight/core/error.hpp"
#include "foresight/track/floor_track.hpp"
#include "io/csv_reader.hpp"
#include "support/test_support.hpp"

namespace foresight {
namespace {

constexpr double kDeg = M_PI / 180.0;

using test::expect_input_error;
using test::recorded;

// A small Motive export: rigid bodies `epuck` and `arena`, a rigid-body marker and a loose
// marker. Lines: 1 settings, 2 blank, 3 Type, 4 Name, 5 ID, 6 groups, 7 Frame, 8.. data.
struct Synthetic {
  std::string units = "Meters";
  std::string rotation_type = "Quaternion";
  double scale = 1.0;  ///< file units per metre
  bool trailing_comma = false;
  long first_frame = 500;

  std::string header() const {
    std::ostringstream s;
    s << "Format Version,1.23,Take Name,synthetic,Take Notes,,Capture Frame Rate,120.000000,"
         "Export Frame Rate,120.000000,Capture Start Time,2013-05-14 11.02.07.512 AM,"
         "Total Frames in Take,9999,Total Exported Frames,3,Rotation Type,"
      << rotation_type << ",Length Units," << units << ",Coordinate Space,Global\n\n";
    s << ",Type" << repeat(",Rigid Body", 16) << repeat(",Rigid Body Marker", 4)
      << repeat(",Marker", 3) << "\n";
    s << ",Name" << repeat(",epuck", 8) << repeat(",arena", 8) << repeat(",epuck:Marker1", 4)
      << repeat(",Unlabeled 1000", 3) << "\n";
    s << ",ID" << repeat(",\"5C1D04E3A7B311E2B1F1AF0B2D3C4E01\"", 8)
      << repeat(",\"5C1D04E2A7B311E2B1F1AF0B2D3C4E01\"", 8) << repeat(",\"1\"", 4)
      << repeat(",\"2\"", 3) << "\n";
    const std::string body =
        ",Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error";
    s << "," << body << body << ",Position,Position,Position,Marker Quality"
      << ",Position,Position,Position\n";
    s << "Frame,Time (Seconds)" << repeat(",X,Y,Z,W,X,Y,Z,", 2) << ",X,Y,Z,,X,Y,Z\n";
    return s.str();
  }

  /// A data row: epuck at (x, 0.02, z) m turned by yaw about +Y; arena at rest at the origin.
  std::string row(long frame, double t_s, double x_m, double z_m, double yaw_rad) const {
    std::ostringstream s;
    s.precision(12);
    s << frame << "," << t_s << ",0," << std::sin(yaw_rad / 2) << ",0," << std::cos(yaw_rad / 2)
      << "," << x_m * scale << "," << 0.02 * scale << "," << z_m * scale << ",0.0001"
      << ",0,0,0,1," << 0.001 * scale << ",0,0,0.0002," << x_m * scale << "," << 0.05 * scale << ","
      << z_m * scale << ",1,3,4,5" << (trailing_comma ? ",," : "") << "\n";
    return s.str();
  }

  std::string text() const {
    return header() + row(first_frame, 4.2, 0.1, -0.2, 30 * kDeg) +
           row(first_frame + 1, 4.25, 0.11, -0.21, 31 * kDeg) +
           row(first_frame + 2, 4.3, 0.12, -0.22, 32 * kDeg);
  }

  static std::string repeat(const std::string& s, int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += s;
    return out;
  }
};

/// `text` with the first occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(MotiveCsv, ThirdPartyExportHasItsThreeBodies) {
  const std::string path = test::shared_path("data/thirdparty/motive_pathviewr_example.csv");
  FORESIGHT_REQUIRE_DATA(path, "../shared/data/thirdparty/motive_pathviewr_example.csv");
  const MotiveTake take = read_motive_csv(path);
  EXPECT_EQ(take.take_name, "sept-18_mixed-group_16-30");
  EXPECT_DOUBLE_EQ(take.export_frame_rate_hz, 100.0);
  ASSERT_EQ(take.bodies.size(), 3u);
  const std::vector<std::string> names{"device02", "device03", "device05"};
  const std::vector<std::size_t> valid{933, 932, 748};  // measured independently (Python csv)
  for (std::size_t b = 0; b < 3; ++b) {
    const TrackedBody& body = take.bodies[b];
    EXPECT_EQ(body.name, names[b]);
    ASSERT_EQ(body.samples.size(), 934u);
    EXPECT_EQ(body.valid_count(), valid[b]) << body.name;
    EXPECT_EQ(body.samples.front().frame, 72210);
    EXPECT_DOUBLE_EQ(body.samples.front().t_s, 722.1);
    EXPECT_EQ(body.samples.back().frame, 105100);
    EXPECT_DOUBLE_EQ(body.samples.back().t_s, 1051.0);
  }
  EXPECT_EQ(take.bodies[0].id, "9E207518D8A311E969D7AB6B1FACE49B");  // quotes removed
  const TrackedSample& first = take.bodies[0].samples.front();
  EXPECT_TRUE(first.valid);
  EXPECT_DOUBLE_EQ(first.x_m, 0.142319);
  EXPECT_DOUBLE_EQ(first.y_m, 0.160392);
  EXPECT_DOUBLE_EQ(first.z_m, 2.000101);
  EXPECT_NEAR(first.qy, -0.97705, 1e-5);
}

TEST(MotiveCsv, ThirdPartyUntrackedFrameIsInvalid) {
  const std::string path = test::shared_path("data/thirdparty/motive_pathviewr_example.csv");
  FORESIGHT_REQUIRE_DATA(path, "../shared/data/thirdparty/motive_pathviewr_example.csv");
  const MotiveTake take = read_motive_csv(path);
  const TrackedBody& body = find_body(take, "device02");
  std::vector<std::size_t> untracked;
  for (std::size_t i = 0; i < body.samples.size(); ++i)
    if (!body.samples[i].valid) untracked.push_back(i);
  ASSERT_EQ(untracked.size(), 1u);
  const FloorTrack track = to_floor_track(body, UpAxis::y);
  EXPECT_EQ(track.size(), 934u);
  EXPECT_EQ(track.valid_count(), 933u);
  EXPECT_FALSE(track.valid[untracked[0]]);
}

TEST(MotiveCsv, RecordedHealthyRunStartsAtTheDocumentedPose) {
  const std::string path = recorded("repeats/healthy_00.tracking.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded repeats/healthy_00.tracking.csv");
  const MotiveTake take = read_motive_csv(path);
  EXPECT_DOUBLE_EQ(take.export_frame_rate_hz, 120.0);
  ASSERT_EQ(take.bodies.size(), 2u);
  EXPECT_EQ(take.bodies[0].name, "arena");
  EXPECT_EQ(take.bodies[1].name, "epuck");
  const TrackedBody& epuck = find_body(take, "epuck");
  ASSERT_EQ(epuck.samples.size(), 2401u);
  EXPECT_EQ(epuck.valid_count(), 2394u);
  EXPECT_EQ(find_body(take, "arena").valid_count(), 2401u);
  EXPECT_DOUBLE_EQ(epuck.samples.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(epuck.samples.back().t_s, 20.0);
  const FloorTrack track = to_floor_track(epuck, UpAxis::y);
  ASSERT_TRUE(track.valid[0]);
  EXPECT_NEAR(track.pose[0].x_m, 0.203, 0.002);
  EXPECT_NEAR(track.pose[0].y_m, -0.201, 0.002);
  EXPECT_NEAR(track.pose[0].theta_rad, 43.2 * kDeg, 0.1 * kDeg);
  const double dt = track.t_s[1] - track.t_s[0];
  EXPECT_NEAR(dt, 1.0 / 120.0, 1e-6);
}

TEST(MotiveCsv, RecordedLongRun) {
  const std::string path = recorded("long/fault_at_60s_a.tracking.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded long/fault_at_60s_a.tracking.csv");
  const MotiveTake take = read_motive_csv(path);
  const TrackedBody& epuck = find_body(take, "epuck");
  ASSERT_EQ(epuck.samples.size(), 14401u);
  EXPECT_EQ(epuck.valid_count(), 14351u);
  EXPECT_DOUBLE_EQ(epuck.samples.back().t_s, 120.0);
  const FloorTrack track = to_floor_track(epuck, UpAxis::y);
  ASSERT_TRUE(track.valid[0]);
  EXPECT_NEAR(track.pose[0].x_m, 0.0, 0.02);  // README: start about (0, 0) mm, 30 deg
  EXPECT_NEAR(track.pose[0].y_m, 0.0, 0.02);
  EXPECT_NEAR(track.pose[0].theta_rad, 30 * kDeg, 2 * kDeg);
}

TEST(MotiveCsv, SyntheticTakeSkipsMarkersAndStartsMidway) {
  test::ScratchDir dir;
  const std::string path = dir.write("take.csv", Synthetic{}.text());
  const MotiveTake take = read_motive_csv(path);
  ASSERT_EQ(take.bodies.size(), 2u);  // the markers are not bodies
  EXPECT_EQ(take.name_row_line, 4);
  const TrackedBody& epuck = find_body(take, "epuck");
  EXPECT_EQ(epuck.id, "5C1D04E3A7B311E2B1F1AF0B2D3C4E01");
  ASSERT_EQ(epuck.samples.size(), 3u);
  EXPECT_EQ(epuck.samples[0].frame, 500);
  EXPECT_DOUBLE_EQ(epuck.samples[0].t_s, 4.2);
  EXPECT_DOUBLE_EQ(epuck.samples[0].x_m, 0.1);
  EXPECT_DOUBLE_EQ(epuck.samples[0].y_m, 0.02);
  EXPECT_DOUBLE_EQ(epuck.samples[0].z_m, -0.2);
  const FloorTrack track = to_floor_track(epuck, UpAxis::y);
  EXPECT_DOUBLE_EQ(track.pose[0].x_m, 0.1);
  EXPECT_DOUBLE_EQ(track.pose[0].y_m, 0.2);
  EXPECT_NEAR(track.pose[0].theta_rad, 30 * kDeg, 1e-9);
  EXPECT_NEAR(track.pose[2].theta_rad, 32 * kDeg, 1e-9);
}

TEST(MotiveCsv, TrailingCommasAreAccepted) {
  test::ScratchDir dir;
  Synthetic with;
  with.trailing_comma = true;
  const MotiveTake a = read_motive_csv(dir.write("a.csv", with.text()));
  const MotiveTake b = read_motive_csv(dir.write("b.csv", Synthetic{}.text()));
  ASSERT_EQ(a.bodies[0].samples.size(), 3u);
  EXPECT_DOUBLE_EQ(a.bodies[0].samples[2].x_m, b.bodies[0].samples[2].x_m);
}

TEST(MotiveCsv, CrlfLineEndingsAreAccepted) {
  test::ScratchDir dir;
  std::string text = Synthetic{}.text(), crlf;
  for (const char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(read_motive_csv(dir.write("crlf.csv", crlf)).bodies[0].valid_count(), 3u);
}

TEST(MotiveCsv, MillimetresEqualMetresAfterConversion) {
  test::ScratchDir dir;
  Synthetic mm;
  mm.units = "Millimeters";
  mm.scale = 1000.0;
  const MotiveTake a = read_motive_csv(dir.write("m.csv", Synthetic{}.text()));
  const MotiveTake b = read_motive_csv(dir.write("mm.csv", mm.text()));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.bodies[0].samples[i].x_m, b.bodies[0].samples[i].x_m, 1e-12);
    EXPECT_NEAR(a.bodies[0].samples[i].y_m, b.bodies[0].samples[i].y_m, 1e-12);
    EXPECT_NEAR(a.bodies[0].samples[i].z_m, b.bodies[0].samples[i].z_m, 1e-12);
    EXPECT_DOUBLE_EQ(a.bodies[0].samples[i].qy, b.bodies[0].samples[i].qy);
  }
}

TEST(MotiveCsv, RecordedFileInMillimetresGivesTheSameTrack) {
  const std::string path = recorded("repeats/healthy_00.tracking.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded repeats/healthy_00.tracking.csv");
  std::istringstream in(test::read_file(path));
  std::string line, converted;
  std::vector<std::string> f;
  long n = 0;
  while (std::getline(in, line)) {
    if (++n == 1) line = replaced(line, "Length Units,Meters", "Length Units,Millimeters");
    if (n >= 8) {  // data rows: scale the Position cells (columns 7-9 and 15-17)
      io::split_csv_line(line, f);
      for (const std::size_t c : {6u, 7u, 8u, 14u, 15u, 16u}) {
        double v = 0;
        if (io::parse_finite(f[c], v)) {
          std::ostringstream s;
          s.precision(17);
          s << v * 1000.0;
          f[c] = s.str();
        }
      }
      line.clear();
      for (std::size_t c = 0; c < f.size(); ++c) line += (c ? "," : "") + f[c];
    }
    converted += line + "\n";
  }
  test::ScratchDir dir;
  const MotiveTake metres = read_motive_csv(path);
  const MotiveTake millimetres = read_motive_csv(dir.write("mm.csv", converted));
  const FloorTrack m = to_floor_track(find_body(metres, "epuck"), UpAxis::y);
  const FloorTrack mm = to_floor_track(find_body(millimetres, "epuck"), UpAxis::y);
  ASSERT_EQ(m.size(), mm.size());
  EXPECT_EQ(m.valid_count(), mm.valid_count());
  for (std::size_t i = 0; i < m.size(); ++i) {
    ASSERT_EQ(m.valid[i], mm.valid[i]);
    EXPECT_NEAR(m.pose[i].x_m, mm.pose[i].x_m, 1e-12);
    EXPECT_NEAR(m.pose[i].y_m, mm.pose[i].y_m, 1e-12);
    EXPECT_DOUBLE_EQ(m.pose[i].theta_rad, mm.pose[i].theta_rad);
  }
}

TEST(FloorTrack, YawAboutTheUpAxisIsTheHeading) {
  for (const double a : {-179.9, -135.0, -90.0, -10.0, 0.0, 43.0, 90.0, 170.0, 180.0}) {
    TrackedBody y_up{"b", "", {}};
    TrackedSample s;
    s.valid = true;
    s.x_m = 0.3;
    s.y_m = 0.04;
    s.z_m = -0.1;
    s.qy = std::sin(a * kDeg / 2);
    s.qw = std::cos(a * kDeg / 2);
    y_up.samples.push_back(s);
    const FloorTrack ty = to_floor_track(y_up, UpAxis::y);
    ASSERT_TRUE(ty.valid[0]);
    EXPECT_NEAR(std::remainder(ty.pose[0].theta_rad - a * kDeg, 2 * M_PI), 0.0, 1e-12) << a;
    EXPECT_DOUBLE_EQ(ty.pose[0].x_m, 0.3);
    EXPECT_DOUBLE_EQ(ty.pose[0].y_m, 0.1);

    TrackedBody z_up = y_up;
    z_up.samples[0].qy = 0.0;
    z_up.samples[0].qz = std::sin(a * kDeg / 2);
    const FloorTrack tz = to_floor_track(z_up, UpAxis::z);
    ASSERT_TRUE(tz.valid[0]);
    EXPECT_NEAR(std::remainder(tz.pose[0].theta_rad - a * kDeg, 2 * M_PI), 0.0, 1e-12) << a;
    EXPECT_DOUBLE_EQ(tz.pose[0].x_m, 0.3);
    EXPECT_DOUBLE_EQ(tz.pose[0].y_m, 0.04);
  }
}

TEST(FloorTrack, TiltDoesNotChangeTheHeading) {
  // Yaw 60 deg about +Y, then a 20 deg roll about the body's own forward axis (+x).
  const double yaw = 60 * kDeg, roll = 20 * kDeg;
  const double ay = yaw / 2, ar = roll / 2;
  // q = q_yaw(+Y) * q_roll(+X)
  TrackedSample s;
  s.valid = true;
  s.qw = std::cos(ay) * std::cos(ar);
  s.qx = std::cos(ay) * std::sin(ar);
  s.qy = std::sin(ay) * std::cos(ar);
  s.qz = -std::sin(ay) * std::sin(ar);
  const FloorTrack t = to_floor_track(TrackedBody{"b", "", {s}}, UpAxis::y);
  ASSERT_TRUE(t.valid[0]);
  EXPECT_NEAR(t.pose[0].theta_rad, yaw, 1e-12);
}

TEST(FloorTrack, UntrackedAndVerticalFramesAreInvalid) {
  TrackedSample untracked;
  TrackedSample vertical;  // forward axis rotated 90 deg about +Z: points up in a Y-up frame
  vertical.valid = true;
  vertical.qz = std::sin(M_PI / 4);
  vertical.qw = std::cos(M_PI / 4);
  const FloorTrack t = to_floor_track(TrackedBody{"b", "", {untracked, vertical}}, UpAxis::y);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_FALSE(t.valid[0]);
  EXPECT_FALSE(t.valid[1]);
  EXPECT_EQ(t.valid_count(), 0u);
}

TEST(UpAxis, ParsesYAndZ) {
  EXPECT_EQ(parse_up_axis("y"), UpAxis::y);
  EXPECT_EQ(parse_up_axis("Z"), UpAxis::z);
  EXPECT_THROW(parse_up_axis("x"), InputError);
}

// ---- broken files -------------------------------------------------------------------------

class BrokenMotive : public ::testing::Test {
 protected:
  test::ScratchDir dir;
  std::string good = Synthetic{}.text();
  std::string write(const std::string& text) { return dir.write("broken.csv", text); }
};

TEST_F(BrokenMotive, EmptyFile) {
  const std::string p = write("");
  test::expect_input_error_message([&] { read_motive_csv(p); }, p + ": file is empty");
}

TEST_F(BrokenMotive, MissingFile) {
  const std::string p = dir.file("absent.csv");
  EXPECT_THROW(read_motive_csv(p), InputError);
}

TEST_F(BrokenMotive, Directory) {
  test::expect_input_error_message([&] { read_motive_csv(dir.path()); },
                                   dir.path() + ": is a directory, not a file");
}

TEST_F(BrokenMotive, BinaryFile) {
  const std::string p = write(std::string("\x1f\x8b\x08\x00\x00\x00\x00", 7) + "\x03xyz\n");
  expect_input_error([&] { read_motive_csv(p); }, p, 1, "binary");
}

TEST_F(BrokenMotive, NotAMotiveExport) {
  const std::string p = write("t_s,x_m,y_m,theta_rad\n0,0,0,0\n");
  expect_input_error([&] { read_motive_csv(p); }, p, 1, "Format Version");
}

TEST_F(BrokenMotive, TruncatedLastRowIsShort) {
  const std::string p = write(good.substr(0, good.size() - 30));
  expect_input_error([&] { read_motive_csv(p); }, p, 10, "fields");
}

TEST_F(BrokenMotive, TruncatedInTheLastField) {
  const std::string p = write(good.substr(0, good.size() - 2));  // "...,4,5\n" -> "...,4,"
  expect_input_error([&] { read_motive_csv(p); }, p, 10, "truncated");
}

TEST_F(BrokenMotive, TruncatedRecordedFile) {
  const std::string path = recorded("repeats/healthy_00.tracking.csv");
  FORESIGHT_REQUIRE_DATA(path, "the recorded repeats/healthy_00.tracking.csv");
  const std::string text = test::read_file(path);
  const std::string p = write(text.substr(0, text.size() - 40));
  expect_input_error([&] { read_motive_csv(p); }, p, 2408, "fields");
}

TEST_F(BrokenMotive, HeaderOnly) {
  const std::string p = write(Synthetic{}.header());
  expect_input_error([&] { read_motive_csv(p); }, p, 7, "no data rows");
}

TEST_F(BrokenMotive, MissingBodyListsTheBodies) {
  const std::string p = write(good);
  const MotiveTake take = read_motive_csv(p);
  expect_input_error([&] { find_body(take, "robot"); }, p, 4,
                     "no rigid body named 'robot' (bodies: epuck, arena)");
}

TEST_F(BrokenMotive, NoRigidBodies) {
  std::string text = good;
  while (text.find(",Rigid Body,") != std::string::npos)
    text = replaced(text, ",Rigid Body,", ",Bone,");
  const std::string p = write(text);
  expect_input_error([&] { read_motive_csv(p); }, p, 3, "no 'Rigid Body' columns");
}

TEST_F(BrokenMotive, EulerColumnsWithoutRotationTypeAreRefused) {
  std::string text = replaced(good, "Rotation Type,Quaternion,", "");
  text = replaced(text, "Frame,Time (Seconds),X,Y,Z,W,", "Frame,Time (Seconds),X,Y,Z,,");
  const std::string p = write(text);
  expect_input_error([&] { read_motive_csv(p); }, p, 7, "Euler rotations are not supported");
}

/// Exports whose settings it cannot read: Euler rotations, other length units, and millimetre
/// values in a file that says Meters (refused at the first row beyond a plausible coordinate).
TEST_F(BrokenMotive, EulerRotationsOtherUnitsAndAbsurdCoordinatesAreRefused) {
  Synthetic euler, inches, mm_as_m;
  euler.rotation_type = "XYZ";
  inches.units = "Inches";
  mm_as_m.scale = 1e4;
  const struct {
    const Synthetic& file;
    long line;
    const char* fragment;
  } cases[] = {{euler, 1, "Rotation Type 'XYZ' (Euler angles) is not supported"},
               {inches, 1, "Length Units 'Inches' is not supported"},
               {mm_as_m, 8, "not a plausible coordinate"}};
  for (const auto& c : cases) {
    const std::string p = write(c.file.text());
    expect_input_error([&] { read_motive_csv(p); }, p, c.line, c.fragment);
  }
}

TEST_F(BrokenMotive, UntrackedFrameIsNotAnError) {
  // All of epuck's cells empty (its Mean Marker Error too): valid = false, not an error.
  const std::string row = Synthetic{}.row(501, 4.25, 0.11, -0.21, 31 * kDeg);
  const std::string untracked =
      "501,4.25," + std::string(8, ',') + row.substr(row.find(",0,0,0,1,") + 1);
  const std::string p = write(replaced(good, row, untracked));
  const MotiveTake take = read_motive_csv(p);
  EXPECT_EQ(find_body(take, "epuck").valid_count(), 2u);
  EXPECT_FALSE(find_body(take, "epuck").samples[1].valid);
  EXPECT_EQ(find_body(take, "arena").valid_count(), 3u);
}

/// Edits of the good synthetic export (its first BrokenInput::input replaced) that are refused.
class BrokenMotiveEdit : public BrokenMotive,
                         public ::testing::WithParamInterface<test::BrokenInput> {};

TEST_P(BrokenMotiveEdit, IsRefusedAtItsLine) {
  const test::BrokenInput& e = GetParam();
  const std::string p = write(replaced(good, e.input, e.replacement));
  expect_input_error([&] { read_motive_csv(p); }, p, e.line, e.fragment);
}

INSTANTIATE_TEST_SUITE_P(
    BrokenMotive, BrokenMotiveEdit,
    ::testing::Values(
        test::BrokenInput{"ShortRow", ",1,3,4,5\n501,", 8, "row has 22 fields, the header 25",
                          ",1\n501,"},
        test::BrokenInput{"NanText", "501,4.25,0,", 9, "epuck Rotation X is not a finite number",
                          "501,4.25,nan,"},
        test::BrokenInput{"GarbageInAPosition", ",0.11,", 9, "epuck Position X", ",0.11abc,"},
        test::BrokenInput{"GarbageInTheMeanMarkerError", ",0.0001,", 8, "epuck Mean Marker Error",
                          ",oops,"},
        test::BrokenInput{"TimeGoesBackwards", "502,4.3,", 10, "time 4.1 s does not increase",
                          "502,4.1,"},
        test::BrokenInput{"TimeRepeats", "502,4.3,", 10, "does not increase", "502,4.25,"},
        test::BrokenInput{"FrameNumberRepeats", "502,4.3,", 10,
                          "frame number 501 does not increase", "501,4.3,"},
        test::BrokenInput{"MissingFrameRow", "Frame,Time (Seconds)", 10, "no 'Frame' header row",
                          ",Time (Seconds)"},
        test::BrokenInput{"MissingNameRow", ",Name,", 7, "no 'Name' header row", ",Label,"},
        test::BrokenInput{"PartlyTrackedBody", "501,4.25,0,", 9, "only partly tracked",
                          "501,4.25,,"},
        test::BrokenInput{"NonUnitQuaternion", "501,4.25,0,", 9, "quaternion has length",
                          "501,4.25,0.5,"},
        test::BrokenInput{"ExtraNonEmptyFieldBeyondTheHeader", ",1,3,4,5\n501,", 8,
                          "beyond the header", ",1,3,4,5,7\n501,"}),
    test::broken_input_name);

}  // namespace
}  // namespace foresight
