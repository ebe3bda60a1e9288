#include "matcher.hpp"

#include <cmath>

namespace wisp::vision {

int search_by_projection(Frame& f, const std::vector<Candidate>& cands, const std::vector<double>& scales,
                         const MatcherOptions& o, double radius_scale) {
  const Eigen::Isometry3d T_cw = f.T_wc.inverse();
  const Eigen::Vector3d centre = f.T_wc.translation();
  const int levels = static_cast<int>(scales.size());
  const double log_scale = std::log(scales.size() > 1 ? scales[1] : 1.2);
  std::vector<int> best_dist(f.size(), 256);
  std::vector<int> rot_bin(f.size(), -1);
  int added = 0;
  for (const Candidate& c : cands) {
    const Eigen::Vector3d pc = T_cw * c.xw;
    if (pc.z() <= 0.05) continue;
    const double u = f.k.fx * pc.x() / pc.z() + f.k.cx, v = f.k.fy * pc.y() / pc.z() + f.k.cy;
    if (u < 0 || v < 0 || u >= f.width || v >= f.height) continue;
    int level = c.level;
    if (level < 0) {
      const double dist = (c.xw - centre).norm();
      if (c.max_dist > 0 && (dist < 0.8 * c.min_dist || dist > 1.2 * c.max_dist)) continue;
      level = c.max_dist > 0 ? static_cast<int>(std::ceil(std::log(c.max_dist / dist) / log_scale)) : 0;
      level = std::max(0, std::min(levels - 1, level));
    }
    const double r = o.window_px * radius_scale * scales[level];
    int best = 256, second = 256, best_i = -1, best_level = -1, second_level = -1;
    for (int i : f.near(u, v, r, level - 1, level + 1)) {
      if (f.matched[i] && f.point[i] >= 0) continue;
      const int d = hamming(c.descriptor, f.descriptors.ptr<uchar>(i));
      if (d < best) {
        second = best, second_level = best_level;
        best = d, best_i = i, best_level = f.keypoints[i].octave;
      } else if (d < second) {
        second = d, second_level = f.keypoints[i].octave;
      }
    }
    if (best_i < 0 || best > o.max_distance) continue;
    if (best_level == second_level && best > o.ratio * second) continue;
    if (best >= best_dist[best_i]) continue;  // the keypoint keeps its better candidate
    if (!f.matched[best_i]) ++added;
    best_dist[best_i] = best;
    f.matched[best_i] = 1;
    f.outlier[best_i] = 0;
    f.xw[best_i] = c.xw;
    f.point[best_i] = c.point;
    if (c.angle >= 0) {
      float rot = c.angle - f.keypoints[best_i].angle;
      if (rot < 0) rot += 360.f;
      rot_bin[best_i] = std::min(29, static_cast<int>(rot / 12.f));
    }
  }
  if (o.check_orientation) {
    int hist[30] = {0};
    for (int b : rot_bin) if (b >= 0) ++hist[b];
    int top[3] = {-1, -1, -1};
    for (int b = 0; b < 30; ++b) {
      if (top[0] < 0 || hist[b] > hist[top[0]]) top[2] = top[1], top[1] = top[0], top[0] = b;
      else if (top[1] < 0 || hist[b] > hist[top[1]]) top[2] = top[1], top[1] = b;
      else if (top[2] < 0 || hist[b] > hist[top[2]]) top[2] = b;
    }
    for (size_t i = 0; i < f.size(); ++i) {
      const int b = rot_bin[i];
      if (b < 0 || b == top[0]) continue;
      // The second and third bins only when they hold a real share (ORB-SLAM's 10 % rule).
      if ((b == top[1] && hist[b] >= 0.1 * hist[top[0]]) || (b == top[2] && hist[b] >= 0.1 * hist[top[0]]))
        continue;
      f.matched[i] = 0, f.point[i] = -1, --added;
    }
  }
  return added;
}

std::vector<std::pair<int, int>> match_keyframe(const Frame& f, const KeyFrame& kf, const Map& map,
                                                const MatcherOptions& o, double ratio) {
  std::vector<std::pair<int, int>> out;
  std::vector<int> taken(f.size(), 256), owner(f.size(), -1);
  for (size_t j = 0; j < kf.points.size(); ++j) {
    const int p = kf.points[j];
    if (p < 0 || map.points[p].bad) continue;
    const uchar* d = map.points[p].descriptor.ptr<uchar>();
    int best = 256, second = 256, best_i = -1;
    for (size_t i = 0; i < f.size(); ++i) {
      const int h = hamming(d, f.descriptors.ptr<uchar>(static_cast<int>(i)));
      if (h < best) second = best, best = h, best_i = static_cast<int>(i);
      else if (h < second) second = h;
    }
    if (best_i < 0 || best > o.max_distance * 3 / 4 || best > ratio * second) continue;
    if (best < taken[best_i]) taken[best_i] = best, owner[best_i] = p;
  }
  for (size_t i = 0; i < f.size(); ++i)
    if (owner[i] >= 0) out.push_back({static_cast<int>(i), owner[i]});
  return out;
}

}  // namespace wisp::vision
