// vision_orb's loop-detection module, linked in (wisp_vision_orb_loop), not through the loader:
// - the ORB vocabulary: save/load round trip, determinism, the L1 score, and a loader that
//   names the file and the byte offset of a truncated or corrupt file;
// - the detector on simulator frames (the sim plugin, through the loader) with the simulator's
//   ground-truth camera poses: two laps of the clean corridor (recall of true revisits,
//   precision, accuracy of the verified relative pose), the look-alike corridor (the false
//   loop between the two identical places IS verified: what WiFi gating must reject later),
//   and 7-Scenes (whatever it finds, reported).
// Keyframes are built from every frame at a low camera rate with ground-truth poses, as the
// tracker would hand them over; the map has no points, so no covisibility: the reference score
// is the previous keyframe's and candidates are excluded by time and keyframe gaps.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <Eigen/Eigenvalues>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "loader.hpp"
#include "loop_detector.hpp"
#include "orb_extractor.hpp"
#include "vocabulary.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp::vision {
namespace {

namespace fs = std::filesystem;

const std::string kVocabulary =
    std::string(WISP_SOURCE_DIR) + "/plugins/vision_orb/vocabulary/orb_vocabulary.bin";

// ---------------------------------------------------------------------------- vocabulary

std::vector<cv::Mat> random_images(int images, int per_image, uint64_t seed) {
  std::mt19937_64 rng(seed);
  // Descriptors scattered around 40 prototypes (a few flipped bits each), like real words.
  std::vector<std::array<uint8_t, 32>> protos(40);
  for (auto& p : protos)
    for (auto& b : p) b = static_cast<uint8_t>(rng());
  std::vector<cv::Mat> out;
  for (int i = 0; i < images; ++i) {
    cv::Mat m(per_image, 32, CV_8U);
    for (int r = 0; r < per_image; ++r) {
      const auto& p = protos[rng() % protos.size()];
      for (int c = 0; c < 32; ++c) m.at<uint8_t>(r, c) = p[c];
      for (int f = 0; f < 12; ++f) m.at<uint8_t>(r, rng() % 32) ^= uint8_t(1u << (rng() % 8));
    }
    out.push_back(m);
  }
  return out;
}

std::string temp_file(const std::string& name) {
  return (fs::temp_directory_path() / ("wisp_vision_loop_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::vector<char> read_bytes(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& p, const std::vector<char>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}

std::string load_error(const std::string& p) {
  try {
    Vocabulary::load(p);
  } catch (const DataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no DataError loading " << p;
  return {};
}

TEST(VisionLoopVocabulary, TrainsDeterministicallyAndRoundTripsThroughItsFile) {
  const auto images = random_images(30, 200, 7);
  VocabularyOptions o;
  o.branching = 4, o.depth = 3;
  const Vocabulary a = Vocabulary::train(images, o, 11);
  const Vocabulary b = Vocabulary::train(images, o, 11);
  EXPECT_TRUE(a == b);
  EXPECT_GT(a.size(), 20u);
  EXPECT_LE(a.size(), 64u);
  const std::string p1 = temp_file("a.bin"), p2 = temp_file("b.bin");
  a.save(p1);
  b.save(p2);
  EXPECT_EQ(read_bytes(p1), read_bytes(p2));
  const Vocabulary c = Vocabulary::load(p1);
  EXPECT_TRUE(a == c);
  for (const cv::Mat& m : images) {
    const BowVector x = a.transform(m), y = c.transform(m);
    ASSERT_EQ(x.size(), y.size());
    for (size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].first, y[i].first);
      EXPECT_EQ(x[i].second, y[i].second);
    }
  }
  fs::remove(p1), fs::remove(p2);
}

TEST(VisionLoopVocabulary, ScoreIsTheL1SimilarityOfNormalisedVectors) {
  const BowVector a{{1, 0.5}, {3, 0.25}, {7, 0.25}};
  const BowVector b{{1, 0.25}, {4, 0.5}, {7, 0.25}};
  // 1 − ½ (|0.5−0.25| + 0.25 + 0.5 + 0) = 0.5
  EXPECT_NEAR(Vocabulary::score(a, b), 0.5, 1e-12);
  EXPECT_NEAR(Vocabulary::score(b, a), 0.5, 1e-12);
  EXPECT_NEAR(Vocabulary::score(a, a), 1.0, 1e-12);
  EXPECT_NEAR(Vocabulary::score(a, BowVector{{2, 1.0}}), 0.0, 1e-12);
  // transform() gives L1-normalised vectors: an image scores 1 with itself.
  const auto images = random_images(10, 300, 3);
  const Vocabulary v = Vocabulary::train(images, {}, 5);
  const BowVector x = v.transform(images[0]);
  double sum = 0;
  for (const auto& e : x) sum += e.second;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_NEAR(Vocabulary::score(x, x), 1.0, 1e-9);
  EXPECT_LT(Vocabulary::score(x, v.transform(images[1])), 0.9);
}

TEST(VisionLoopVocabulary, TruncatedOrCorruptFilesAreDataErrorsNamingFileAndOffset) {
  const Vocabulary v = Vocabulary::train(random_images(10, 100, 1), {}, 2);
  const std::string good = temp_file("good.bin"), bad = temp_file("bad.bin");
  v.save(good);
  const std::vector<char> bytes = read_bytes(good);
  ASSERT_GT(bytes.size(), 100u);
  for (size_t len : {size_t(0), size_t(5), size_t(20), bytes.size() / 2, bytes.size() - 1}) {
    write_bytes(bad, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<long>(len)));
    const std::string msg = load_error(bad);
    EXPECT_NE(msg.find(bad), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
    EXPECT_NE(msg.find("byte " + std::to_string(len)), std::string::npos) << msg;
  }
  auto corrupt = [&](size_t at, char value) {
    std::vector<char> c = bytes;
    c[at] = value;
    write_bytes(bad, c);
    return load_error(bad);
  };
  std::string msg = corrupt(0, 'X');
  EXPECT_NE(msg.find("byte 0: not a wisp ORB vocabulary"), std::string::npos) << msg;
  msg = corrupt(8, 9);  // version
  EXPECT_NE(msg.find("byte 8: version 9"), std::string::npos) << msg;
  msg = corrupt(12, 1);  // branching 1
  EXPECT_NE(msg.find("byte 12: branching"), std::string::npos) << msg;
  msg = corrupt(bytes.size() / 2, static_cast<char>(bytes[bytes.size() / 2] ^ 0x10));  // a descriptor bit
  EXPECT_NE(msg.find("checksum mismatch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("byte " + std::to_string(bytes.size() - 8)), std::string::npos) << msg;
  std::vector<char> longer = bytes;
  longer.push_back(0);
  write_bytes(bad, longer);
  msg = load_error(bad);
  EXPECT_NE(msg.find("trailing"), std::string::npos) << msg;
  msg = load_error(temp_file("missing.bin"));
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  // Bounded like every whole-file read: a device is refused, a file over 64 MiB too, unread.
  EXPECT_EQ(load_error("/dev/zero"),
            "/dev/zero: expected a regular file, found a character device (the ORB vocabulary)");
  EXPECT_EQ(find_vocabulary("/dev/zero"), "/dev/zero");  // found; load() says what is wrong
  write_bytes(bad, bytes);
  fs::resize_file(bad, (64u << 20) + 1);
  msg = load_error(bad);
  EXPECT_NE(msg.find(bad + ": the file holds 67108865 bytes, more than the limit of 64 MiB"),
            std::string::npos)
      << msg;
  fs::remove(good), fs::remove(bad);
}

TEST(VisionLoopVocabulary, TheShippedVocabularyIsFoundAndLoads) {
  if (!fs::exists(kVocabulary)) GTEST_SKIP() << kVocabulary << " is absent (not trained yet)";
  const std::string found = find_vocabulary();
  EXPECT_TRUE(fs::exists(found)) << found;
  const Vocabulary v = load_default_vocabulary();
  EXPECT_EQ(v.branching(), 10);
  EXPECT_EQ(v.depth(), 3);
  EXPECT_GT(v.size(), 900u);
  EXPECT_LT(fs::file_size(found), 200u * 1024u);
  EXPECT_TRUE(v == Vocabulary::load(kVocabulary));
  EXPECT_THROW(find_vocabulary("/nowhere/orb_vocabulary.bin"), DataError);
}

// ---------------------------------------------------------------------- simulator frames

/// Camera (x right, y down, z forward) to body (x forward, y left, z up), the simulator's
/// mount: optical axis along the heading, optical centre camera.height_m (1 m) above the floor.
Eigen::Isometry3d body_from_camera(double height_m = 1.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0, 0, height_m);
  return T;
}

struct Sequence {
  Map map;
  std::vector<Eigen::Isometry3d> truth;  ///< camera to world, per keyframe
  double duration = 0;
  double orb_ms = 0;
};

Frame make_frame(double t, const cv::Mat& gray, const cv::Mat& depth_m, const CameraIntrinsics& k,
                 const OrbExtractor& orb) {
  DepthOptions d;
  d.edge_radius_px = 2;  // vision_orb's default
  Frame f;
  f.k = k;
  f.build(t, gray, depth_m, orb, d);
  return f;
}

void add_keyframe(Sequence& s, Frame f, const Eigen::Isometry3d& truth) {
  KeyFrame kf;
  kf.id = static_cast<int>(s.map.keyframes.size());
  f.T_wc = truth;
  kf.points.assign(f.size(), -1);
  kf.frame = std::move(f);
  s.map.keyframes.push_back(std::move(kf));
  s.truth.push_back(truth);
}

/// Every frame of the simulator at `rate_hz` as a keyframe, with its true camera pose.
Sequence simulate(const std::string& world_file, int laps, double rate_hz) {
  const std::string yaml =
      "world:\n  file: " + world_file +
      "\n  waypoints: [[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]\n"
      "robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: " + std::to_string(laps) + "}\n"
      "range: {enabled: false}\ncamera: {enabled: true, rate_hz: " + std::to_string(rate_hz) +
      ", width: 640, height: 480}\n";
  static PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, "vision_loop_test.yaml"));
  const FoundPlugin& p = loader.find("sim", PluginKind::kSource);
  p.descriptor->schema().validate(*root, "sim");
  auto sim = loader.create<Source>(p, Config(root, root.get(), "sim", 1));
  const OrbExtractor orb{OrbOptions{}};
  std::vector<Frame> frames;
  std::map<double, Pose3> gt;
  Sequence s;
  while (auto smp = sim->next()) {
    if (const auto* g = smp->as<GroundTruthSample>()) gt[smp->t] = g->pose;
    const auto* f = smp->as<RgbdFrame>();
    if (!f) continue;
    cv::Mat rgb(f->color.height, f->color.width, CV_8UC3, const_cast<uint8_t*>(f->color.data->data()));
    cv::Mat gray;
    cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
    cv::Mat d16(f->depth.height, f->depth.width, CV_16UC1, const_cast<uint8_t*>(f->depth.data->data()));
    const auto t0 = std::chrono::steady_clock::now();
    frames.push_back(make_frame(smp->t, gray, depth_to_metres(d16, f->depth.depth_unit_m, {}, f->intrinsics),
                                f->intrinsics, orb));
    s.orb_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  for (Frame& f : frames) {
    auto it = gt.lower_bound(f.t - 1e-6);
    if (it == gt.end() || std::abs(it->first - f.t) > 1e-6) {
      ADD_FAILURE() << "no ground truth at frame time " << f.t;
      continue;
    }
    s.duration = f.t;
    add_keyframe(s, std::move(f), it->second.isometry() * body_from_camera());
  }
  s.orb_ms /= std::max<size_t>(1, s.map.keyframes.size());
  return s;
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

struct Detections {
  std::vector<std::vector<LoopResult>> per_query;
  std::vector<double> ms;
  double ms_median = 0, ms_max = 0;
};

/// Detects at every keyframe against the earlier ones (then adds it), as the tracker would.
Detections run_detector(const Sequence& s, const Vocabulary& voc, const LoopDetectorOptions& o,
                        uint64_t seed, size_t every = 1) {
  LoopDetector det(voc, o, seed);
  Detections d;
  for (size_t i = 0; i < s.map.keyframes.size(); ++i) {
    const KeyFrame& kf = s.map.keyframes[i];
    d.per_query.emplace_back();
    if (i % every == 0) {
      d.per_query.back() = det.detect(kf, s.map);
      d.ms.push_back(det.last_stats().ms);
    }
    det.add(kf);
  }
  std::vector<double> ms = d.ms;
  std::sort(ms.begin(), ms.end());
  if (!ms.empty()) d.ms_median = ms[ms.size() / 2], d.ms_max = ms.back();
  return d;
}

class VisionLoopSim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(kVocabulary)) return;
    voc_ = new Vocabulary(Vocabulary::load(kVocabulary));
  }
  static void TearDownTestSuite() {
    delete voc_;
    voc_ = nullptr;
  }
  void SetUp() override {
    if (!voc_) GTEST_SKIP() << kVocabulary << " is absent (not trained yet)";
  }
  static Vocabulary* voc_;
};
Vocabulary* VisionLoopSim::voc_ = nullptr;

const std::string kStockCorridor = std::string(WISP_SOURCE_DIR) + "/config/worlds/corridor.yaml";
const std::string kUniqueCorridor = std::string(WISP_SOURCE_DIR) + "/tests/vision_loop/corridor_unique.yaml";
const std::string kUniqueLookalike =
    std::string(WISP_SOURCE_DIR) + "/tests/vision_loop/corridor_lookalike_unique.yaml";
constexpr double kRateHz = 1.0;  // a keyframe every 0.6 m (or 29 degrees of a turn)

/// Two laps of sim_corridor.yaml's path in `world`, a keyframe at every frame (cached).
const Sequence& two_laps(const std::string& world) {
  static std::map<std::string, Sequence> cache;
  auto it = cache.find(world);
  if (it == cache.end()) it = cache.emplace(world, simulate(world, 2, kRateHz)).first;
  return it->second;
}

/// Loops against ground truth: lap-2 keyframes with a lap-1 keyframe within 1 m and 20 degrees
/// are revisits, recalled when a loop within 2 m is verified; loops further than 2 m are false.
struct Outcome {
  int eligible = 0, recalled = 0, verified = 0, false_loops = 0;
  std::map<int, int> false_by_m;            ///< false loops by distance, rounded metres
  std::vector<int> true_inliers, false_inliers;
  std::vector<double> t_err, r_err;         ///< true loops: T_match_query vs ground truth (m, rad)
  bool covariance_ok = true;
  double recall() const { return eligible ? double(recalled) / eligible : 0; }
  double t_max() const { return t_err.empty() ? 0 : *std::max_element(t_err.begin(), t_err.end()); }
};

Outcome evaluate(const Sequence& s, const Detections& d, const char* label) {
  Outcome o;
  const double half = s.duration / 2;
  for (size_t q = 0; q < s.map.keyframes.size(); ++q) {
    bool revisit = false;
    if (s.map.keyframes[q].frame.t > half + 5)
      for (size_t m = 0; m < q && s.map.keyframes[m].frame.t < half - 5; ++m)
        revisit = revisit || ((s.truth[m].translation() - s.truth[q].translation()).norm() < 1.0 &&
                              angle_between(s.truth[m], s.truth[q]) < 20 * M_PI / 180);
    o.eligible += revisit;
    bool hit = false;
    for (const LoopResult& r : d.per_query[q]) {
      ++o.verified;
      const double dist = (s.truth[r.match_kf].translation() - s.truth[q].translation()).norm();
      if (dist > 2.0) {
        ++o.false_loops;
        ++o.false_by_m[static_cast<int>(std::lround(dist))];
        o.false_inliers.push_back(r.inliers);
        continue;
      }
      hit = true;
      o.true_inliers.push_back(r.inliers);
      const Eigen::Isometry3d T_true = s.truth[r.match_kf].inverse() * s.truth[q];
      o.t_err.push_back((T_true.translation() - r.T_match_query.translation()).norm());
      o.r_err.push_back(angle_between(T_true, r.T_match_query));
      const Eigen::SelfAdjointEigenSolver<Matrix6d> es(r.covariance);
      o.covariance_ok = o.covariance_ok && es.eigenvalues()(0) > 0;
    }
    o.recalled += revisit && hit;
  }
  std::vector<double> t = o.t_err, r = o.r_err;
  std::sort(t.begin(), t.end());
  std::sort(r.begin(), r.end());
  auto at = [](const std::vector<double>& v, double f) { return v.empty() ? 0.0 : v[size_t(f * (v.size() - 1))]; };
  std::printf("[ %s ] %zu keyframes, %d lap-2 revisits, recalled %d (%.1f %%); %d verified loops, %d "
              "false (> 2 m); true loops' translation error median %.4f p90 %.4f max %.4f m, rotation "
              "median %.3f max %.3f deg; detect ms median %.2f max %.2f; ORB ms/frame %.1f\n",
              label, s.map.keyframes.size(), o.eligible, o.recalled, 100 * o.recall(), o.verified,
              o.false_loops, at(t, 0.5), at(t, 0.9), at(t, 1.0), at(r, 0.5) * 180 / M_PI,
              at(r, 1.0) * 180 / M_PI, d.ms_median, d.ms_max, s.orb_ms);
  auto deciles = [&](std::vector<int> v, const char* what) {
    std::sort(v.begin(), v.end());
    std::printf("[ %s ] %s loops' inliers, deciles:", label, what);
    for (int k = 0; k <= 10 && !v.empty(); ++k) std::printf(" %d", v[k * (v.size() - 1) / 10]);
    std::printf("\n");
  };
  deciles(o.true_inliers, "true");
  if (!o.false_inliers.empty()) deciles(o.false_inliers, "false");
  if (!o.false_by_m.empty()) {
    std::printf("[ %s ] false loops by distance:", label);
    for (const auto& [m, c] : o.false_by_m) std::printf(" %d m: %d,", m, c);
    std::printf("\n");
  }
  return o;
}

TEST_F(VisionLoopSim, CorridorTwoLapsRecallAndRelativePoseAccuracy) {
  // config/sim_corridor.yaml's world as it is. Its wall textures repeat every 8 m and the east
  // and west legs look alike, so loops 8, 16, 24, 32 m apart may be verified (the images are
  // the same): precision is reported here and asserted on corridor_unique.yaml below.
  const Sequence& s = two_laps(kStockCorridor);
  ASSERT_GT(s.map.keyframes.size(), 280u);
  const Outcome o = evaluate(s, run_detector(s, *voc_, LoopDetectorOptions{}, 42), "corridor");
  EXPECT_GT(o.eligible, 100);
  EXPECT_GE(o.recall(), 0.85);
  ASSERT_FALSE(o.t_err.empty());
  EXPECT_LT(o.t_max(), 0.05);
  EXPECT_TRUE(o.covariance_ok);
}

TEST_F(VisionLoopSim, UniqueCorridorTwoLapsRecallPrecisionAndRelativePoseAccuracy) {
  const Sequence& s = two_laps(kUniqueCorridor);
  ASSERT_GT(s.map.keyframes.size(), 280u);
  const Outcome o = evaluate(s, run_detector(s, *voc_, LoopDetectorOptions{}, 42), "corridor_unique");
  EXPECT_GT(o.eligible, 100);
  EXPECT_GE(o.recall(), 0.85);
  EXPECT_EQ(o.false_loops, 0);
  ASSERT_FALSE(o.t_err.empty());
  EXPECT_LT(o.t_max(), 0.05);
  EXPECT_TRUE(o.covariance_ok);
}

TEST_F(VisionLoopSim, TheFirstKeyframesOfARunAreRecalledDespiteTheirFewCovisibleNeighbours) {
  // A covisibility graph as the tracker builds one before any loop: keyframes less than 20 s
  // apart share the points of one that fall inside the other's image, in front of it within
  // 8 m and seen from within 60 degrees of the same direction (ORB-SLAM's rule); an edge needs
  // 15 of them. The first keyframes of the run have neighbours on one side only, so their
  // group score (their own and their neighbours' BoW scores) loses to dense groups of look-alike
  // places, the turns, where the corridor's repeating textures (every 8 m) score nearly as well;
  // the detector therefore verifies the best-scoring keyframes themselves too (best_candidates).
  // Keyframes as the tracker inserts them: every 0.6 m or 8 degrees, so the turns are dense.
  const Sequence all = simulate(kStockCorridor, 2, 5.0);
  Sequence s;
  s.duration = all.duration;
  for (size_t i = 0; i < all.map.keyframes.size(); ++i) {
    const Eigen::Isometry3d& T = all.truth[i];
    if (!s.truth.empty() && (T.translation() - s.truth.back().translation()).norm() < 0.6 &&
        angle_between(T, s.truth.back()) < 8 * M_PI / 180)
      continue;
    add_keyframe(s, all.map.keyframes[i].frame, T);
  }
  const int n = static_cast<int>(s.map.keyframes.size());
  for (int i = 0; i < n; ++i) {
    const Frame& a = s.map.keyframes[i].frame;
    for (int j = i + 1; j < n && s.map.keyframes[j].frame.t - a.t < 20; ++j) {
      const Frame& b = s.map.keyframes[j].frame;
      const Eigen::Isometry3d b_from_a = s.truth[j].inverse() * s.truth[i];
      int shared = 0;
      for (int k = 0; k < static_cast<int>(a.size()); ++k) {
        if (!(a.depth[k] > 0)) continue;
        const Eigen::Vector3d pa = a.unproject(k), pb = b_from_a * pa;
        if (pb.z() <= 0.1 || pb.norm() > 8) continue;
        const double u = b.k.fx * pb.x() / pb.z() + b.k.cx, v = b.k.fy * pb.y() / pb.z() + b.k.cy;
        const Eigen::Vector3d ray_a = s.truth[i].linear() * pa.normalized();
        const Eigen::Vector3d ray_b = s.truth[j].linear() * pb.normalized();
        shared += u >= 0 && v >= 0 && u < b.width && v < b.height && ray_a.dot(ray_b) > 0.5;
      }
      if (shared >= 15) s.map.keyframes[i].covis[j] = s.map.keyframes[j].covis[i] = shared;
    }
  }
  size_t edges = 0;
  for (const KeyFrame& k : s.map.keyframes) edges += k.covis.size();
  std::printf("[ corridor, covisibility ] %zu keyframes, %.1f covisible neighbours each\n", s.map.keyframes.size(), double(edges) / n);
  // Lap-2 keyframes whose place was first seen in the first 30 s of the run.
  constexpr double kStart = 30;
  auto recall_of_the_start = [&](int best_candidates) {
    LoopDetectorOptions o;
    o.best_candidates = best_candidates;
    const Detections d = run_detector(s, *voc_, o, 42);
    int eligible = 0, recalled = 0;
    for (int q = 0; q < n; ++q) {
      if (s.map.keyframes[q].frame.t < s.duration / 2 + 5) continue;
      bool revisit = false, hit = false;
      for (int m = 0; m < q && s.map.keyframes[m].frame.t < kStart; ++m)
        revisit = revisit || ((s.truth[m].translation() - s.truth[q].translation()).norm() < 1.0 &&
                              angle_between(s.truth[m], s.truth[q]) < 20 * M_PI / 180);
      for (const LoopResult& r : d.per_query[q])
        hit = hit || (s.truth[r.match_kf].translation() - s.truth[q].translation()).norm() < 2.0;
      eligible += revisit;
      recalled += revisit && hit;
    }
    std::printf("[ corridor, covisibility ] best_candidates %d: %d of %d lap-2 revisits of the first "
                "30 s recalled\n", best_candidates, recalled, eligible);
    return std::make_pair(recalled, eligible);
  };
  const auto [without, eligible] = recall_of_the_start(0);
  const auto [with, eligible2] = recall_of_the_start(LoopDetectorOptions{}.best_candidates);
  ASSERT_GE(eligible, 5);
  EXPECT_EQ(eligible, eligible2);
  EXPECT_GE(with, 0.8 * eligible);
  EXPECT_GT(with, without);
}

TEST_F(VisionLoopSim, SameSeedSameLoops) {
  // One lap of the look-alike corridor: its loops are the false ones between the twins.
  const Sequence s = simulate(kUniqueLookalike, 1, kRateHz);
  const Detections a = run_detector(s, *voc_, LoopDetectorOptions{}, 7);
  const Detections b = run_detector(s, *voc_, LoopDetectorOptions{}, 7);
  ASSERT_EQ(a.per_query.size(), b.per_query.size());
  int loops = 0;
  for (size_t q = 0; q < a.per_query.size(); ++q) {
    ASSERT_EQ(a.per_query[q].size(), b.per_query[q].size()) << q;
    for (size_t i = 0; i < a.per_query[q].size(); ++i, ++loops) {
      EXPECT_EQ(a.per_query[q][i].match_kf, b.per_query[q][i].match_kf);
      EXPECT_EQ(a.per_query[q][i].inliers, b.per_query[q][i].inliers);
      EXPECT_TRUE(a.per_query[q][i].T_match_query.isApprox(b.per_query[q][i].T_match_query, 0));
      EXPECT_TRUE(a.per_query[q][i].covariance == b.per_query[q][i].covariance);
    }
  }
  EXPECT_GT(loops, 10);
}

/// False loops (> 2 m) of one lap in `world`: between the look-alike places and elsewhere.
std::pair<int, int> lookalike_loops(const std::string& world, const Vocabulary& voc, const char* label,
                                    bool print_each) {
  // One lap is enough: the robot passes the south twin (x 12-18, t ~11-21 s) and then the
  // north twin (x 30-24, t ~88-98 s).
  const Sequence s = simulate(world, 1, kRateHz);
  const Detections d = run_detector(s, voc, LoopDetectorOptions{}, 42);
  // The decals map south x (driving east) to north 42 − x (driving west); the twin walls are
  // seen from up to a few metres outside their boxes.
  auto south = [](const Eigen::Vector3d& p) { return p.x() > 6 && p.x() < 20 && p.y() < 8; };
  auto north = [](const Eigen::Vector3d& p) { return p.x() > 22 && p.x() < 36 && p.y() > 13; };
  auto mirrored = [](const Eigen::Vector3d& s, const Eigen::Vector3d& n) {
    return std::abs(n.x() - (42 - s.x())) < 2.0;
  };
  int between_twins = 0, other = 0;
  for (size_t q = 0; q < d.per_query.size(); ++q)
    for (const LoopResult& r : d.per_query[q]) {
      const Eigen::Vector3d a = s.truth[q].translation(), b = s.truth[r.match_kf].translation();
      if ((a - b).norm() <= 2.0) continue;
      const bool twins = (south(a) && north(b) && mirrored(a, b)) || (north(a) && south(b) && mirrored(b, a));
      between_twins += twins;
      other += !twins;
      if (print_each || twins)
        std::printf("[ %s ] keyframe %zu (%.1f, %.1f) t %.1f -> %d (%.1f, %.1f) t %.1f: %.1f m "
                    "apart, %d inliers, score %.3f%s\n",
                    label, q, a.x(), a.y(), s.map.keyframes[q].frame.t, r.match_kf, b.x(), b.y(),
                    s.map.keyframes[r.match_kf].frame.t, (a - b).norm(), r.inliers, r.score,
                    twins ? " (the look-alike places)" : "");
    }
  std::printf("[ %s ] %d false loops between the look-alike places, %d elsewhere; detect ms median "
              "%.2f\n",
              label, between_twins, other, d.ms_median);
  return {between_twins, other};
}

TEST_F(VisionLoopSim, LookalikeCorridorTheFalseLoopIsVerified) {
  // In the uniquely textured corridor the twins are the only places that look alike.
  const auto [twins, other] = lookalike_loops(kUniqueLookalike, *voc_, "lookalike_unique", true);
  EXPECT_GE(twins, 1) << "the look-alike false loop was not verified";
  EXPECT_EQ(other, 0) << "false loops elsewhere than between the look-alike places";
}

TEST_F(VisionLoopSim, StockLookalikeCorridorTheFalseLoopIsVerified) {
  // config/sim_lookalike.yaml's world as it is: the twins' loop is verified, among the loops
  // that its repeating textures produce everywhere (see the corridor test above).
  const std::string world = std::string(WISP_SOURCE_DIR) + "/config/worlds/corridor_lookalike.yaml";
  const auto [twins, other] = lookalike_loops(world, *voc_, "lookalike", false);
  EXPECT_GE(twins, 1) << "the look-alike false loop was not verified";
}

TEST_F(VisionLoopSim, SevenScenesReportsWhatItFinds) {
  const std::string dir = std::string(WISP_DATA_DIR) + "/rgbd/7scenes";
  if (!fs::exists(dir + "/frame-000000.color.jpg"))
    GTEST_SKIP() << "data folder " << dir << " is absent: skipped";
  const OrbExtractor orb{OrbOptions{}};
  const CameraIntrinsics k{585, 585, 320, 240, 640, 480};
  Sequence s;
  for (int i = 0;; i += 10) {
    char name[64];
    std::snprintf(name, sizeof name, "/frame-%06d", i);
    const std::string base = dir + name;
    if (!fs::exists(base + ".color.jpg")) break;
    const cv::Mat gray = cv::imread(base + ".color.jpg", cv::IMREAD_GRAYSCALE);
    const cv::Mat d16 = cv::imread(base + ".depth.png", cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(gray.empty() || d16.empty()) << base;
    std::ifstream pf(base + ".pose.txt");
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) pf >> M(r, c);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.matrix() = M;
    add_keyframe(s, make_frame(i / 30.0, gray, depth_to_metres(d16, 0.001, {}, k), k, orb), T);
  }
  ASSERT_GT(s.map.keyframes.size(), 10u);
  LoopDetectorOptions o;
  o.min_gap_keyframes = 5;  // a keyframe every 10 frames: 50 frames apart
  o.min_gap_s = 0;
  const Detections d = run_detector(s, *voc_, o, 42);
  int loops = 0;
  for (size_t q = 0; q < d.per_query.size(); ++q)
    for (const LoopResult& r : d.per_query[q]) {
      ++loops;
      const Eigen::Isometry3d T_true = s.truth[r.match_kf].inverse() * s.truth[q];
      std::printf("[ 7-Scenes ] frame %zu -> frame %d: %d inliers, score %.3f, cameras %.2f m "
                  "apart, relative pose error %.3f m %.2f deg\n",
                  q * 10, r.match_kf * 10, r.inliers, r.score,
                  (s.truth[r.match_kf].translation() - s.truth[q].translation()).norm(),
                  (T_true.translation() - r.T_match_query.translation()).norm(),
                  angle_between(T_true, r.T_match_query) * 180 / M_PI);
    }
  std::printf("[ 7-Scenes ] %zu keyframes (every 10th frame), %d loops verified, detect ms median %.2f\n",
              s.map.keyframes.size(), loops, d.ms_median);
}

}  // namespace
}  // namespace wisp::vision
