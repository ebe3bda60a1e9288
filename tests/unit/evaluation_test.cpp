// Trajectory evaluation: file I/O, association, alignment, ATE/RPE and the `wisp eval`
// command. Real-data numbers are checked against an independent numpy implementation of
// evo's semantics (tests/tools/reference_metrics.py).
#include "wisp/evaluation.hpp"
#include "wisp/kitti_segments.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "eval_command.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

// --- helpers -----------------------------------------------------------------------------------

// A scratch directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("wisp_eval_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string write(const std::string& name, const std::string& content) const {
    const std::string file = (path_ / name).string();
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// A helix that turns and pitches, sampled every `dt` seconds.
Trajectory helix(int n, double dt = 0.1) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 0.1 * i;
    const Eigen::Quaterniond q = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(0.3 * std::sin(2 * a), Eigen::Vector3d::UnitX());
    t.push_back({dt * i, Pose3(Eigen::Vector3d(2 * std::cos(a), 2 * std::sin(a), 0.05 * i), q)});
  }
  return t;
}

// Poses on the x axis at x = step·i, identity rotation, t = dt·i.
Trajectory line(int n, double step, double dt = 0.25) {
  Trajectory t;
  for (int i = 0; i < n; ++i)
    t.push_back({dt * i, Pose3(Eigen::Vector3d(step * i, 0, 0), {1, 0, 0, 0})});
  return t;
}

Trajectory stamps_only(const std::vector<double>& stamps) {
  Trajectory t;
  for (double s : stamps) t.push_back({s, Pose3()});
  return t;
}

Similarity3 known_sim3() {
  Similarity3 s;
  s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.translation = Eigen::Vector3d(1, -2, 3);
  s.scale = 2.5;
  return s;
}

Trajectory transformed(const Similarity3& s, const Trajectory& t) {
  Trajectory out = t;
  for (StampedPose& p : out) p.pose = s.apply(p.pose);
  return out;
}

struct CommandResult {
  int code;
  std::string out, err;
};
CommandResult run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_eval_command(args, out, err);
  return {code, out.str(), err.str()};
}

std::string data_file(const std::string& name) {
  return std::string(WISP_DATA_DIR) + "/traj/" + name;
}

#define SKIP_WITHOUT(path) \
  if (!fs::exists(path))   \
  GTEST_SKIP() << "real data not found at " << (path) << " (see ../shared/data/README.md)"

constexpr const char* kTumLine = "1.0 1 2 3 0 0 0 1\n";

// --- TUM / KITTI files -------------------------------------------------------------------------

TEST(TrajectoryIo, ReadsTumSkippingCommentsAndBlankLines) {
  TempDir dir;
  const std::string file = dir.write("a.txt",
                                     "# timestamp tx ty tz qx qy qz qw\n\n"
                                     "1.5 1 2 3 0 0 0 1\n"
                                     "   # an indented comment\n"
                                     "2.5\t4 5 6  0 0 0.7071067811865476 0.7071067811865476\n");
  const Trajectory t = read_tum(file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].t, 1.5);
  EXPECT_TRUE(t[0].pose.t.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_DOUBLE_EQ(t[1].t, 2.5);
  // q = (x y z w) = (0 0 s s): 90° about z, so x maps to y.
  EXPECT_TRUE((t[1].pose.q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(TrajectoryIo, ParsesCompleteLastLineWithoutNewlineAndCrlf) {
  TempDir dir;
  const Trajectory t = read_tum(dir.write("a.txt", "1 0 0 0 0 0 0 1\r\n2 1 1 1 0 0 0 1"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1].pose.t.z(), 1.0);
}

TEST(TrajectoryIo, NormalisesQuaternions) {
  TempDir dir;
  const Trajectory t = read_tum(dir.write("a.txt", "0 0 0 0 0 0 2 2\n"));
  EXPECT_NEAR(t[0].pose.q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(t[0].pose.q.z(), std::sqrt(0.5), 1e-15);
}

void expect_data_error(const std::string& file, const std::vector<std::string>& parts,
                       Trajectory (*reader)(const std::string&) = read_tum) {
  try {
    reader(file);
    FAIL() << "expected a DataError for " << file;
  } catch (const DataError& e) {
    EXPECT_EQ(e.exit_code(), kExitInputData);
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "message '" << e.what() << "' lacks '" << part << "'";
  }
}

TEST(TrajectoryIo, WrongFieldCountNamesFileLineAndWhatWasFound) {
  TempDir dir;
  const std::string file =
      dir.write("bad.txt", std::string("# c\n") + kTumLine + "2 1 2 3 0 0 1\n");
  expect_data_error(file, {file + ":3: ", "expected 8 numbers (t tx ty tz qx qy qz qw)",
                           "found 7 in '2 1 2 3 0 0 1'"});
}

TEST(TrajectoryIo, TruncatedLastLineIsAnError) {
  TempDir dir;
  const std::string file = dir.write("cut.txt", std::string(kTumLine) + kTumLine + "3.0 1 2 3 0.1");
  expect_data_error(file, {file + ":3: ", "found 5"});
}

TEST(TrajectoryIo, NonNumberNamesTheField) {
  TempDir dir;
  const std::string file = dir.write("bad.txt", "1 2 x 4 0 0 0 1\n");
  expect_data_error(file, {file + ":1: ", "expected a number for ty (field 3), found 'x'"});
  const std::string glued = dir.write("glued.txt", "1 2 3 4m 0 0 0 1\n");
  expect_data_error(glued, {glued + ":1: ", "tz (field 4), found '4m'"});
}

TEST(TrajectoryIo, NonFiniteValuesAreErrors) {
  TempDir dir;
  const std::string nan = dir.write("nan.txt", "1 2 3 nan 0 0 0 1\n");
  expect_data_error(nan, {nan + ":1: ", "expected a finite number for tz", "'nan'"});
  const std::string inf = dir.write("inf.txt", std::string(kTumLine) + "inf 2 3 4 0 0 0 1\n");
  expect_data_error(inf, {inf + ":2: ", "finite number for t (field 1)"});
}

TEST(TrajectoryIo, ZeroQuaternionIsAnError) {
  TempDir dir;
  const std::string file = dir.write("q.txt", "1 2 3 4 0 0 0 0\n");
  expect_data_error(file, {file + ":1: ", "expected a non-zero quaternion"});
}

TEST(TrajectoryIo, MissingAndEmptyFilesAreDataErrors) {
  TempDir dir;
  expect_data_error(dir.path("absent.txt"), {"cannot open", dir.path("absent.txt")});
  const std::string empty = dir.write("empty.txt", "# only a comment\n\n");
  expect_data_error(empty, {empty, "has no poses"});
  expect_data_error(empty, {empty, "has no poses"}, read_kitti);
}

TEST(TrajectoryIo, WriteTumRoundTrips) {
  TempDir dir;
  Trajectory t = helix(20);
  for (StampedPose& p : t) p.t += 1305031102.160407;  // a TUM-sized stamp
  write_tum(t, dir.path("out.txt"));
  const Trajectory back = read_tum(dir.path("out.txt"));
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].t, t[i].t, 1e-6);
    EXPECT_LT((back[i].pose.t - t[i].pose.t).norm(), 1e-8);
    EXPECT_LT(back[i].pose.q.angularDistance(t[i].pose.q), 1e-8);
  }
}

TEST(TrajectoryIo, WriteToUnwritablePathFails) {
  try {
    write_tum(helix(2), "/nonexistent-dir/x.txt");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), kExitFailure);
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.txt"), std::string::npos);
  }
}

TEST(TrajectoryIo, ReadsKittiRowMajorWithIndexTimes) {
  TempDir dir;
  const std::string file = dir.write("k.txt",
                                     "1 0 0 10 0 1 0 20 0 0 1 30\n"
                                     "0 -1 0 1 1 0 0 2 0 0 1 3");
  const Trajectory t = read_kitti(file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].t, 0.0);
  EXPECT_DOUBLE_EQ(t[1].t, 1.0);
  EXPECT_TRUE(t[0].pose.t.isApprox(Eigen::Vector3d(10, 20, 30)));
  EXPECT_TRUE(t[1].pose.t.isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((t[1].pose.q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(TrajectoryIo, AFileOfTheOtherFormatIsNamedWithTheFlagThatReadsIt) {
  TempDir dir;
  const std::string kitti = dir.write("k.txt", "1 0 0 10 0 1 0 20 0 0 1 30\n");
  expect_data_error(kitti, {kitti + ":1: ", "found 12", "--format kitti"});
  const std::string tum = dir.write("t.txt", "0 1 2 3 0 0 0 1\n");
  expect_data_error(tum, {tum + ":1: ", "found 8", "--format tum"}, read_kitti);
}

TEST(TrajectoryIo, KittiErrorsNameFileAndLine) {
  TempDir dir;
  const std::string short_line = dir.write("k.txt", "1 0 0 10 0 1 0 20 0 0 1 30\n1 0 0 0\n");
  expect_data_error(short_line, {short_line + ":2: ", "expected 12 numbers", "found 4"},
                    read_kitti);
  const std::string scaled = dir.write("s.txt", "2 0 0 0 0 2 0 0 0 0 2 0\n");
  expect_data_error(scaled, {scaled + ":1: ", "expected a rotation matrix"}, read_kitti);
}

TEST(TrajectoryIo, ReadsTheRealFiles) {
  SKIP_WITHOUT(data_file("KITTI_00_gt.txt"));
  EXPECT_EQ(read_tum(data_file("freiburg1_xyz-groundtruth.txt")).size(), 3000u);
  EXPECT_EQ(read_tum(data_file("freiburg1_xyz-rgbdslam.txt")).size(), 788u);
  EXPECT_EQ(read_tum(data_file("fr2_desk_groundtruth.txt")).size(), 20957u);
  EXPECT_EQ(read_tum(data_file("fr2_desk_ORB.txt")).size(), 2893u);
  EXPECT_EQ(read_kitti(data_file("KITTI_00_gt.txt")).size(), 4541u);
  EXPECT_EQ(read_kitti(data_file("KITTI_00_ORB.txt")).size(), 4541u);
}

// --- association -------------------------------------------------------------------------------

using Pairs = std::vector<std::pair<size_t, size_t>>;

TEST(EvalAssociation, KeepsNearestWithinMaxDiff) {
  const Trajectory ref = stamps_only({0.0, 0.1, 0.2, 0.3, 0.4});
  const Trajectory est = stamps_only({0.005, 0.101, 0.35});  // 0.35 is 0.05 from both
  EXPECT_EQ(associate(ref, est, 0.02), (Pairs{{0, 0}, {1, 1}}));
}

TEST(EvalAssociation, TieGoesToTheEarlierStamp) {
  EXPECT_EQ(associate(stamps_only({0.0, 0.5}), stamps_only({0.25}), 0.3), (Pairs{{0, 0}}));
}

TEST(EvalAssociation, IteratesTheShorterTrajectoryAndKeepsDuplicates) {
  // Estimate longer: each reference stamp takes one estimate stamp (evo's behaviour).
  const Trajectory ref = stamps_only({0.0, 1.0, 2.0});
  const Trajectory est = stamps_only({0.0, 0.015, 1.0, 2.0, 2.005, 2.01});
  EXPECT_EQ(associate(ref, est, 0.02), (Pairs{{0, 0}, {1, 2}, {2, 3}}));
  // Reference longer: both estimate stamps pick reference 0, which is used twice.
  EXPECT_EQ(associate(stamps_only({0.005, 5.0, 6.0}), stamps_only({0.0, 0.01}), 0.02),
            (Pairs{{0, 0}, {0, 1}}));
}

TEST(EvalAssociation, OffsetShiftsTheEstimate) {
  const Trajectory ref = stamps_only({0.0, 1.0, 2.0});
  const Trajectory est = stamps_only({10.0, 11.0});
  EXPECT_TRUE(associate(ref, est, 0.02).empty());
  EXPECT_EQ(associate(ref, est, 0.02, -10.0), (Pairs{{0, 0}, {1, 1}}));
  EXPECT_EQ(associate(est, ref, 0.02, 10.0), (Pairs{{0, 0}, {1, 1}}));
}

// The binary search must give numpy argmin's answer, duplicates and ties included.
TEST(EvalAssociation, AgreesWithBruteForceArgmin) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> tick(0, 400);
  for (int round = 0; round < 20; ++round) {
    std::vector<double> long_stamps(300), short_stamps(100);
    for (double& s : long_stamps) s = 0.01 * tick(rng);  // many exact duplicates and ties
    for (double& s : short_stamps) s = 0.005 * tick(rng);
    if (round % 2 == 0) std::sort(long_stamps.begin(), long_stamps.end());  // else: fallback
    Pairs expected;
    for (size_t i = 0; i < short_stamps.size(); ++i) {
      size_t best = 0;
      for (size_t j = 1; j < long_stamps.size(); ++j) {
        if (std::abs(long_stamps[j] - short_stamps[i]) <
            std::abs(long_stamps[best] - short_stamps[i]))
          best = j;
      }
      if (std::abs(long_stamps[best] - short_stamps[i]) <= 0.0051) expected.emplace_back(best, i);
    }
    EXPECT_EQ(associate(stamps_only(long_stamps), stamps_only(short_stamps), 0.0051), expected)
        << "round " << round;
  }
}

TEST(EvalAssociation, NegativeMaxDiffIsAConfigError) {
  EXPECT_THROW(associate(helix(3), helix(3), -1.0), ConfigError);
}

// --- statistics and parsing --------------------------------------------------------------------

TEST(EvalStats, MatchesNumpyDefinitions) {
  const ErrorStats s = error_stats({4, 1, 3, 2});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std, numpy.std's default
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(error_stats({3, 1, 2}).median, 2);
  EXPECT_EQ(error_stats({}).count, 0u);
}

TEST(EvalStats, ParsesAlignmentsAndUnits) {
  EXPECT_EQ(parse_alignment("none"), Alignment::kNone);
  EXPECT_EQ(parse_alignment("se3"), Alignment::kSE3);
  EXPECT_EQ(parse_alignment("sim3"), Alignment::kSim3);
  EXPECT_EQ(parse_alignment("origin"), Alignment::kOrigin);
  EXPECT_EQ(parse_alignment("se2"), Alignment::kSE2);
  EXPECT_EQ(parse_alignment("sim2"), Alignment::kSim2);
  EXPECT_STREQ(to_string(Alignment::kSim3), "sim3");
  EXPECT_STREQ(to_string(Alignment::kSim2), "sim2");
  EXPECT_THROW(parse_alignment("SE3"), ConfigError);
  EXPECT_EQ(parse_delta_unit("f"), DeltaUnit::kFrames);
  EXPECT_EQ(parse_delta_unit("m"), DeltaUnit::kMetres);
  EXPECT_EQ(parse_delta_unit("s"), DeltaUnit::kSeconds);
  EXPECT_THROW(parse_delta_unit("metres"), ConfigError);
}

// --- ATE ---------------------------------------------------------------------------------------

TEST(EvalAte, Sim3AlignmentUndoesAKnownSimilarity) {
  const Trajectory ref = helix(50);
  const Similarity3 s = known_sim3();
  const AteResult r = compute_ate(ref, transformed(s, ref), {Alignment::kSim3});
  EXPECT_EQ(r.stats.count, 50u);
  EXPECT_LT(r.stats.max, 1e-9);
  EXPECT_NEAR(r.alignment.scale, 1 / s.scale, 1e-12);
  EXPECT_TRUE(r.alignment.rotation.isApprox(s.rotation.transpose(), 1e-12));
  // The aligned poses, rotations included, are the reference's.
  for (size_t i = 0; i < ref.size(); ++i) {
    EXPECT_LT(r.aligned_estimate[i].pose.q.angularDistance(ref[i].pose.q), 1e-9);
  }
}

TEST(EvalAte, Se3AlignmentCannotUndoScale) {
  const Trajectory ref = helix(50);
  Similarity3 rigid = known_sim3();
  rigid.scale = 1.0;
  EXPECT_LT(compute_ate(ref, transformed(rigid, ref), {Alignment::kSE3}).stats.max, 1e-9);
  const AteResult scaled = compute_ate(ref, transformed(known_sim3(), ref), {Alignment::kSE3});
  EXPECT_DOUBLE_EQ(scaled.alignment.scale, 1.0);
  EXPECT_GT(scaled.stats.rmse, 0.1);
}

// A planar walk: a square of side 10 m at z = 0, the estimate turned by 30° about z, moved by
// (5, -2) and (for sim2) scaled by 0.8.
Trajectory planar_square() {
  Trajectory t;
  const double corners[5][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 10; ++k) {
      const double u = k / 10.0;
      const double x = corners[c][0] + u * (corners[c + 1][0] - corners[c][0]);
      const double y = corners[c][1] + u * (corners[c + 1][1] - corners[c][1]);
      t.push_back({double(10 * c + k), Pose3(Eigen::Vector3d(x, y, 0), Eigen::Quaterniond::Identity())});
    }
  return t;
}

Trajectory moved_in_plane(const Trajectory& ref, double scale) {
  Similarity3 s;
  s.rotation = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.translation = Eigen::Vector3d(5, -2, 0);
  s.scale = scale;
  return transformed(s, ref);
}

TEST(EvalAte, Se2AlignmentUndoesARotationAboutZAndAShiftInThePlane) {
  const Trajectory ref = planar_square();
  const AteResult r = compute_ate(ref, moved_in_plane(ref, 1.0), {Alignment::kSE2});
  EXPECT_EQ(r.stats.count, 40u);
  EXPECT_LT(r.stats.max, 1e-9);
  EXPECT_DOUBLE_EQ(r.alignment.scale, 1.0);
  // The inverse rotation: -30° about z, and nothing about x or y.
  const Eigen::AngleAxisd aa(r.alignment.rotation);
  EXPECT_NEAR(aa.angle(), M_PI / 6, 1e-12);
  EXPECT_NEAR(aa.axis().z(), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.alignment.translation.z(), 0.0);
}

TEST(EvalAte, Sim2AlignmentFindsTheScaleAPlanarEstimateIsOff) {
  const Trajectory ref = planar_square();
  const AteResult r = compute_ate(ref, moved_in_plane(ref, 0.8), {Alignment::kSim2});
  EXPECT_LT(r.stats.max, 1e-9);
  EXPECT_NEAR(r.alignment.scale, 1.25, 1e-12);
  // se2 cannot undo the scale: the corners stay metres apart.
  EXPECT_GT(compute_ate(ref, moved_in_plane(ref, 0.8), {Alignment::kSE2}).stats.max, 1.0);
}

TEST(EvalAte, PlanarAlignmentOfOnePointIsADataError) {
  Trajectory one;
  for (int i = 0; i < 3; ++i) one.push_back({double(i), Pose3()});
  EXPECT_THROW(compute_ate(one, one, {Alignment::kSE2}), DataError);
}

TEST(EvalAte, KnownOffsetWithoutAlignment) {
  const Trajectory ref = helix(30);
  Trajectory est = ref;
  for (StampedPose& p : est) p.pose.t += Eigen::Vector3d(0.3, 0.4, 0.0);
  const AteResult r = compute_ate(ref, est, {Alignment::kNone});
  EXPECT_NEAR(r.stats.rmse, 0.5, 1e-12);
  EXPECT_NEAR(r.stats.min, 0.5, 1e-12);
  EXPECT_NEAR(r.stats.std, 0.0, 1e-12);
  EXPECT_EQ(r.times.size(), 30u);
  // se3 removes a pure offset.
  EXPECT_LT(compute_ate(ref, est, {Alignment::kSE3}).stats.max, 1e-9);
}

TEST(EvalAte, OriginAlignmentPutsTheFirstPosesTogether) {
  const Trajectory ref = helix(30);
  Similarity3 rigid = known_sim3();
  rigid.scale = 1.0;
  Trajectory est = transformed(rigid, ref);
  est.back().pose.t += Eigen::Vector3d(0, 0, 1);  // one bad pose does not move the origin
  const AteResult r = compute_ate(ref, est, {Alignment::kOrigin});
  EXPECT_LT(r.errors.front(), 1e-12);
  EXPECT_NEAR(r.errors.back(), 1.0, 1e-9);
  EXPECT_LT(r.errors[10], 1e-9);
}

TEST(EvalAte, AssociatesByTimeWithAnOffsetEstimateClock) {
  const Trajectory ref = helix(100, 0.01);
  Trajectory est;
  for (size_t i = 0; i < ref.size(); i += 3) est.push_back({ref[i].t + 0.004, ref[i].pose});
  const AteResult r = compute_ate(ref, est, {Alignment::kNone, 0.005});
  EXPECT_EQ(r.stats.count, est.size());
  EXPECT_LT(r.stats.max, 1e-12);
  EXPECT_DOUBLE_EQ(r.times[1], est[1].t);
}

TEST(EvalAte, TooFewMatchesIsADataError) {
  const Trajectory ref = helix(10);
  Trajectory est = ref;
  for (StampedPose& p : est) p.t += 100;
  EXPECT_THROW(compute_ate(ref, est, {Alignment::kSE3}), DataError);
  EXPECT_THROW(compute_ate(helix(2), helix(2), {Alignment::kSE3}), DataError);
  EXPECT_NO_THROW(compute_ate(helix(2), helix(2), {Alignment::kOrigin}));
  EXPECT_THROW(compute_ate(helix(1), helix(1), {Alignment::kNone}), DataError);
}

TEST(EvalAte, CollinearPositionsCannotBeAligned) {
  const Trajectory ref = line(10, 1.0);
  EXPECT_THROW(compute_ate(ref, ref, {Alignment::kSE3}), DataError);
  EXPECT_NO_THROW(compute_ate(ref, ref, {Alignment::kNone}));
}

TEST(EvalAte, MatchByIndexNeedsEqualLengths) {
  AteOptions o{Alignment::kNone};
  o.match_by_index = true;
  EXPECT_EQ(compute_ate(helix(5), helix(5), o).stats.count, 5u);
  EXPECT_THROW(compute_ate(helix(5), helix(4), o), DataError);
}

// --- RPE ---------------------------------------------------------------------------------------

RpeOptions rpe_options(double delta, DeltaUnit unit, Alignment alignment = Alignment::kNone) {
  RpeOptions o;
  o.delta = delta;
  o.unit = unit;
  o.alignment = alignment;
  return o;
}

TEST(EvalRpe, FramesSelectEveryDeltaThPose) {
  // The estimate travels 1.1 m where the reference travels 1 m: 0.1 m error per frame.
  const RpeResult one =
      compute_rpe(line(11, 1.0), line(11, 1.1), rpe_options(1, DeltaUnit::kFrames));
  EXPECT_EQ(one.pairs.size(), 10u);
  EXPECT_NEAR(one.stats.rmse, 0.1, 1e-12);
  const RpeResult two =
      compute_rpe(line(11, 1.0), line(11, 1.1), rpe_options(2, DeltaUnit::kFrames));
  EXPECT_EQ(two.pairs, (Pairs{{0, 2}, {2, 4}, {4, 6}, {6, 8}, {8, 10}}));
  EXPECT_NEAR(two.stats.max, 0.2, 1e-12);
}

TEST(EvalRpe, MetresFollowEvoPathRule) {
  // Estimate steps are 1.1 m: the path sum reaches 2 m at poses 2, 4, ...; as in evo's
  // filter_pairs_by_path, pose 0 is not a pair start.
  const RpeResult r = compute_rpe(line(11, 1.0), line(11, 1.1), rpe_options(2, DeltaUnit::kMetres));
  EXPECT_EQ(r.pairs, (Pairs{{2, 4}, {4, 6}, {6, 8}, {8, 10}}));
  EXPECT_NEAR(r.stats.mean, 0.2, 1e-12);
}

TEST(EvalRpe, SecondsUseElapsedTime) {
  // Poses every 0.25 s: 0.5 s elapses at poses 2, 4, ...
  const RpeResult r =
      compute_rpe(line(11, 1.0), line(11, 1.1), rpe_options(0.5, DeltaUnit::kSeconds));
  EXPECT_EQ(r.pairs, (Pairs{{2, 4}, {4, 6}, {6, 8}, {8, 10}}));
}

TEST(EvalRpe, Sim3AlignmentIsAppliedFirst) {
  const Trajectory ref = helix(40);
  const Trajectory est = transformed(known_sim3(), ref);
  EXPECT_GT(compute_rpe(ref, est, rpe_options(1, DeltaUnit::kFrames)).stats.max, 0.1);
  EXPECT_LT(compute_rpe(ref, est, rpe_options(1, DeltaUnit::kFrames, Alignment::kSim3)).stats.max,
            1e-9);
  // The metre rule runs on the aligned (rescaled) estimate: same pairs as on the reference.
  const RpeResult aligned =
      compute_rpe(ref, est, rpe_options(0.5, DeltaUnit::kMetres, Alignment::kSim3));
  const RpeResult self = compute_rpe(ref, ref, rpe_options(0.5, DeltaUnit::kMetres));
  EXPECT_EQ(aligned.pairs, self.pairs);
}

// Error of a pair against an independent 4x4 computation of (Q_i⁻¹Q_j)⁻¹(P_i⁻¹P_j).
TEST(EvalRpe, PairErrorIsTheRelativeRelativePose) {
  const Trajectory ref = helix(12);
  Trajectory est = ref;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (StampedPose& p : est) {
    p.pose = Pose3(
        p.pose.t + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)),
        p.pose.q * Eigen::Quaterniond(Eigen::AngleAxisd(noise(rng), Eigen::Vector3d::UnitY())));
  }
  const RpeResult r = compute_rpe(ref, est, rpe_options(3, DeltaUnit::kFrames));
  ASSERT_EQ(r.pairs.size(), 3u);
  for (size_t k = 0; k < r.pairs.size(); ++k) {
    const auto [i, j] = r.pairs[k];
    const Eigen::Matrix4d Q =
        ref[i].pose.isometry().matrix().inverse() * ref[j].pose.isometry().matrix();
    const Eigen::Matrix4d P =
        est[i].pose.isometry().matrix().inverse() * est[j].pose.isometry().matrix();
    const Eigen::Matrix4d E = Q.inverse() * P;
    const double expected = E.col(3).head<3>().norm();
    EXPECT_NEAR(r.errors[k], expected, 1e-12);
  }
}

TEST(EvalRpe, BadDeltasAreRejected) {
  const Trajectory t = helix(10);
  EXPECT_THROW(compute_rpe(t, t, rpe_options(0, DeltaUnit::kFrames)), ConfigError);
  EXPECT_THROW(compute_rpe(t, t, rpe_options(1.5, DeltaUnit::kFrames)), ConfigError);
  EXPECT_THROW(compute_rpe(t, t, rpe_options(-1, DeltaUnit::kMetres)), ConfigError);
  // Longer than the whole path: no pair at all.
  EXPECT_THROW(compute_rpe(t, t, rpe_options(1000, DeltaUnit::kMetres)), DataError);
}

// --- real data against the numpy reference -----------------------------------------------------

// Printed by `/usr/bin/python3 tests/tools/reference_metrics.py` (numpy 1.24.2, run once on
// ../shared/data/traj) and pasted unchanged: an independent numpy implementation of evo's
// association (max diff 0.02 s), SVD Umeyama, 4x4-matrix alignment and consecutive RPE pairs.
// "kitti_00" is evo exactly, KITTI rotations kept as printed (orthonormal to 8e-7 only);
// "kitti_00_unit" runs the same numpy code on the unit-quaternion rotations wisp stores.
struct ReferenceCase {
  const char* pair;
  const char* metric;  // "ate" or "rpe"
  const char* alignment;
  double delta;
  const char* unit;
  double rmse, mean, median, std, min, max;
  size_t count;
};
// clang-format off
const ReferenceCase kReferenceCases[] = {
    // pair, metric, alignment, delta, unit, rmse, mean, median, std, min, max, count
    {"fr1_xyz", "ate", "se3", 0.0, "-", 0.013473467769906787, 0.012029476392023617, 0.011175751133287413, 0.0060684455571804715, 0.00093870272066161732, 0.034727201681131831, 786},
    {"fr1_xyz", "ate", "sim3", 0.0, "-", 0.013394054874269243, 0.011992930138972239, 0.011124554625316425, 0.0059640869088794287, 0.00072056944639590928, 0.034809962780003811, 786},
    {"fr1_xyz", "ate", "none", 0.0, "-", 0.020077667181419189, 0.018063268819338747, 0.016521766413370467, 0.0087653316542012135, 0.0012561023047507462, 0.043289433884032329, 786},
    {"fr1_xyz", "ate", "origin", 0.0, "-", 0.019366771408030094, 0.017350291318561376, 0.015876999786931419, 0.0086046049259652629, 1.1102230246251565e-16, 0.042176678866841087, 786},
    {"fr1_xyz", "rpe", "none", 1.0, "f", 0.0057592467822350484, 0.0048138004406532084, 0.0041407495497266167, 0.0031616844903076171, 0.00017106115346212177, 0.020865814532329816, 785},
    {"fr1_xyz", "rpe", "none", 10.0, "f", 0.014872727529052632, 0.012722940618349995, 0.012321746581932681, 0.0077022598096519613, 0.0014115667386554811, 0.043153861730255254, 78},
    {"fr1_xyz", "rpe", "none", 0.5, "m", 0.02425986725844842, 0.022677025371001656, 0.023154796901222602, 0.0086193781516119092, 0.0046187198816562813, 0.034114561905099976, 16},
    {"fr1_xyz", "rpe", "sim3", 0.1, "m", 0.013643764711309146, 0.011783296826939533, 0.010474715436193058, 0.0068779525576876024, 0.0014493978737910667, 0.038914399190904871, 79},
    {"fr1_xyz", "rpe", "none", 1.0, "s", 0.022306336599487386, 0.02006235085526319, 0.01967168964846502, 0.0097506271926451494, 0.0003706789290885744, 0.04369218481000639, 25},
    {"fr2_desk", "ate", "se3", 0.0, "-", 0.0081459566333643325, 0.007516934202181128, 0.0074365747114245161, 0.0031388389051896131, 0.00033773290226895241, 0.024337839618062147, 2225},
    {"fr2_desk", "ate", "sim3", 0.0, "-", 0.0061868721361929358, 0.0056417468670538458, 0.0053401240612112738, 0.0025393068183440642, 0.00013235925445912036, 0.021576350804351118, 2225},
    {"fr2_desk", "ate", "none", 0.0, "-", 3.1674279249826283, 2.9440633580148194, 2.590866851189995, 1.1683709188242675, 1.4603442833644174, 5.066735062280106, 2225},
    {"fr2_desk", "ate", "origin", 0.0, "-", 0.04237507265075724, 0.034467274234311639, 0.029295070271447708, 0.024650634657422333, 0, 0.084314216974742742, 2225},
    {"fr2_desk", "rpe", "none", 1.0, "f", 0.0035975930748651072, 0.003099502096405827, 0.0027861987150971761, 0.0018264070429926788, 0.00013196900558772327, 0.021168736300527163, 2224},
    {"fr2_desk", "rpe", "none", 1.0, "m", 0.01330207888677736, 0.011998391440096465, 0.012076306092954068, 0.005743161634523956, 0.0050168846117248939, 0.029991453219528858, 18},
    {"fr2_desk", "rpe", "none", 0.5, "m", 0.01101686765377422, 0.0099367883197556128, 0.0086663981138500965, 0.0047572692575830805, 0.0030341137227234637, 0.026490164510118271, 37},
    {"fr2_desk", "rpe", "none", 2.0, "s", 0.009791757092169279, 0.0086465984197718372, 0.0076035890319259315, 0.004595088978381871, 0.0022327107189785587, 0.023169283950372037, 42},
    // KITTI_00_ORB.txt: max |R^T R - I| reference 2.15e-07, estimate 8.17e-07
    {"kitti_00", "ate", "se3", 0.0, "-", 1.3034497145650565, 1.1569971285390057, 1.0656247695558581, 0.60028226939684193, 0.069313220214813412, 3.5879491206789789, 4541},
    {"kitti_00", "ate", "sim3", 0.0, "-", 0.93770907361140243, 0.8726926319693098, 0.84469101348636089, 0.34308290082665649, 0.17951466687999912, 2.6934998636134146, 4541},
    {"kitti_00", "ate", "none", 0.0, "-", 7.7902888826568271, 7.0117504016668404, 6.8016316745602809, 3.3946954473076767, 4.0000000555111887e-09, 13.458508807381889, 4541},
    {"kitti_00", "ate", "origin", 0.0, "-", 7.7903052252362652, 7.0117646278146211, 6.8016325512391536, 3.3947035668039032, 4.0407721691629988e-25, 13.458512711506364, 4541},
    {"kitti_00", "rpe", "none", 1.0, "f", 0.028120377017393464, 0.019301310981393552, 0.014709043438565866, 0.020450305572286376, 0.00031240026310038854, 0.30271249059534994, 4540},
    {"kitti_00", "rpe", "none", 1.0, "m", 0.045692204605216773, 0.027688870879980138, 0.020380463421043677, 0.036346994250925073, 0.0019553123579521057, 0.62954980040309461, 2717},
    {"kitti_00", "rpe", "none", 100.0, "m", 1.1027416411758488, 1.0000446790221249, 0.89517993475680058, 0.4647039564526429, 0.27590912938466233, 2.292953393069983, 35},
    {"kitti_00", "rpe", "sim3", 1.0, "m", 0.044630399834084233, 0.026877825174770255, 0.01958270021863362, 0.035629413456085855, 0.0017916438519947708, 0.63195495289965853, 2730},
    {"kitti_00", "rpe", "none", 10.0, "s", 0.18602081170617457, 0.13919918269326656, 0.11094042674448251, 0.12339906776532249, 0.016657411822695357, 1.1792744984657868, 453},
    // KITTI_00_ORB.txt: max |R^T R - I| reference 1.78e-15, estimate 2e-15
    {"kitti_00_unit", "ate", "se3", 0.0, "-", 1.3034497145650565, 1.1569971285390057, 1.0656247695558581, 0.60028226939684193, 0.069313220214813412, 3.5879491206789789, 4541},
    {"kitti_00_unit", "ate", "sim3", 0.0, "-", 0.93770907361140243, 0.8726926319693098, 0.84469101348636089, 0.34308290082665649, 0.17951466687999912, 2.6934998636134146, 4541},
    {"kitti_00_unit", "ate", "none", 0.0, "-", 7.7902888826568271, 7.0117504016668404, 6.8016316745602809, 3.3946954473076767, 4.0000000555111887e-09, 13.458508807381889, 4541},
    {"kitti_00_unit", "ate", "origin", 0.0, "-", 7.7902888812942743, 7.0117504003873714, 6.8016316727072708, 3.3946954468235786, 4.0407721691629988e-25, 13.458508805269227, 4541},
    {"kitti_00_unit", "rpe", "none", 1.0, "f", 0.028120380584026976, 0.019301315276579387, 0.014709019627773275, 0.020450306422755738, 0.00031238462739600361, 0.30271249067127753, 4540},
    {"kitti_00_unit", "rpe", "none", 1.0, "m", 0.04569220934805087, 0.027688876935621422, 0.020380466492817734, 0.036346995600050905, 0.0019553064820266755, 0.62955000106751857, 2717},
    {"kitti_00_unit", "rpe", "none", 100.0, "m", 1.1027421324361402, 1.0000451571765989, 0.89517824256734702, 0.46470409322216816, 0.27591115042426007, 2.2929524254042821, 35},
    {"kitti_00_unit", "rpe", "sim3", 1.0, "m", 0.044630405717651971, 0.026877832158368371, 0.019582724691401696, 0.035629415557777551, 0.0017916593738435194, 0.63195515370941158, 2730},
    {"kitti_00_unit", "rpe", "none", 10.0, "s", 0.18602083872324426, 0.13919920703298247, 0.11094030992760162, 0.1233990810366436, 0.016657415175732399, 1.1792747710243747, 453},
};
// clang-format on

constexpr double kRelativeTolerance = 1e-6;
// evo inverts KITTI's slightly non-orthonormal rotations by transposing them, which moves its
// own results by up to 5.0e-5 relative (measured: the smallest 1-frame RPE, 3.1e-4 m, shifts
// by 1.6e-8 m) from what any proper rotation gives. Rows of "kitti_00" that depend on the
// rotations get this bound; "kitti_00_unit" shows wisp at 1e-6 once rotations agree.
constexpr double kEvoKittiRotationTolerance = 1e-4;
// Values that are zero up to rounding (min of an origin-aligned ATE) are compared absolutely.
constexpr double kAbsoluteFloor = 1e-12;

struct RealPair {
  std::string reference, estimate;
  bool kitti;
};
const std::map<std::string, RealPair> kRealPairs = {
    {"fr1_xyz", {"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt", false}},
    {"fr2_desk", {"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", false}},
    {"kitti_00", {"KITTI_00_gt.txt", "KITTI_00_ORB.txt", true}},
    {"kitti_00_unit", {"KITTI_00_gt.txt", "KITTI_00_ORB.txt", true}},
};

double tolerance_for(const ReferenceCase& c) {
  const bool uses_rotations =
      std::string(c.metric) == "rpe" || std::string(c.alignment) == "origin";
  return std::string(c.pair) == "kitti_00" && uses_rotations ? kEvoKittiRotationTolerance
                                                             : kRelativeTolerance;
}

ErrorStats compute_case(const ReferenceCase& c, const Trajectory& ref, const Trajectory& est,
                        bool kitti) {
  const Alignment alignment = parse_alignment(c.alignment);
  if (std::string(c.metric) == "ate") {
    AteOptions o{alignment};
    o.match_by_index = kitti;
    return compute_ate(ref, est, o).stats;
  }
  RpeOptions o = rpe_options(c.delta, parse_delta_unit(c.unit), alignment);
  o.match_by_index = kitti;
  return compute_rpe(ref, est, o).stats;
}

double relative_deviation(double actual, double expected) {
  return std::abs(actual - expected) /
         std::max(std::abs(expected), kAbsoluteFloor / kRelativeTolerance);
}

void check_against_reference(const std::string& name) {
  const RealPair& files = kRealPairs.at(name);
  const auto read = files.kitti ? read_kitti : read_tum;
  const Trajectory ref = read(data_file(files.reference));
  const Trajectory est = read(data_file(files.estimate));
  double worst = 0, worst_rotation_artefact = 0;  // for the log: the measured agreement
  for (const ReferenceCase& c : kReferenceCases) {
    if (name != c.pair) continue;
    SCOPED_TRACE(std::string(c.metric) + " " + c.alignment + " delta " + std::to_string(c.delta) +
                 " " + c.unit);
    const ErrorStats s = compute_case(c, ref, est, files.kitti);
    EXPECT_EQ(s.count, c.count);
    const std::pair<double, double> values[] = {{s.rmse, c.rmse},     {s.mean, c.mean},
                                                {s.median, c.median}, {s.std, c.std},
                                                {s.min, c.min},       {s.max, c.max}};
    for (const auto& [actual, expected] : values) {
      EXPECT_LE(relative_deviation(actual, expected), tolerance_for(c))
          << "actual " << actual << " expected " << expected;
      double& slot = tolerance_for(c) == kRelativeTolerance ? worst : worst_rotation_artefact;
      slot = std::max(slot, relative_deviation(actual, expected));
    }
  }
  std::printf("[ agreement] %s: largest relative deviation from numpy %.3g", name.c_str(), worst);
  if (worst_rotation_artefact > 0) {
    std::printf(" (%.3g where evo's non-orthonormal KITTI rotations matter)",
                worst_rotation_artefact);
  }
  std::printf("\n");
}

TEST(EvalReference, Freiburg1XyzRgbdslamMatchesNumpy) {
  SKIP_WITHOUT(data_file("freiburg1_xyz-rgbdslam.txt"));
  check_against_reference("fr1_xyz");
}

TEST(EvalReference, Freiburg2DeskOrbMatchesNumpy) {
  SKIP_WITHOUT(data_file("fr2_desk_ORB.txt"));
  check_against_reference("fr2_desk");
}

TEST(EvalReference, Kitti00OrbMatchesNumpy) {
  SKIP_WITHOUT(data_file("KITTI_00_ORB.txt"));
  check_against_reference("kitti_00");
}

TEST(EvalReference, Kitti00OrbWithUnitRotationsMatchesNumpy) {
  SKIP_WITHOUT(data_file("KITTI_00_ORB.txt"));
  check_against_reference("kitti_00_unit");
}

// --- `wisp eval` -------------------------------------------------------------------------------

void expect_usage_error(const std::vector<std::string>& args, const std::string& part) {
  const CommandResult r = run(args);
  EXPECT_EQ(r.code, kExitUsage) << r.err;
  EXPECT_EQ(r.err.rfind("wisp eval: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << "'" << r.err << "' lacks '" << part << "'";
  EXPECT_TRUE(r.out.empty());
}

TEST(EvalCommand, HelpPrintsUsage) {
  const CommandResult r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: wisp eval --ref REF --est EST"), std::string::npos);
  EXPECT_NE(r.out.find("--rpe-unit"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST(EvalCommand, UsageErrorsSayWhatWasExpected) {
  expect_usage_error({"--ref", "a", "--est", "b", "--bogus"}, "unknown option '--bogus'");
  expect_usage_error({"--est", "b"}, "missing --ref");
  expect_usage_error({"--ref", "a"}, "missing --est");
  expect_usage_error(
      {"--ref", "a", "--est", "b", "--align", "affine"},
      "expected an alignment of none, se3, sim3, scale, origin, se2 or sim2, found 'affine'");
  expect_usage_error({"--ref", "a", "--est", "b", "--format", "csv"}, "tum, kitti or euroc");
  expect_usage_error({"--ref", "a", "--est", "b", "--max-diff", "abc"},
                     "--max-diff expects a non-negative number of seconds, found 'abc'");
  expect_usage_error({"--ref", "a", "--est", "b", "--max-diff", "-1"}, "non-negative");
  expect_usage_error({"--ref", "a", "--est", "b", "--rpe-delta", "0"}, "positive number");
  expect_usage_error({"--ref", "a", "--est", "b", "--rpe-delta", "1.5"}, "whole number of frames");
  expect_usage_error({"--ref", "a", "--est", "b", "--rpe-unit", "m"},
                     "--rpe-unit needs --rpe-delta");
  expect_usage_error({"--ref", "a", "--est", "b", "--rpe-delta", "1", "--rpe-unit", "km"},
                     "found 'km'");
  expect_usage_error({"--ref", "a", "--est", "b", "--format", "kitti", "--max-diff", "0.1"},
                     "applies to tum, euroc and bag files only");
  expect_usage_error({"--ref", "a", "--est"}, "--est expects a value");
  expect_usage_error({"--ref", "a", "--ref", "b"}, "given more than once");
  expect_usage_error({"--ref", "a", "--est", "b", "extra"}, "unexpected argument 'extra'");
}

TEST(EvalCommand, MalformedFileIsADataErrorNamingFileAndLine) {
  TempDir dir;
  const std::string ref = dir.write("ref.txt", std::string(kTumLine) + kTumLine);
  const std::string bad = dir.write("est.txt", std::string(kTumLine) + "2.0 1 2 x 0 0 0 1\n");
  const CommandResult r = run({"--ref", ref, "--est", bad});
  EXPECT_EQ(r.code, kExitInputData);
  EXPECT_EQ(r.err.rfind("wisp eval: " + bad + ":2: ", 0), 0u) << r.err;
}

TEST(EvalCommand, TruncatedFileIsADataError) {
  TempDir dir;
  const std::string ref = dir.write("ref.txt", std::string(kTumLine));
  const std::string cut = dir.write("cut.txt", std::string(kTumLine) + kTumLine + "3.0 1 2");
  const CommandResult r = run({"--ref", ref, "--est", cut});
  EXPECT_EQ(r.code, kExitInputData);
  EXPECT_NE(r.err.find(cut + ":3: expected 8 numbers"), std::string::npos) << r.err;
}

TEST(EvalCommand, MissingFileAndNoMatchesAreDataErrors) {
  TempDir dir;
  const std::string ref = dir.write("ref.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
  const CommandResult missing = run({"--ref", ref, "--est", dir.path("none.txt")});
  EXPECT_EQ(missing.code, kExitInputData);
  EXPECT_NE(missing.err.find(dir.path("none.txt")), std::string::npos);
  const std::string late = dir.write("late.txt", "50 0 0 0 0 0 0 1\n51 1 0 0 0 0 0 1\n");
  const CommandResult none = run({"--ref", ref, "--est", late, "--align", "none"});
  EXPECT_EQ(none.code, kExitInputData);
  EXPECT_NE(none.err.find("found 0"), std::string::npos) << none.err;
}

struct SyntheticFiles {
  TempDir dir;
  std::string ref, est;
  SyntheticFiles() {
    const Trajectory t = helix(60);
    Trajectory shifted = t;
    for (StampedPose& p : shifted) p.pose.t += Eigen::Vector3d(0.0, 0.0, 0.1);
    write_tum(t, ref = dir.path("ref.txt"));
    write_tum(shifted, est = dir.path("est.txt"));
  }
};

TEST(EvalCommand, JsonHasTheFields) {
  SyntheticFiles f;
  const CommandResult r = run({"--ref", f.ref, "--est", f.est, "--align=none", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("matched").get<int>(), 60);
  for (const char* key : {"rmse", "mean", "median", "std", "min", "max", "count"}) {
    EXPECT_TRUE(j.at("ate").contains(key)) << key;
  }
  EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 0.1, 1e-8);
  EXPECT_EQ(j["ate"]["count"].get<int>(), 60);
  EXPECT_EQ(j.at("alignment").at("method"), "none");
  EXPECT_EQ(j["alignment"]["rotation"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["alignment"]["scale"].get<double>(), 1.0);
  EXPECT_TRUE(j.at("rpe").is_null());

  const CommandResult with_rpe =
      run({"--ref", f.ref, "--est", f.est, "--json", "--rpe-delta", "5", "--rpe-unit", "f"});
  ASSERT_EQ(with_rpe.code, 0) << with_rpe.err;
  const nlohmann::json k = nlohmann::json::parse(with_rpe.out);
  EXPECT_EQ(k["alignment"]["method"], "none");  // evo's default: no alignment unless asked
  EXPECT_EQ(k["rpe"]["count"].get<int>(), 11);  // indices 0, 5, ..., 55
  EXPECT_EQ(k["rpe"]["unit"], "f");
  EXPECT_LT(k["rpe"]["max"].get<double>(), 1e-8);
}

TEST(EvalCommand, TablePrintsTheStatistics) {
  SyntheticFiles f;
  const CommandResult r =
      run({"--ref", f.ref, "--est", f.est, "--rpe-delta", "0.5", "--rpe-unit", "s"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* part :
       {"ATE w.r.t. translation (m)", "RPE w.r.t. translation (m), delta 0.5 s", "      rmse  ",
        "    median  ", "     count  60", "matched    60 poses"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
  }
}

// End to end on real data: the command prints the numpy reference's numbers.
TEST(EvalCommand, RealDataAgreesWithTheReference) {
  SKIP_WITHOUT(data_file("fr2_desk_ORB.txt"));
  const CommandResult r =
      run({"--ref", data_file("fr2_desk_groundtruth.txt"), "--est", data_file("fr2_desk_ORB.txt"),
           "--align", "sim3", "--max-diff", "0.02", "--rpe-delta", "0.5", "--rpe-unit", "m",
           "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["matched"].get<int>(), 2225);
  EXPECT_LE(relative_deviation(j["ate"]["rmse"].get<double>(), 0.0061868721361929358),
            kRelativeTolerance);
  EXPECT_NEAR(j["alignment"]["scale"].get<double>(), 1.0, 0.1);
  EXPECT_GT(j["rpe"]["count"].get<int>(), 0);

  const CommandResult kitti = run({"--ref", data_file("KITTI_00_gt.txt"), "--est",
                                   data_file("KITTI_00_ORB.txt"), "--format", "kitti", "--align",
                                   "se3", "--json"});
  ASSERT_EQ(kitti.code, 0) << kitti.err;
  EXPECT_LE(relative_deviation(nlohmann::json::parse(kitti.out)["ate"]["rmse"].get<double>(),
                               1.3034497145650565),
            kRelativeTolerance);
}

// --- evo's defaults, flags and pose relations --------------------------------------------------

// The one figure evo printed for us (issue 20): evo_ape on fr2_desk with default association
// matches 2174 poses; its RMSE 0.008119 m is the SE(3)-aligned one (-a): no alignment gives
// metres, Sim(3) about 0.0061 m.
TEST(EvalEvo, Fr2DeskMatchesEvosFigure) {
  SKIP_WITHOUT(data_file("fr2_desk_ORB.txt"));
  const std::string ref = data_file("fr2_desk_groundtruth.txt"), est = data_file("fr2_desk_ORB.txt");
  const CommandResult r = run({"--ref", ref, "--est", est, "-a", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["matched"].get<int>(), 2174);
  EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 0.008119, 0.5e-6);
  EXPECT_EQ(j["alignment"]["method"], "se3");
  // The old spellings still work and mean the same.
  const CommandResult old = run({"--ref", ref, "--est", est, "--align", "se3", "--max-diff",
                                 "0.01", "--json"});
  ASSERT_EQ(old.code, 0) << old.err;
  EXPECT_EQ(nlohmann::json::parse(old.out)["ate"]["rmse"], j["ate"]["rmse"]);
}

TEST(EvalEvo, DefaultsAreEvosNoAlignmentAndTenMilliseconds) {
  SKIP_WITHOUT(data_file("fr2_desk_ORB.txt"));
  const std::string ref = data_file("fr2_desk_groundtruth.txt"), est = data_file("fr2_desk_ORB.txt");
  const CommandResult r = run({"--ref", ref, "--est", est, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["alignment"]["method"], "none");
  EXPECT_EQ(j["options"]["t_max_diff"].get<double>(), 0.01);
  EXPECT_EQ(j["matched"].get<int>(), 2174);
  EXPECT_GT(j["ate"]["rmse"].get<double>(), 1.0);  // the two frames differ by metres
  const CommandResult wide = run({"--ref", ref, "--est", est, "--t_max_diff", "0.02", "--json"});
  ASSERT_EQ(wide.code, 0) << wide.err;
  EXPECT_EQ(nlohmann::json::parse(wide.out)["matched"].get<int>(), 2225);
}

TEST(EvalEvo, ShortFlagsCombineAsEvos) {
  SyntheticFiles f;
  const auto method = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"--ref", f.ref, "--est", f.est, "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CommandResult r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out)["alignment"]["method"].get<std::string>()
                       : std::string();
  };
  EXPECT_EQ(method({"-a"}), "se3");
  EXPECT_EQ(method({"--align"}), "se3");
  EXPECT_EQ(method({"-s"}), "scale");
  EXPECT_EQ(method({"--correct_scale"}), "scale");
  EXPECT_EQ(method({"-as"}), "sim3");
  EXPECT_EQ(method({"-a", "--correct_scale"}), "sim3");
  EXPECT_EQ(method({"--align_origin"}), "origin");
  EXPECT_EQ(method({"--align", "sim2"}), "sim2");
  EXPECT_EQ(method({"--align=none"}), "none");
  expect_usage_error({"--ref", "a", "--est", "b", "-a", "--align", "se3"}, "one way of naming");
  expect_usage_error({"--ref", "a", "--est", "b", "-a", "--align_origin"}, "one alignment");
  expect_usage_error({"--ref", "a", "--est", "b", "--n_to_align", "10"},
                     "--n_to_align expects a fitted alignment");
  expect_usage_error({"--ref", "a", "--est", "b", "-a", "--n_to_align", "x"},
                     "--n_to_align expects a positive whole number of poses, found 'x'");
  expect_usage_error({"--ref", "a", "--est", "b", "-r", "yaw"},
                     "-r: expected a pose relation of trans_part");
  expect_usage_error({"--ref", "a", "--est", "b", "--t_max_diff", "0.01", "--max-diff", "0.02"},
                     "--max-diff given more than once");
  expect_usage_error({"--ref", "a", "--est", "b", "--delta_unit", "m"},
                     "--delta_unit needs --rpe-delta D or --rpe");
  expect_usage_error({"--ref", "a", "--est", "b", "--all_pairs"}, "--all_pairs needs");
  expect_usage_error({"--ref", "a", "--est", "b", "--delta", "200", "--delta_unit", "d"},
                     "--delta expects a rotation angle of at most 180 with --delta_unit d, "
                     "found 200");
  expect_usage_error({"--ref", "a", "--est", "b", "--delta", "1", "--delta_tol", "-1"},
                     "--delta_tol expects a non-negative number, found '-1'");
}

TEST(EvalEvo, NToAlignFitsOnTheFirstPosesOnly) {
  // The estimate is the reference shifted, except its last poses, pushed far off: fitted on
  // the first poses only, the alignment undoes the shift exactly.
  const Trajectory ref = helix(60);
  Trajectory est = ref;
  for (StampedPose& p : est) p.pose.t += Eigen::Vector3d(1, 2, 3);
  for (size_t i = 50; i < est.size(); ++i) est[i].pose.t.x() += 5.0;
  AteOptions o;
  o.max_time_diff_s = 0.01;
  o.n_to_align = 50;
  const AteResult r = compute_ate(ref, est, o);
  EXPECT_NEAR(r.errors[10], 0.0, 1e-9);
  EXPECT_NEAR(r.errors[55], 5.0, 1e-9);
  o.n_to_align = -1;
  EXPECT_GT(compute_ate(ref, est, o).errors[10], 0.1);
}

TEST(EvalEvo, ScaleOnlyCorrectsTheScaleAndNothingElse) {
  const Trajectory ref = helix(60);
  Similarity3 s;
  s.scale = 0.5;
  const Trajectory est = transformed(s, ref);
  AteOptions o;
  o.alignment = Alignment::kScale;
  const AteResult r = compute_ate(ref, est, o);
  EXPECT_NEAR(r.alignment.scale, 2.0, 1e-9);
  EXPECT_TRUE(r.alignment.rotation.isIdentity(0));
  EXPECT_TRUE(r.alignment.translation.isZero(0));
  EXPECT_LT(r.stats.max, 1e-9);
}

TEST(EvalPoseRelation, AbsoluteErrorsOfAKnownErrorPose) {
  const Pose3 q(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
  const double angle = 0.2;
  const Eigen::Vector3d offset(0.3, 0.0, 0.4);
  // P = Q · D⁻¹ so that the error pose P⁻¹Q is D: a turn of `angle` about z and `offset`.
  const Pose3 D(offset, Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())));
  const Pose3 p = q.compose(D.inverse());
  EXPECT_NEAR(absolute_error(p, q, PoseRelation::kTransPart), 0.5, 1e-12);
  EXPECT_NEAR(absolute_error(p, q, PoseRelation::kPointDistance), 0.5, 1e-12);
  EXPECT_NEAR(absolute_error(p, q, PoseRelation::kAngleRad), angle, 1e-12);
  EXPECT_NEAR(absolute_error(p, q, PoseRelation::kAngleDeg), angle * 180 / M_PI, 1e-10);
  // ‖R − I‖_F of a turn by θ is 2·sqrt(2)·sin(θ/2).
  const double rot = 2 * std::sqrt(2.0) * std::sin(angle / 2);
  EXPECT_NEAR(absolute_error(p, q, PoseRelation::kRotPart), rot, 1e-12);
  EXPECT_NEAR(absolute_error(p, q, PoseRelation::kFull), std::hypot(rot, 0.5), 1e-12);
}

TEST(EvalPoseRelation, RelativePointDistanceComparesLengthsOnly) {
  const Pose3 o;
  const Pose3 a(Eigen::Vector3d(3, 4, 0), Eigen::Quaterniond::Identity());
  const Pose3 b(Eigen::Vector3d(0, 0, 6), Eigen::Quaterniond::Identity());  // other way, longer
  EXPECT_NEAR(relative_error(o, a, o, b, PoseRelation::kPointDistance), 1.0, 1e-12);
  EXPECT_GT(relative_error(o, a, o, b, PoseRelation::kTransPart), 5.0);
  EXPECT_EQ(parse_pose_relation("full"), PoseRelation::kFull);
  EXPECT_STREQ(to_string(PoseRelation::kAngleDeg), "angle_deg");
  EXPECT_THROW(parse_pose_relation("yaw"), ConfigError);
}

TEST(EvalRpe, AllPairsInFramesTakesEveryStart) {
  const Trajectory t = helix(30);
  RpeOptions o = rpe_options(4, DeltaUnit::kFrames);
  o.all_pairs = true;
  const RpeResult r = compute_rpe(t, t, o);
  ASSERT_EQ(r.pairs.size(), 26u);
  EXPECT_EQ(r.pairs.front(), (std::pair<size_t, size_t>{0, 4}));
  EXPECT_EQ(r.pairs.back(), (std::pair<size_t, size_t>{25, 29}));
  EXPECT_EQ(r.times.size(), r.pairs.size());
  EXPECT_DOUBLE_EQ(r.times.front(), t[4].t);
}

TEST(EvalRpe, AllPairsInMetresKeepsPairsWithinTheTolerance) {
  // Steps of 1 m: from every start, the pose 3 m on; the last three starts have none.
  const Trajectory t = line(10, 1.0);
  RpeOptions o = rpe_options(3, DeltaUnit::kMetres);
  o.all_pairs = true;
  const RpeResult r = compute_rpe(t, t, o);
  ASSERT_EQ(r.pairs.size(), 7u);
  for (const auto& [i, j] : r.pairs) EXPECT_EQ(j, i + 3);
  // Asking for 2.5 m with a 10 % tolerance finds nothing on a 1 m grid.
  o.delta = 2.5;
  EXPECT_THROW(compute_rpe(t, t, o), DataError);
  o.delta_tol = 0.25;
  EXPECT_EQ(compute_rpe(t, t, o).pairs.size(), 8u);  // the nearer of 2 m and 3 m: 2 m first
}

TEST(EvalRpe, DegreesJoinPosesWhereTheTurnReachesDelta) {
  // A pose every 0.1 s turning 2 degrees a step: 10 degrees are reached every 5 steps.
  Trajectory t;
  for (int i = 0; i < 21; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(i * 2.0 * M_PI / 180, Eigen::Vector3d::UnitZ()));
    t.push_back({0.1 * i, Pose3(Eigen::Vector3d(i, 0, 0), q)});
  }
  const RpeResult r = compute_rpe(t, t, rpe_options(9.999, DeltaUnit::kDegrees));
  ASSERT_EQ(r.pairs.size(), 4u);
  EXPECT_EQ(r.pairs.front(), (std::pair<size_t, size_t>{0, 5}));
  EXPECT_EQ(r.pairs.back(), (std::pair<size_t, size_t>{15, 20}));
  RpeOptions radians = rpe_options(9.999 * M_PI / 180, DeltaUnit::kRadians);
  EXPECT_EQ(compute_rpe(t, t, radians).pairs, r.pairs);
  radians.all_pairs = true;
  radians.delta_tol = 0.01;
  EXPECT_EQ(compute_rpe(t, t, radians).pairs.size(), 16u);  // (i, i + 5)
}

TEST(EvalCommand, SavesTheAlignedEstimateAndTheResults) {
  SKIP_WITHOUT(data_file("fr2_desk_ORB.txt"));
  TempDir dir;
  const std::string ref = data_file("fr2_desk_groundtruth.txt");
  const std::string aligned = dir.path("aligned.tum"), results = dir.path("results.json");
  const CommandResult r = run({"--ref", ref, "--est", data_file("fr2_desk_ORB.txt"), "-a", "--rpe",
                               "--save_aligned", aligned, "--save_results", results, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json shown = nlohmann::json::parse(r.out);
  // The saved estimate is already on the reference: evaluating it unaligned gives the same ATE.
  const Trajectory saved = read_tum(aligned);
  EXPECT_EQ(saved.size(), 2174u);
  const CommandResult again = run({"--ref", ref, "--est", aligned, "--json"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_LE(relative_deviation(nlohmann::json::parse(again.out)["ate"]["rmse"].get<double>(),
                               shown["ate"]["rmse"].get<double>()),
            1e-6);
  // The results file: the printed statistics, every error with its time, and the options.
  std::ifstream file(results);
  const nlohmann::json j = nlohmann::json::parse(file);
  EXPECT_EQ(j["ate"]["rmse"], shown["ate"]["rmse"]);
  EXPECT_EQ(j["options"]["alignment"], "se3");
  EXPECT_EQ(j["options"]["t_max_diff"].get<double>(), 0.01);
  const std::vector<double> errors = j["ate"]["errors"].get<std::vector<double>>();
  ASSERT_EQ(errors.size(), 2174u);
  EXPECT_EQ(j["ate"]["timestamps"].size(), errors.size());
  EXPECT_DOUBLE_EQ(error_stats(errors).rmse, j["ate"]["rmse"].get<double>());
  EXPECT_EQ(j["rpe"]["errors"].size(), j["rpe"]["count"].get<size_t>());
  EXPECT_EQ(j["rpe"]["timestamps"].size(), j["rpe"]["count"].get<size_t>());
  EXPECT_GT(j["rpe"]["timestamps"][0].get<double>(), j["ate"]["timestamps"][0].get<double>());
}

// --- KITTI segments ----------------------------------------------------------------------------

TEST(EvalKittiSegments, AScaleErrorOfOnePercentIsOnePercent) {
  // A straight 1000 m line in 1 m steps; the estimate is 1 % too long everywhere. A segment
  // ends at the first pose beyond its length, so it is one step longer than named.
  const Trajectory ref = line(1001, 1.0);
  Trajectory est = ref;
  for (StampedPose& p : est) p.pose.t *= 1.01;
  const KittiSegmentResult r = kitti_segment_errors(ref, est);
  ASSERT_EQ(r.lengths.size(), 8u);
  EXPECT_EQ(r.lengths[0].segments, 90u);  // starts 0, 10, ..., 890 have 101 m ahead
  EXPECT_NEAR(r.lengths[0].translation_percent, 1.0 * 101 / 100, 1e-9);
  EXPECT_NEAR(r.lengths[7].translation_percent, 1.0 * 801 / 800, 1e-9);
  EXPECT_NEAR(r.rotation_deg_per_100m, 0.0, 1e-12);
  EXPECT_THROW(kitti_segment_errors(line(50, 1.0), line(50, 1.0)), DataError);
}

// ORB-SLAM2's paper (Mur-Artal and Tardos 2017, table 2) reports 0.70 % and 0.25 deg/100 m on
// KITTI 00 for this estimate; wisp prints the devkit's figures to those digits.
TEST(EvalKittiSegments, Kitti00OrbGivesThePublishedFigures) {
  SKIP_WITHOUT(data_file("KITTI_00_ORB.txt"));
  const CommandResult r = run({"--ref", data_file("KITTI_00_gt.txt"), "--est",
                               data_file("KITTI_00_ORB.txt"), "--format", "kitti",
                               "--kitti_segments", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json k = nlohmann::json::parse(r.out)["kitti_segments"];
  EXPECT_NEAR(k["translation_percent"].get<double>(), 0.70, 0.005);
  EXPECT_NEAR(k["rotation_deg_per_100m"].get<double>(), 0.25, 0.005);
  EXPECT_EQ(k["lengths"].size(), 8u);
}

// --- EuRoC CSV ---------------------------------------------------------------------------------

// EuRoC's ground-truth layout: ns, position, quaternion w x y z, then velocity and biases.
std::string euroc_csv(const Trajectory& t) {
  std::string text =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
      "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
      "b_a_RS_S_z [m s^-2]\n";
  char line[512];
  for (const StampedPose& s : t) {
    const long long ns = 1403636580838555648LL + static_cast<long long>(std::llround(s.t * 1e9));
    std::snprintf(line, sizeof line, "%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,0,0,0,0,0,0,0,0,0\n",
                  ns, s.pose.t.x(), s.pose.t.y(), s.pose.t.z(), s.pose.q.w(), s.pose.q.x(),
                  s.pose.q.y(), s.pose.q.z());
    text += line;
  }
  return text;
}

TEST(EvalEuroc, ReadsNanosecondsPositionsAndWxyzQuaternions) {
  TempDir dir;
  const Trajectory t = helix(20);
  const Trajectory read = read_euroc(dir.write("gt.csv", euroc_csv(t)));
  ASSERT_EQ(read.size(), t.size());
  EXPECT_NEAR(read[3].t - read[0].t, t[3].t - t[0].t, 1e-6);
  EXPECT_NEAR(read[0].t, 1403636580.838555648, 1e-6);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_LT((read[i].pose.t - t[i].pose.t).norm(), 1e-8);
    EXPECT_LT(read[i].pose.q.angularDistance(t[i].pose.q), 1e-8);
  }
  const std::string bad = dir.write("bad.csv", "#timestamp\n1,2,3\n");
  try {
    read_euroc(bad);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":2: expected at least 8 comma-separated numbers"),
              std::string::npos)
        << e.what();
  }
}

TEST(EvalEuroc, EvalTakesAEurocReferenceAndATumOrEurocEstimate) {
  TempDir dir;
  const Trajectory t = helix(60);
  Trajectory shifted = t;
  for (StampedPose& p : shifted) p.pose.t += Eigen::Vector3d(0.0, 0.0, 0.1);
  const std::string ref = dir.write("gt.csv", euroc_csv(t));
  // The TUM estimate carries the same stamps in seconds, as EuRoC runs write them.
  Trajectory in_seconds = shifted;
  for (StampedPose& p : in_seconds) p.t += 1403636580.838555648;
  write_tum(in_seconds, dir.path("est.tum"));
  const std::string csv = dir.write("est.csv", euroc_csv(shifted));
  for (const std::string& est : {dir.path("est.tum"), csv}) {
    const CommandResult r = run({"--ref", ref, "--est", est, "--format", "euroc", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["matched"].get<int>(), 60) << est;
    EXPECT_NEAR(j["ate"]["rmse"].get<double>(), 0.1, 1e-8) << est;
    EXPECT_EQ(j["options"]["format"], "euroc");
  }
}

TEST(EvalEvo, TimeOffsetShiftsTheEstimatesStampsBeforeAssociation) {
  TempDir dir;
  const Trajectory t = helix(60);
  Trajectory late = t;
  for (StampedPose& p : late) p.t += 100.0;  // the estimate's clock runs 100 s ahead
  write_tum(t, dir.path("ref.txt"));
  write_tum(late, dir.path("est.txt"));
  const CommandResult none = run({"--ref", dir.path("ref.txt"), "--est", dir.path("est.txt")});
  EXPECT_EQ(none.code, kExitInputData);
  const CommandResult r = run({"--ref", dir.path("ref.txt"), "--est", dir.path("est.txt"),
                               "--t_offset", "-100", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["matched"].get<int>(), 60);
  EXPECT_LT(j["ate"]["max"].get<double>(), 1e-9);
}

}  // namespace
}  // namespace wisp
