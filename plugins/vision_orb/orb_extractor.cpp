#include "orb_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace wisp::vision {
namespace {

constexpr int kPatchRadius = 15;  // orientation patch (ORB's 31-pixel patch)
constexpr int kEdge = 19;         // descriptor patch plus blur margin

using Cells = std::vector<std::vector<cv::KeyPoint>>;

// FAST corners of each cell of a grid over the level (inside the edge margin), strongest first;
// a cell with none at `threshold` tries `min_threshold`. Empty when the level is too small.
Cells cell_corners(const cv::Mat& level, int cell_px, int threshold, int min_threshold) {
  const int x0 = kEdge, y0 = kEdge, x1 = level.cols - kEdge, y1 = level.rows - kEdge;
  if (x1 - x0 < 8 || y1 - y0 < 8) return {};
  const int nx = std::max(1, (x1 - x0) / cell_px), ny = std::max(1, (y1 - y0) / cell_px);
  const double wx = double(x1 - x0) / nx, wy = double(y1 - y0) / ny;
  Cells cells(nx * ny);
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      // FAST needs 3 pixels around a candidate: detect on the cell grown by 3.
      const int ax = static_cast<int>(x0 + cx * wx), ay = static_cast<int>(y0 + cy * wy);
      const int bx = static_cast<int>(x0 + (cx + 1) * wx), by = static_cast<int>(y0 + (cy + 1) * wy);
      const cv::Rect roi(ax - 3, ay - 3, bx - ax + 6, by - ay + 6);
      std::vector<cv::KeyPoint>& cell = cells[cy * nx + cx];
      cv::FAST(level(roi), cell, threshold, true);
      if (cell.empty()) cv::FAST(level(roi), cell, min_threshold, true);
      for (auto& k : cell) k.pt += cv::Point2f(roi.x, roi.y);
      cell.erase(std::remove_if(cell.begin(), cell.end(),
                                [&](const cv::KeyPoint& k) {
                                  return k.pt.x < ax || k.pt.x >= bx || k.pt.y < ay || k.pt.y >= by;
                                }),
                 cell.end());
      std::sort(cell.begin(), cell.end(),
                [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    }
  }
  return cells;
}

// Round-robin over the cells, best first, until `want` are chosen: spread over the image.
std::vector<cv::KeyPoint> round_robin(const Cells& cells, int want) {
  std::vector<cv::KeyPoint> chosen;
  for (size_t rank = 0; static_cast<int>(chosen.size()) < want; ++rank) {
    bool any = false;
    for (const auto& cell : cells) {
      if (rank >= cell.size()) continue;
      any = true;
      chosen.push_back(cell[rank]);
      if (static_cast<int>(chosen.size()) >= want) break;
    }
    if (!any) break;
  }
  return chosen;
}

// The keypoint's orientation (degrees, [0, 360)) by the intensity centroid of the circular
// patch whose row half-widths are `umax`.
float orientation(const cv::Mat& level, const cv::KeyPoint& k, const std::vector<int>& umax) {
  const int u0 = cvRound(k.pt.x), v0 = cvRound(k.pt.y);
  double m01 = 0, m10 = 0;
  for (int u = -kPatchRadius; u <= kPatchRadius; ++u) m10 += u * level.at<uchar>(v0, u0 + u);
  for (int v = 1; v <= kPatchRadius; ++v) {
    const uchar* up = level.ptr<uchar>(v0 - v);
    const uchar* dn = level.ptr<uchar>(v0 + v);
    for (int u = -umax[v]; u <= umax[v]; ++u) {
      m10 += u * (up[u0 + u] + dn[u0 + u]);
      m01 += v * (dn[u0 + u] - up[u0 + u]);
    }
  }
  float angle = static_cast<float>(std::atan2(m01, m10) * 180.0 / CV_PI);
  if (angle < 0) angle += 360.f;
  return angle;
}

}  // namespace

OrbExtractor::OrbExtractor(const OrbOptions& o) : o_(o) {
  scales_.resize(o.levels);
  for (int l = 0; l < o.levels; ++l) scales_[l] = std::pow(o.scale, l);
  // Budget per level decreasing geometrically with the level's area scale.
  const double f = 1.0 / o.scale;
  double n = o.features * (1 - f) / (1 - std::pow(f, o.levels));
  int total = 0;
  per_level_.resize(o.levels);
  for (int l = 0; l + 1 < o.levels; ++l) {
    per_level_[l] = static_cast<int>(std::lround(n));
    total += per_level_[l];
    n *= f;
  }
  per_level_.back() = std::max(0, o.features - total);
  umax_.resize(kPatchRadius + 1);
  for (int v = 0; v <= kPatchRadius; ++v)
    umax_[v] = static_cast<int>(std::floor(std::sqrt(kPatchRadius * kPatchRadius - v * v + 0.5)));
  orb_ = cv::ORB::create(o.features, static_cast<float>(o.scale), o.levels, kEdge, 0, 2,
                         cv::ORB::HARRIS_SCORE, 31, o.fast_threshold);
}

void OrbExtractor::extract(const cv::Mat& gray, std::vector<cv::KeyPoint>& keypoints,
                           cv::Mat& descriptors) const {
  keypoints.clear();
  cv::Mat level = gray;
  for (int l = 0; l < o_.levels; ++l) {
    if (l > 0) {
      const cv::Size sz(static_cast<int>(std::lround(gray.cols / scales_[l])),
                        static_cast<int>(std::lround(gray.rows / scales_[l])));
      cv::resize(gray, level, sz, 0, 0, cv::INTER_LINEAR);
    }
    const Cells cells = cell_corners(level, o_.cell_px, o_.fast_threshold, o_.fast_min_threshold);
    if (cells.empty()) break;
    const float s = static_cast<float>(scales_[l]);
    for (cv::KeyPoint& k : round_robin(cells, per_level_[l])) {
      k.angle = orientation(level, k, umax_);
      k.octave = l;
      k.size = 31.f * s;
      k.pt *= s;
      keypoints.push_back(k);
    }
  }
  // OpenCV computes the rotated BRIEF descriptors on its own (blurred) pyramid from the
  // octaves and angles set above; keypoints too close to a border are dropped there.
  orb_->compute(gray, keypoints, descriptors);
  // OpenCV places a level's keypoint at its level coordinate times the scale; the pixel it
  // came from is centred at (x + 0.5) · (W / W_l) − 0.5 of the full image (the level image is
  // W_l = round(W / s) wide, resized centre to centre). The plain product is off by up to
  // 0.5 · (s − 1) plus the rounding of W_l: 1–3 px on the top levels, towards the top left.
  // A point first seen on a high level and tracked later on a low one then pulls the pose by
  // that much, the same way every time (measured: heading drift on the simulator).
  for (cv::KeyPoint& k : keypoints) {
    const int l = k.octave;
    if (l <= 0) continue;
    const double s = scales_[l];
    const double wl = std::lround(gray.cols / s), hl = std::lround(gray.rows / s);
    k.pt.x = static_cast<float>((k.pt.x / s + 0.5) * (gray.cols / wl) - 0.5);
    k.pt.y = static_cast<float>((k.pt.y / s + 0.5) * (gray.rows / hl) - 0.5);
  }
}

}  // namespace wisp::vision
