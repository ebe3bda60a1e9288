#include "loop_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <opencv2/calib3d.hpp>

#include "matcher.hpp"
#include "wisp/splitmix.hpp"

namespace wisp::vision {
namespace {

uint64_t next_random(uint64_t& s) { return splitmix64(s++); }

constexpr int kMinRansacInliers = 10;  // a RANSAC pose with fewer is not worth refining

// The squared reprojection error (px²) of x, a point in the query camera's frame, at query
// keypoint kp, and the threshold² it is held to at kp's level; none behind the camera.
struct Reprojection {
  double error2, threshold2;
};
std::optional<Reprojection> reprojection(const Frame& q, const cv::KeyPoint& kp,
                                         const Eigen::Vector3d& x, double threshold_px,
                                         const std::vector<double>& scales) {
  if (x.z() <= 1e-6) return std::nullopt;
  const double du = q.k.fx * x.x() / x.z() + q.k.cx - kp.pt.x;
  const double dv = q.k.fy * x.y() / x.z() + q.k.cy - kp.pt.y;
  const double th = threshold_px * scales[kp.octave];
  return Reprojection{du * du + dv * dv, th * th};
}

// verify's step 1: the query's keypoint of each of the match's keypoints (with depth, on a
// level the options scale) by descriptor within shared vocabulary nodes, the best passing the
// distance and ratio tests; with check_orientation, only pairs of the dominant rotations.
std::vector<std::pair<int, int>> node_matches(const Frame& q, const Frame& m,
                                              const FeatureVector& qfv, const FeatureVector& mfv,
                                              const LoopDetectorOptions& o) {
  const int levels = static_cast<int>(o.level_scales.size());
  std::vector<int> owner(m.size(), -1), owner_dist(m.size(), 257);
  auto qi = qfv.begin();
  auto mi = mfv.begin();
  while (qi != qfv.end() && mi != mfv.end()) {
    if (qi->first < mi->first) { ++qi; continue; }
    if (mi->first < qi->first) { ++mi; continue; }
    for (int i : qi->second) {
      if (q.keypoints[i].octave >= levels) continue;
      const uchar* d = q.descriptors.ptr<uchar>(i);
      int best = 257, second = 257, bj = -1;
      for (int j : mi->second) {
        const int h = hamming(d, m.descriptors.ptr<uchar>(j));
        if (h < best) second = best, best = h, bj = j;
        else if (h < second) second = h;
      }
      if (bj < 0 || best > o.max_distance || best >= o.ratio * second) continue;
      if (!(m.depth[bj] > 0) || m.keypoints[bj].octave >= levels) continue;
      if (best < owner_dist[bj]) owner[bj] = i, owner_dist[bj] = best;
    }
    ++qi, ++mi;
  }
  std::vector<std::pair<int, int>> pairs;  // (query keypoint, match keypoint)
  std::vector<int> rot_bin;
  for (size_t j = 0; j < m.size(); ++j) {
    if (owner[j] < 0) continue;
    pairs.emplace_back(owner[j], static_cast<int>(j));
    float rot = m.keypoints[j].angle - q.keypoints[owner[j]].angle;
    if (rot < 0) rot += 360.f;
    rot_bin.push_back(std::min(29, static_cast<int>(rot / 12.f)));
  }
  if (o.check_orientation && !pairs.empty()) {
    int hist[30] = {0};
    for (int b : rot_bin) ++hist[b];
    int top[3] = {-1, -1, -1};
    for (int b = 0; b < 30; ++b) {
      if (top[0] < 0 || hist[b] > hist[top[0]]) top[2] = top[1], top[1] = top[0], top[0] = b;
      else if (top[1] < 0 || hist[b] > hist[top[1]]) top[2] = top[1], top[1] = b;
      else if (top[2] < 0 || hist[b] > hist[top[2]]) top[2] = b;
    }
    std::vector<std::pair<int, int>> keep;
    for (size_t n = 0; n < pairs.size(); ++n) {
      const int b = rot_bin[n];
      const bool ok = b == top[0] || ((b == top[1] || b == top[2]) && hist[b] >= 0.1 * hist[top[0]]);
      if (ok) keep.push_back(pairs[n]);
    }
    pairs.swap(keep);
  }
  return pairs;
}

// verify's step 2: PnP-RANSAC of the match's points P (its camera frame) against the query's
// pixels of `pairs`; the best pose into best_R, best_t, its inlier count returned.
int pnp_ransac(const Frame& q, const std::vector<std::pair<int, int>>& pairs,
               const std::vector<Eigen::Vector3d>& P, const LoopDetectorOptions& o, uint64_t& rng,
               Eigen::Matrix3d& best_R, Eigen::Vector3d& best_t) {
  const std::vector<double>& scales = o.level_scales;
  const int n = static_cast<int>(pairs.size());
  const cv::Matx33d K(q.k.fx, 0, q.k.cx, 0, q.k.fy, q.k.cy, 0, 0, 1);
  int best_inliers = 0;
  int needed = o.iterations;
  for (int it = 0; it < std::min(needed, o.iterations); ++it) {
    int s[4];
    for (int a = 0; a < 4; ++a) {
      bool fresh;
      do {
        s[a] = static_cast<int>(next_random(rng) % static_cast<uint64_t>(n));
        fresh = true;
        for (int b = 0; b < a; ++b) fresh = fresh && s[b] != s[a];
      } while (!fresh);
    }
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    for (int a : s) {
      obj.emplace_back(P[a].x(), P[a].y(), P[a].z());
      img.emplace_back(q.keypoints[pairs[a].first].pt.x, q.keypoints[pairs[a].first].pt.y);
    }
    cv::Mat rvec, tvec;
    bool ok = false;
    try {
      ok = cv::solvePnP(obj, img, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_AP3P);
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) continue;
    cv::Matx33d Rcv;
    cv::Rodrigues(rvec, Rcv);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = Rcv(r, c);
    const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
    if (!R.allFinite() || !t.allFinite()) continue;
    int inl = 0;
    for (int c = 0; c < n; ++c) {
      const Eigen::Vector3d x = R * P[c] + t;
      if (const auto e = reprojection(q, q.keypoints[pairs[c].first], x, o.threshold_px, scales))
        inl += e->error2 <= e->threshold2;
    }
    if (inl > best_inliers) {
      best_inliers = inl, best_R = R, best_t = t;
      const double w = double(inl) / n;
      const double p4 = std::pow(w, 4);
      needed = p4 >= 1.0 ? it + 1
                         : static_cast<int>(std::ceil(std::log(1 - 0.999) / std::log(1 - p4)));
    }
  }
  return best_inliers;
}

}  // namespace

LoopDetector::LoopDetector(const Vocabulary& vocabulary, const LoopDetectorOptions& options,
                           uint64_t seed)
    : voc_(vocabulary), o_(options), seed_(seed), inverted_(vocabulary.size()) {
  if (o_.level_scales.empty()) o_.level_scales = LoopDetectorOptions{}.level_scales;
}

void LoopDetector::add(const KeyFrame& kf) {
  if (kf.id < 0) return;
  if (static_cast<size_t>(kf.id) >= db_.size()) db_.resize(kf.id + 1);
  Entry& e = db_[kf.id];
  if (e.present) {
    for (const auto& [w, x] : e.bow) {
      auto& list = inverted_[w];
      list.erase(std::remove_if(list.begin(), list.end(),
                                [&](const std::pair<int, float>& p) { return p.first == kf.id; }),
                 list.end());
    }
    --count_;
  }
  e.present = true;
  e.t = kf.frame.t;
  voc_.transform(kf.frame.descriptors, e.bow, &e.fv, o_.node_levels_up);
  for (const auto& [w, x] : e.bow) inverted_[w].emplace_back(kf.id, static_cast<float>(x));
  ++count_;
}

double LoopDetector::score(int a, int b) const {
  if (a < 0 || b < 0 || a >= static_cast<int>(db_.size()) || b >= static_cast<int>(db_.size()) ||
      !db_[a].present || !db_[b].present)
    return 0;
  return Vocabulary::score(db_[a].bow, db_[b].bow);
}

std::vector<LoopResult> LoopDetector::detect(const KeyFrame& query, const Map& map) {
  const auto start = std::chrono::steady_clock::now();
  stats_ = {};
  std::vector<LoopResult> out;
  auto finish = [&]() {
    stats_.verified = static_cast<int>(out.size());
    stats_.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  // The query's words: from the database when it is there, else computed now.
  BowVector qbow_local;
  FeatureVector qfv_local;
  const bool in_db = query.id >= 0 && query.id < static_cast<int>(db_.size()) && db_[query.id].present;
  if (!in_db) voc_.transform(query.frame.descriptors, qbow_local, &qfv_local, o_.node_levels_up);
  const BowVector& qbow = in_db ? db_[query.id].bow : qbow_local;
  const FeatureVector& qfv = in_db ? db_[query.id].fv : qfv_local;
  if (qbow.empty()) {
    consistent_.clear();
    return finish();
  }
  const double min_s = std::max(o_.min_score, o_.min_score_ratio * reference_score(query, qbow));
  std::vector<double> scores;
  const std::vector<int> scored = scored_candidates(query, qbow, map, min_s, scores);
  const std::vector<int> to_verify =
      candidates_to_verify(strong_groups(scored, scores, map), scored, scores);
  stats_.candidates = static_cast<int>(to_verify.size());
  for (int id : to_verify) {
    LoopResult r;
    r.query_kf = query.id;
    r.match_kf = id;
    r.score = scores[id];
    if (verify(query, qfv, map.keyframes[id], db_[id].fv, r)) out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const LoopResult& a, const LoopResult& b) {
    return a.inliers != b.inliers ? a.inliers > b.inliers : a.score > b.score;
  });
  return finish();
}

double LoopDetector::reference_score(const KeyFrame& query, const BowVector& qbow) const {
  int ref = -1, ref_w = -1;
  for (const auto& [id, w] : query.covis)
    if (w > ref_w && id != query.id && id < static_cast<int>(db_.size()) && db_[id].present)
      ref = id, ref_w = w;
  if (ref < 0)
    for (int id = std::min<int>(query.id, static_cast<int>(db_.size())) - 1; id >= 0; --id)
      if (db_[id].present) {
        ref = id;
        break;
      }
  return ref >= 0 ? Vocabulary::score(qbow, db_[ref].bow) : 0.0;
}

std::vector<int> LoopDetector::scored_candidates(const KeyFrame& query, const BowVector& qbow,
                                                 const Map& map, double min_score,
                                                 std::vector<double>& scores) const {
  auto usable = [&](int id) {
    return id >= 0 && id < static_cast<int>(map.keyframes.size()) && map.keyframes[id].id == id &&
           !map.keyframes[id].bad && id < static_cast<int>(db_.size()) && db_[id].present;
  };
  auto excluded = [&](int id) {
    return id == query.id || std::abs(id - query.id) < o_.min_gap_keyframes ||
           std::abs(db_[id].t - query.frame.t) < o_.min_gap_s || query.covis.count(id) ||
           !usable(id);
  };
  std::vector<int> common(db_.size(), 0);  // words shared; -1: excluded
  std::vector<int> touched;
  for (const auto& [w, x] : qbow)
    for (const auto& [id, weight] : inverted_[w]) {
      if (common[id] < 0) continue;
      if (common[id] == 0) {
        if (excluded(id)) {
          common[id] = -1;
          continue;
        }
        touched.push_back(id);
      }
      ++common[id];
    }
  int max_common = 0;
  for (int id : touched) max_common = std::max(max_common, common[id]);
  const int min_common = static_cast<int>(std::ceil(o_.min_common_words_ratio * max_common));
  scores.assign(db_.size(), -1.0);
  std::vector<int> scored;
  for (int id : touched) {
    if (common[id] < min_common) continue;
    const double s = Vocabulary::score(qbow, db_[id].bow);
    if (s < min_score) continue;
    scores[id] = s;
    scored.push_back(id);
  }
  std::sort(scored.begin(), scored.end());  // id order: ties below resolve the same way every run
  return scored;
}

std::vector<LoopDetector::CandidateGroup> LoopDetector::strong_groups(
    const std::vector<int>& scored, const std::vector<double>& scores, const Map& map) const {
  std::vector<CandidateGroup> groups;
  double best_acc = 0;
  for (int id : scored) {
    CandidateGroup g;
    g.best = id, g.best_score = scores[id], g.acc = scores[id];
    g.members.insert(id);
    for (int nb : map.best_covisible(id, static_cast<size_t>(std::max(0, o_.group_neighbours)))) {
      g.members.insert(nb);
      if (nb < 0 || nb >= static_cast<int>(scores.size()) || scores[nb] < 0) continue;
      g.acc += scores[nb];
      if (scores[nb] > g.best_score) g.best = nb, g.best_score = scores[nb];
    }
    best_acc = std::max(best_acc, g.acc);
    groups.push_back(std::move(g));
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const CandidateGroup& a, const CandidateGroup& b) { return a.acc > b.acc; });
  std::vector<CandidateGroup> kept;
  std::set<int> reps;
  for (CandidateGroup& g : groups)
    if (g.acc >= o_.group_ratio * best_acc && reps.insert(g.best).second) kept.push_back(std::move(g));
  return kept;
}

std::vector<int> LoopDetector::candidates_to_verify(const std::vector<CandidateGroup>& groups,
                                                    const std::vector<int>& scored,
                                                    const std::vector<double>& scores) {
  // Consistency over consecutive queries (ORB-SLAM's covisibility consistency).
  std::vector<const CandidateGroup*> verify_list;
  if (o_.covisibility_consistency > 0) {
    std::vector<std::pair<std::set<int>, int>> now;
    for (const CandidateGroup& g : groups) {
      int run = 0;
      for (const auto& group : consistent_) {
        // Not a structured binding: C++17 lambdas cannot capture one (clang refuses).
        const std::set<int>& members = group.first;
        const bool shares = std::any_of(g.members.begin(), g.members.end(),
                                        [&](int m) { return members.count(m) > 0; });
        if (shares) run = std::max(run, group.second);
      }
      now.emplace_back(g.members, run + 1);
      if (run + 1 >= o_.covisibility_consistency) verify_list.push_back(&g);
    }
    consistent_.swap(now);
  } else {
    for (const CandidateGroup& g : groups) verify_list.push_back(&g);
  }
  if (static_cast<int>(verify_list.size()) > o_.max_candidates) verify_list.resize(std::max(0, o_.max_candidates));
  std::vector<int> to_verify;
  for (const CandidateGroup* g : verify_list) to_verify.push_back(g->best);
  // The best-scoring keyframes themselves, whatever their group's score: a keyframe with few
  // covisible neighbours (the first of a run or of a new map segment) loses the group vote to
  // dense clusters of look-alike keyframes, and would never be verified.
  std::vector<int> by_score = scored;
  std::stable_sort(by_score.begin(), by_score.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  const int top = std::min(o_.best_candidates, static_cast<int>(by_score.size()));
  for (int k = 0; k < top; ++k)
    if (std::find(to_verify.begin(), to_verify.end(), by_score[k]) == to_verify.end()) to_verify.push_back(by_score[k]);
  return to_verify;
}

bool LoopDetector::verify(const KeyFrame& query, const FeatureVector& qfv, const KeyFrame& match,
                          const FeatureVector& mfv, LoopResult& out) const {
  const Frame& q = query.frame;
  const Frame& m = match.frame;
  const std::vector<double>& scales = o_.level_scales;
  const int levels = static_cast<int>(scales.size());
  if (q.descriptors.empty() || m.descriptors.empty() || m.depth.size() != m.size()) return false;

  // 1. Descriptor matches within shared vocabulary nodes; per candidate keypoint the best.
  const std::vector<std::pair<int, int>> pairs = node_matches(q, m, qfv, mfv, o_);
  const int n = static_cast<int>(pairs.size());
  if (n < std::max(4, o_.min_matches)) return false;

  // 2. PnP-RANSAC: the candidate's points (its camera frame) against the query's pixels.
  std::vector<Eigen::Vector3d> P(n);
  for (int c = 0; c < n; ++c) P[c] = m.unproject(pairs[c].second);
  uint64_t rng = splitmix64(seed_ ^ splitmix64(static_cast<uint64_t>(query.id) * 0x100000001b3ull +
                                               static_cast<uint64_t>(match.id)));
  Eigen::Matrix3d best_R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d best_t = Eigen::Vector3d::Zero();
  const int best_inliers = pnp_ransac(q, pairs, P, o_, rng, best_R, best_t);
  if (best_inliers < kMinRansacInliers) return false;

  // 3. Refinement with the query's depth; the match camera frame plays the world.
  Frame f = q;
  f.clear_matches();
  Eigen::Isometry3d T_qm = Eigen::Isometry3d::Identity();
  T_qm.linear() = best_R;
  T_qm.translation() = best_t;
  f.T_wc = T_qm.inverse();
  std::vector<char> used(m.size(), 0);
  for (int c = 0; c < n; ++c) {
    const Eigen::Vector3d x = best_R * P[c] + best_t;
    const auto e = reprojection(q, q.keypoints[pairs[c].first], x, o_.threshold_px, scales);
    if (!e || e->error2 > e->threshold2) continue;
    const int i = pairs[c].first, j = pairs[c].second;
    f.matched[i] = 1, f.xw[i] = P[c], f.point[i] = j;
    used[j] = 1;
  }
  PoseResult r = optimise_pose(f, scales, o_.optimiser);
  if (!r.ok) return false;

  // 4. Guided search: every candidate point with depth, projected at the refined pose.
  if (o_.search_window_px > 0) {
    for (size_t i = 0; i < f.size(); ++i)
      if (f.matched[i] && f.outlier[i]) {
        if (f.point[i] >= 0) used[f.point[i]] = 0;
        f.matched[i] = 0, f.point[i] = -1, f.outlier[i] = 0;
      }
    std::vector<Candidate> cands;
    for (size_t j = 0; j < m.size(); ++j) {
      if (used[j] || !(m.depth[j] > 0) || m.keypoints[j].octave >= levels) continue;
      Candidate c;
      c.xw = m.unproject(static_cast<int>(j));
      c.descriptor = m.descriptors.ptr<uchar>(static_cast<int>(j));
      c.point = static_cast<int>(j);
      c.level = m.keypoints[j].octave;
      c.angle = m.keypoints[j].angle;
      cands.push_back(c);
    }
    MatcherOptions mo;
    mo.max_distance = o_.max_distance;
    mo.ratio = 0.9;
    mo.window_px = o_.search_window_px;
    mo.check_orientation = false;
    if (search_by_projection(f, cands, scales, mo, 1.0) > 0) {
      const PoseResult r2 = optimise_pose(f, scales, o_.optimiser);
      if (r2.ok) r = r2;
    }
  }
  if (r.inliers < o_.min_inliers || !(r.min_eigenvalue > 0)) return false;
  out.inliers = r.inliers;
  out.T_match_query = f.T_wc;
  out.covariance = r.covariance;
  return true;
}

}  // namespace wisp::vision
