#include "map.hpp"

#include <algorithm>
#include <cstring>

namespace wisp::vision {
namespace {
constexpr int kMinCovisWeight = 15;  // shared points that make an edge
}

int Map::add_keyframe(const Frame& f) {
  KeyFrame kf;
  kf.id = static_cast<int>(keyframes.size());
  kf.frame = f;
  kf.points.assign(f.size(), -1);
  keyframes.push_back(std::move(kf));
  KeyFrame& k = keyframes.back();
  for (size_t i = 0; i < f.size(); ++i) {
    const int p = f.point[i];
    if (p >= 0 && !f.outlier[i] && !points[p].bad && !points[p].obs.count(k.id))
      add_observation(p, k.id, static_cast<int>(i));
  }
  return k.id;
}

int Map::add_point(const Eigen::Vector3d& pos, int kf, int kp) {
  MapPoint p;
  p.pos = pos;
  p.first_kf = p.ref_kf = kf;
  p.descriptor = keyframes[kf].frame.descriptors.row(kp).clone();
  points.push_back(std::move(p));
  const int id = static_cast<int>(points.size()) - 1;
  add_observation(id, kf, kp);
  return id;
}

void Map::add_observation(int point, int kf, int kp) {
  points[point].obs[kf] = kp;
  keyframes[kf].points[kp] = point;
}

void Map::erase_observation(int point, int kf) {
  MapPoint& p = points[point];
  auto it = p.obs.find(kf);
  if (it == p.obs.end()) return;
  keyframes[kf].points[it->second] = -1;
  p.obs.erase(it);
  if (p.obs.empty()) p.bad = true;
  else if (p.ref_kf == kf) p.ref_kf = p.obs.begin()->first;
}

void Map::update_covisibility(int kf) {
  std::map<int, int> counts;
  for (int p : keyframes[kf].points) {
    if (p < 0 || points[p].bad) continue;
    for (const auto& o : points[p].obs)
      if (o.first != kf) ++counts[o.first];
  }
  KeyFrame& k = keyframes[kf];
  for (const auto& e : k.covis) keyframes[e.first].covis.erase(kf);
  k.covis.clear();
  int best = -1, best_w = 0;
  for (const auto& c : counts) {
    if (c.second > best_w) best = c.first, best_w = c.second;
    if (c.second >= kMinCovisWeight) {
      k.covis[c.first] = c.second;
      keyframes[c.first].covis[kf] = c.second;
    }
  }
  // Never leave a keyframe unconnected when it shares anything at all.
  if (k.covis.empty() && best >= 0) {
    k.covis[best] = best_w;
    keyframes[best].covis[kf] = best_w;
  }
}

void Map::update_point(int point, const std::vector<double>& scales) {
  MapPoint& p = points[point];
  if (p.bad || p.obs.empty()) return;
  std::vector<const uchar*> d;
  for (const auto& o : p.obs) d.push_back(keyframes[o.first].frame.descriptors.ptr<uchar>(o.second));
  if (d.size() > 2) {
    size_t best = 0;
    int best_median = 1 << 30;
    for (size_t i = 0; i < d.size(); ++i) {
      std::vector<int> dist;
      for (size_t j = 0; j < d.size(); ++j)
        if (j != i) dist.push_back(hamming(d[i], d[j]));
      std::nth_element(dist.begin(), dist.begin() + dist.size() / 2, dist.end());
      if (dist[dist.size() / 2] < best_median) best_median = dist[dist.size() / 2], best = i;
    }
    std::memcpy(p.descriptor.ptr<uchar>(), d[best], 32);
  }
  const KeyFrame& ref = keyframes[p.ref_kf];
  const int level = ref.frame.keypoints[p.obs.at(p.ref_kf)].octave;
  const double dist = (p.pos - ref.frame.T_wc.translation()).norm();
  p.max_dist = static_cast<float>(dist * scales[level]);
  p.min_dist = static_cast<float>(p.max_dist / scales.back());
}

std::vector<int> Map::best_covisible(int kf, size_t n) const {
  std::vector<std::pair<int, int>> v;
  for (const auto& e : keyframes[kf].covis)
    if (!keyframes[e.first].bad) v.push_back({e.second, e.first});
  std::sort(v.begin(), v.end(), [](auto a, auto b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  std::vector<int> out;
  for (size_t i = 0; i < v.size() && i < n; ++i) out.push_back(v[i].second);
  return out;
}

}  // namespace wisp::vision
