#include "pnp.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace wisp::vision {

int pnp_against_keyframe(Frame& f, const KeyFrame& kf, const Map& map, const std::vector<double>& scales,
                         const MatcherOptions& mo, const PnpOptions& o, const PoseOptimizerOptions& po,
                         uint64_t seed, PoseResult* result) {
  f.clear_matches();
  const auto pairs = match_keyframe(f, kf, map, mo, o.ratio);
  if (static_cast<int>(pairs.size()) < o.min_matches) return 0;
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (const auto& [i, p] : pairs) {
    const Eigen::Vector3d& x = map.points[p].pos;
    obj.emplace_back(float(x.x()), float(x.y()), float(x.z()));
    img.push_back(f.keypoints[i].pt);
  }
  const cv::Matx33d K(f.k.fx, 0, f.k.cx, 0, f.k.fy, f.k.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  (void)seed;  // OpenCV's RANSAC seeds its own generator per call: deterministic as it is
  if (!cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, o.iterations,
                          static_cast<float>(o.threshold_px), 0.99, inliers, cv::SOLVEPNP_EPNP) ||
      static_cast<int>(inliers.size()) < o.min_inliers)
    return 0;
  cv::Mat Rcv;
  cv::Rodrigues(rvec, Rcv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(Rcv, R);
  cv::cv2eigen(tvec, t);
  Eigen::Isometry3d T_cw = Eigen::Isometry3d::Identity();
  T_cw.linear() = R;
  T_cw.translation() = t;
  f.T_wc = T_cw.inverse();
  for (int j : inliers) {
    const auto& [i, p] = pairs[j];
    f.matched[i] = 1;
    f.point[i] = p;
    f.xw[i] = map.points[p].pos;
  }
  const PoseResult r = optimise_pose(f, scales, po);
  if (result) *result = r;
  if (r.inliers < o.min_inliers) {
    f.clear_matches();
    return 0;
  }
  return r.inliers;
}

}  // namespace wisp::vision
