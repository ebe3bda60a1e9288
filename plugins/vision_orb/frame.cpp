#include "frame.hpp"

#include <cmath>

namespace wisp::vision {

int hamming(const uchar* a, const uchar* b) {
  const uint64_t* pa = reinterpret_cast<const uint64_t*>(a);
  const uint64_t* pb = reinterpret_cast<const uint64_t*>(b);
  int d = 0;
  for (int i = 0; i < 4; ++i) d += __builtin_popcountll(pa[i] ^ pb[i]);
  return d;
}

cv::Mat depth_to_metres(const cv::Mat& depth16, double unit_m, const DepthOptions& d,
                        const CameraIntrinsics& colour) {
  cv::Mat m(depth16.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < depth16.rows; ++y) {
    const uint16_t* src = depth16.ptr<uint16_t>(y);
    float* dst = m.ptr<float>(y);
    for (int x = 0; x < depth16.cols; ++x) {
      const double z = src[x] * unit_m;
      if (src[x] != 0 && src[x] != 65535 && z >= d.min_m && z <= d.max_m) dst[x] = float(z);
    }
  }
  if (!d.register_depth) return m;
  // Forward-warp every depth pixel into the colour camera, keeping the nearest (z-buffer).
  cv::Mat reg(depth16.size(), CV_32F, cv::Scalar(0));
  const CameraIntrinsics& k = d.depth_intrinsics;
  const Eigen::Matrix3d R = d.colour_from_depth.linear();
  const Eigen::Vector3d t = d.colour_from_depth.translation();
  for (int y = 0; y < m.rows; ++y) {
    const float* src = m.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) {
      if (src[x] <= 0) continue;
      const Eigen::Vector3d p(( x - k.cx) / k.fx * src[x], (y - k.cy) / k.fy * src[x], src[x]);
      const Eigen::Vector3d c = R * p + t;
      if (c.z() <= 0) continue;
      const int u = static_cast<int>(std::lround(colour.fx * c.x() / c.z() + colour.cx));
      const int v = static_cast<int>(std::lround(colour.fy * c.y() / c.z() + colour.cy));
      if (u < 0 || v < 0 || u >= reg.cols || v >= reg.rows) continue;
      float& z = reg.at<float>(v, u);
      if (z == 0 || c.z() < z) z = float(c.z());
    }
  }
  return reg;
}

void Frame::build(double time, const cv::Mat& gray, const cv::Mat& depth_m,
                  const OrbExtractor& orb, const DepthOptions& d) {
  t = time;
  width = gray.cols;
  height = gray.rows;
  orb.extract(gray, keypoints, descriptors);
  const size_t n = keypoints.size();
  depth.assign(n, 0.f);
  for (size_t i = 0; i < n; ++i) {
    const int u = cvRound(keypoints[i].pt.x), v = cvRound(keypoints[i].pt.y);
    if (u >= 0 && v >= 0 && u < depth_m.cols && v < depth_m.rows) depth[i] = depth_m.at<float>(v, u);
    // A keypoint on a depth discontinuity (corners are often on object boundaries, and
    // unregistered depth is offset from colour) reads a depth of either side: no depth then.
    const float z = depth[i];
    if (!(z > 0) || d.edge_radius_px <= 0) continue;
    const int r = d.edge_radius_px;
    const float tol = static_cast<float>(d.edge_ratio) * z;
    for (int y = std::max(0, v - r); y <= std::min(depth_m.rows - 1, v + r) && depth[i] > 0; ++y)
      for (int x = std::max(0, u - r); x <= std::min(depth_m.cols - 1, u + r); ++x) {
        const float zn = depth_m.at<float>(y, x);
        if (zn > 0 && std::abs(zn - z) > tol) {
          depth[i] = 0.f;
          break;
        }
      }
  }
  cols_ = (width + kCell - 1) / kCell;
  rows_ = (height + kCell - 1) / kCell;
  grid_.assign(cols_ * rows_, {});
  for (size_t i = 0; i < n; ++i) {
    const int cx = std::min(cols_ - 1, std::max(0, int(keypoints[i].pt.x / kCell)));
    const int cy = std::min(rows_ - 1, std::max(0, int(keypoints[i].pt.y / kCell)));
    grid_[cy * cols_ + cx].push_back(static_cast<int>(i));
  }
  clear_matches();
}

void Frame::clear_matches() {
  const size_t n = keypoints.size();
  point.assign(n, -1);
  xw.assign(n, Eigen::Vector3d::Zero());
  matched.assign(n, 0);
  outlier.assign(n, 0);
}

std::vector<int> Frame::near(double u, double v, double r, int min_level, int max_level) const {
  std::vector<int> out;
  if (grid_.empty()) return out;
  const int x0 = std::max(0, int(std::floor((u - r) / kCell)));
  const int x1 = std::min(cols_ - 1, int(std::floor((u + r) / kCell)));
  const int y0 = std::max(0, int(std::floor((v - r) / kCell)));
  const int y1 = std::min(rows_ - 1, int(std::floor((v + r) / kCell)));
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx)
      for (int i : grid_[cy * cols_ + cx]) {
        const cv::KeyPoint& kp = keypoints[i];
        if (kp.octave < min_level || kp.octave > max_level) continue;
        const double du = kp.pt.x - u, dv = kp.pt.y - v;
        if (du * du + dv * dv <= r * r) out.push_back(i);
      }
  return out;
}

Eigen::Vector3d Frame::unproject(int i) const {
  const double z = depth[i];
  return {(keypoints[i].pt.x - k.cx) / k.fx * z, (keypoints[i].pt.y - k.cy) / k.fy * z, z};
}

}  // namespace wisp::vision
