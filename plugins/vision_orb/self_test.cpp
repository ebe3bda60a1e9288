#include "self_test.hpp"

#include <random>

#include "local_ba.hpp"
#include "pnp.hpp"

namespace wisp::vision {
namespace {

const CameraIntrinsics kK{585, 585, 320, 240, 640, 480};

double rot_err(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

Eigen::Isometry3d pose(double x, double y, double z, double yaw, double pitch) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX())).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// A frame observing world points `pts` from T_wc with pixel noise; random descriptors.
Frame observe(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& T_wc, std::mt19937& rng,
              std::vector<int>* index) {
  std::normal_distribution<double> px(0, 0.5);
  Frame f;
  f.k = kK;
  f.width = 640, f.height = 480;
  const Eigen::Isometry3d T_cw = T_wc.inverse();
  std::vector<cv::KeyPoint> kps;
  std::vector<float> depth;
  for (size_t j = 0; j < pts.size(); ++j) {
    const Eigen::Vector3d c = T_cw * pts[j];
    const double u = kK.fx * c.x() / c.z() + kK.cx + px(rng), v = kK.fy * c.y() / c.z() + kK.cy + px(rng);
    if (c.z() < 0.2 || u < 0 || v < 0 || u >= 640 || v >= 480) continue;
    kps.emplace_back(cv::Point2f(float(u), float(v)), 31.f, 0.f, 1.f, 0);
    depth.push_back(float(c.z() * (1 + 0.002 * px(rng))));
    if (index) index->push_back(static_cast<int>(j));
  }
  f.keypoints = kps;
  f.depth = depth;
  f.descriptors = cv::Mat(static_cast<int>(kps.size()), 32, CV_8U);
  cv::randu(f.descriptors, 0, 256);
  f.clear_matches();
  return f;
}

std::vector<Eigen::Vector3d> scene(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.5, 1.5), z(1.5, 4.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), z(rng));
  return pts;
}

}  // namespace

Metrics self_test_pose(uint64_t seed) {
  std::mt19937 rng(static_cast<uint32_t>(seed));
  const std::vector<double> scales{1.0, 1.2, 1.44, 1.728, 2.07, 2.49, 2.99, 3.58};
  const auto pts = scene(rng, 200);
  const Eigen::Isometry3d truth = pose(0.2, -0.1, 0.3, 0.15, -0.05);
  std::vector<int> index;
  Frame f = observe(pts, truth, rng, &index);
  std::uniform_real_distribution<double> junk(-1, 1);
  for (size_t i = 0; i < f.size(); ++i) {
    f.matched[i] = 1;
    f.xw[i] = pts[index[i]];
    if (i % 10 < 3) f.xw[i] += Eigen::Vector3d(junk(rng), junk(rng), junk(rng));  // 30 % wrong
  }
  f.T_wc = truth * pose(0.05, 0.03, -0.04, 0.03, 0.02);
  const PoseOptimizerOptions po;
  const PoseResult r = optimise_pose(f, scales, po);
  Metrics m{{"pose.translation_error_m", (f.T_wc.translation() - truth.translation()).norm()},
            {"pose.rotation_error_rad", rot_err(f.T_wc, truth)},
            {"pose.inliers", double(r.inliers)},
            {"pose.matches", double(f.size())},
            {"pose.min_eigenvalue", r.min_eigenvalue}};
  // PnP-RANSAC from nothing against a keyframe holding the points.
  Map map;
  Frame kf_frame = f;
  kf_frame.T_wc = truth;
  map.add_keyframe(kf_frame);
  for (size_t i = 0; i < f.size(); ++i) map.add_point(f.xw[i], 0, static_cast<int>(i));
  Frame g = f;
  g.T_wc = Eigen::Isometry3d::Identity();
  PoseResult pr;
  const int inl = pnp_against_keyframe(g, map.keyframes[0], map, scales, MatcherOptions{}, PnpOptions{},
                                       po, seed, &pr);
  m["pnp.inliers"] = inl;
  m["pnp.translation_error_m"] = (g.T_wc.translation() - truth.translation()).norm();
  m["pnp.rotation_error_rad"] = rot_err(g.T_wc, truth);
  return m;
}

Metrics self_test_ba(uint64_t seed) {
  std::mt19937 rng(static_cast<uint32_t>(seed));
  const std::vector<double> scales{1.0, 1.2, 1.44, 1.728, 2.07, 2.49, 2.99, 3.58};
  const auto pts = scene(rng, 300);
  std::vector<Eigen::Isometry3d> truth{pose(0, 0, 0, 0, 0), pose(0.3, 0, 0, -0.05, 0),
                                       pose(0.6, 0.1, 0.1, -0.1, 0.02), pose(0.9, 0.1, 0.2, -0.15, 0)};
  Map map;
  std::normal_distribution<double> n(0, 1);
  std::vector<int> point_of(pts.size(), -1);
  for (size_t k = 0; k < truth.size(); ++k) {
    std::vector<int> index;
    Frame f = observe(pts, truth[k], rng, &index);
    // Poses after the first start off by a few centimetres and a degree.
    f.T_wc = k == 0 ? truth[k] : truth[k] * pose(0.03 * n(rng), 0.03 * n(rng), 0.03 * n(rng), 0.02 * n(rng), 0.02 * n(rng));
    const int kf = map.add_keyframe(f);
    for (size_t i = 0; i < index.size(); ++i) {
      const int j = index[i];
      if (point_of[j] < 0) point_of[j] = map.add_point(pts[j] + 0.03 * Eigen::Vector3d(n(rng), n(rng), n(rng)), kf, static_cast<int>(i));
      else map.add_observation(point_of[j], kf, static_cast<int>(i));
    }
  }
  auto errors = [&](const char* tag, Metrics& m) {
    double te = 0, pe = 0;
    for (size_t k = 1; k < truth.size(); ++k)
      te = std::max(te, (map.keyframes[k].frame.T_wc.translation() - truth[k].translation()).norm());
    int np = 0;
    for (size_t j = 0; j < pts.size(); ++j)
      if (point_of[j] >= 0 && !map.points[point_of[j]].bad) pe += (map.points[point_of[j]].pos - pts[j]).squaredNorm(), ++np;
    m[std::string("ba.") + tag + ".max_pose_error_m"] = te;
    m[std::string("ba.") + tag + ".point_rmse_m"] = std::sqrt(pe / std::max(1, np));
  };
  Metrics m;
  errors("before", m);
  LocalBaOptions o;
  o.iterations = 20;
  const LocalBaResult r = full_bundle_adjustment(map, 0, scales, o);
  errors("after", m);
  m["ba.observations"] = r.observations;
  m["ba.removed"] = r.removed;
  return m;
}

}  // namespace wisp::vision
