#include "tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace wisp::vision {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* to_string(TrackState s) {
  switch (s) {
    case TrackState::kNoMap: return "no_map";
    case TrackState::kOk: return "ok";
    case TrackState::kWeak: return "weak";
    case TrackState::kLost: return "lost";
  }
  return "?";
}

Tracker::Tracker(const TrackerOptions& o, Logger log) : o_(o), orb_(o.orb), log_(std::move(log)) {}

Eigen::Isometry3d Tracker::predict() const { return orthonormalised(last_.T_wc * velocity_); }

// Tracked -> lost: the guess from here on is the mean motion of the last tracked frames, its
// translation and rotation angle divided by their count (first order, as for a short window).
void Tracker::become_lost() {
  if (state_ == TrackState::kLost || recent_.size() < 2) return;
  velocity_ = mean_motion();
}

std::optional<Eigen::Isometry3d> Tracker::lost_guess() const {
  if (state_ == TrackState::kLost || state_ == TrackState::kNoMap || recent_.size() < 2)
    return std::nullopt;
  return mean_motion();
}

Eigen::Isometry3d Tracker::mean_motion() const {
  const Eigen::Isometry3d span = recent_.front().inverse() * recent_.back();
  const double n = static_cast<double>(recent_.size() - 1);
  const Eigen::AngleAxisd aa(span.rotation());
  Eigen::Isometry3d v = Eigen::Isometry3d::Identity();
  v.linear() = Eigen::AngleAxisd(aa.angle() / n, aa.axis()).toRotationMatrix();
  v.translation() = span.translation() / n;
  return v;
}

TrackResult Tracker::skip(double t) {
  TrackResult r;
  ++frame_id_;
  if (!has_last_) return r;
  if (state_ != TrackState::kNoMap) become_lost();
  r.state = state_ = state_ == TrackState::kNoMap ? TrackState::kNoMap : TrackState::kLost;
  if (state_ == TrackState::kLost) ++lost_frames_;
  last_.t = t;
  last_.T_wc = predict();
  last_.clear_matches();  // its matches no longer describe where it is
  r.T_wc = last_.T_wc;
  return r;
}

TrackResult Tracker::track(double t, const cv::Mat& gray, const cv::Mat& depth_m,
                           const CameraIntrinsics& k, const Eigen::Isometry3d* reinit_pose) {
  TrackResult r;
  auto t0 = std::chrono::steady_clock::now();
  Frame f;
  f.k = k;
  f.build(t, gray, depth_m, orb_, o_.depth);
  r.timing.orb_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  take_background_ba(false);  // this frame tracks against the adjusted map when it is there
  ++frame_id_;

  int with_depth = 0;
  for (float d : f.depth) with_depth += d > 0;
  const bool reinit = reinit_due() && with_depth >= o_.min_init_points;
  if (state_ == TrackState::kNoMap || reinit) {
    if (with_depth < o_.min_init_points) {
      r.state = TrackState::kNoMap;
      r.timing.track_ms = ms_since(t0);
      return r;
    }
    start_segment(f, reinit, reinit_pose, r);
    r.timing.track_ms = ms_since(t0);
    return r;
  }
  const bool have_pose = state_ != TrackState::kLost ? track_from_last(f) : relocalise(f);
  r.matches_last = static_cast<int>(std::count(f.matched.begin(), f.matched.end(), 1));

  int inliers = 0;
  if (have_pose) inliers = track_local_map(f, r.pose);
  if (!have_pose || inliers < o_.weak_inliers) {
    become_lost();
    state_ = TrackState::kLost;
    f.T_wc = have_pose ? f.T_wc : predict();
    f.clear_matches();
    r.pose = PoseResult{};
    ++lost_frames_;
  } else {
    state_ = inliers >= o_.ok_inliers ? TrackState::kOk : TrackState::kWeak;
    lost_frames_ = 0;
  }
  r.inliers = inliers;
  r.timing.track_ms = ms_since(t0);

  if (state_ != TrackState::kLost) {
    t0 = std::chrono::steady_clock::now();
    if (need_keyframe(f, inliers)) {
      insert_keyframe(f);
      r.keyframe = true;
    }
    r.timing.mapping_ms = ms_since(t0);
    velocity_ = orthonormalised(last_.T_wc.inverse() * f.T_wc);
    recent_.push_back(f.T_wc);
    while (static_cast<int>(recent_.size()) > std::max(2, o_.lost_velocity_frames + 1)) recent_.pop_front();
  }
  r.state = state_;
  r.T_wc = f.T_wc;
  last_ = std::move(f);
  has_last_ = true;
  return r;
}

void Tracker::start_segment(Frame& f, bool reinit, const Eigen::Isometry3d* reinit_pose,
                            TrackResult& r) {
  // The old segments stay in the map (relocalisation only within the current; loops close
  // across).
  if (reinit) {
    ++segment_;
    ++reinitialisations;
    r.reinitialised = true;
    f.T_wc = reinit_pose ? *reinit_pose : predict();
  } else {
    f.T_wc = has_last_ ? last_.T_wc : Eigen::Isometry3d::Identity();
  }
  velocity_ = Eigen::Isometry3d::Identity();
  recent_.clear();
  insert_keyframe(f);
  lost_frames_ = 0;
  state_ = TrackState::kOk;
  r.state = state_;
  r.keyframe = true;
  r.T_wc = f.T_wc;
  r.pose.min_eigenvalue = 0;
  last_ = f;
  has_last_ = true;
}

bool Tracker::track_from_last(Frame& f) {
  f.T_wc = predict();
  if (track_last_frame(f)) return true;
  if (ref_kf_ < 0) return false;
  ++pnp_fallbacks;
  return pnp_against_keyframe(f, map_.keyframes[ref_kf_], map_, orb_.scales(), o_.matcher, o_.pnp,
                              o_.pose, o_.seed, nullptr) > 0;
}

bool Tracker::relocalise(Frame& f) {
  int best = 0;
  Frame best_f;
  const int n = static_cast<int>(map_.keyframes.size());
  for (int i = n - 1; i >= 0 && i >= n - o_.relocalise_keyframes; --i) {
    if (map_.keyframes[i].segment != segment_) break;
    Frame g = f;
    const int inl = pnp_against_keyframe(g, map_.keyframes[i], map_, orb_.scales(), o_.matcher,
                                         o_.pnp, o_.pose, o_.seed, nullptr);
    if (inl > best) best = inl, best_f = std::move(g), ref_kf_ = i;
  }
  if (best == 0) return false;
  f = std::move(best_f);
  ++relocalisations;
  return true;
}

bool Tracker::track_last_frame(Frame& f) {
  const std::vector<double>& scales = orb_.scales();
  // The last frame's map points plus temporary points from its depth (visual odometry points,
  // as ORB-SLAM's RGB-D mode does): they keep tracking alive where the map is thin.
  // Where the last frame has depth, its temporary point (consistent with its pose: a first
  // pass of frame-to-frame odometry, which does not mix map points that disagree with the last
  // pose after a jerk); map points where it has none. The local map refines afterwards.
  std::vector<Candidate> c;
  for (size_t i = 0; i < last_.size(); ++i) {
    const int level = last_.keypoints[i].octave;
    const uchar* d = last_.descriptors.ptr<uchar>(static_cast<int>(i));
    if (last_.depth[i] > 0 && last_.depth[i] < o_.close_depth_m) {
      c.push_back({last_.T_wc * last_.unproject(static_cast<int>(i)), d, -1, level, 0, 0, last_.keypoints[i].angle});
    } else if (last_.matched[i] && !last_.outlier[i] && last_.point[i] >= 0 &&
               !map_.points[last_.point[i]].bad) {
      c.push_back({map_.points[last_.point[i]].pos, d, last_.point[i], level, 0, 0, last_.keypoints[i].angle});
    }
  }
  // A pose is accepted when enough matches and a large enough share of them agree (a count
  // alone accepts a wrong pose after a jerk: 30 of 200 matches can fit a wrong pose). When no
  // attempt reaches the share, the attempt with the best share that has enough inliers is kept.
  const Eigen::Isometry3d predicted = f.T_wc;
  const double min_ratio = o_.min_inlier_ratio;
  Frame best;
  double best_ratio = -1;
  for (int attempt = 0; attempt < 2; ++attempt) {
    f.clear_matches();
    f.T_wc = attempt == 0 ? predicted : last_.T_wc;
    const int n = search_by_projection(f, c, scales, o_.matcher, attempt == 0 ? 1.0 : 2.0);
    if (n < 20) continue;
    const PoseResult pr = optimise_pose(f, scales, o_.pose);
    const double ratio = double(pr.inliers) / n;
    log_.logf(LogLevel::kDebug, "  last[%d]: n=%d inliers=%d", attempt, n, pr.inliers);
    if (pr.inliers < 30) continue;
    if (ratio >= min_ratio) return true;
    if (ratio > best_ratio) best_ratio = ratio, best = f;
  }
  if (best_ratio >= 0) {
    f = std::move(best);
    return true;
  }
  f.clear_matches();
  return false;
}

int Tracker::track_local_map(Frame& f, PoseResult& pose) {
  const std::vector<double>& scales = orb_.scales();
  // Drop the outliers of the first optimisation; keep the inlier temporary points.
  for (size_t i = 0; i < f.size(); ++i)
    if (f.matched[i] && f.outlier[i]) f.matched[i] = 0, f.point[i] = -1, f.outlier[i] = 0;
  // Local keyframes: those that see this frame's map points, then their best neighbours.
  std::map<int, int> counts;
  for (size_t i = 0; i < f.size(); ++i) {
    const int p = f.point[i];
    if (!f.matched[i] || p < 0 || map_.points[p].bad) continue;
    map_.points[p].last_matched = frame_id_;
    for (const auto& ob : map_.points[p].obs) ++counts[ob.first];
  }
  std::vector<int> local;
  int best = -1, best_n = 0;
  for (const auto& [kf, n] : counts) {
    local.push_back(kf);
    if (n > best_n) best = kf, best_n = n;
  }
  if (best < 0 && ref_kf_ >= 0) local.push_back(ref_kf_);
  if (best >= 0) ref_kf_ = best;
  const size_t direct = local.size();
  for (size_t j = 0; j < direct && local.size() < 80; ++j)
    for (int nb : map_.best_covisible(local[j], 10))
      if (std::find(local.begin(), local.end(), nb) == local.end()) local.push_back(nb);
  // Their points, each once, that are not matched yet.
  const Eigen::Isometry3d T_cw = f.T_wc.inverse();
  std::vector<Candidate> c;
  for (int kf : local) {
    for (int p : map_.keyframes[kf].points) {
      if (p < 0) continue;
      MapPoint& mp = map_.points[p];
      if (mp.bad || mp.last_local == frame_id_ || mp.last_matched == frame_id_) continue;
      mp.last_local = frame_id_;
      const Eigen::Vector3d pc = T_cw * mp.pos;
      if (pc.z() <= 0.05) continue;
      const double u = f.k.fx * pc.x() / pc.z() + f.k.cx, v = f.k.fy * pc.y() / pc.z() + f.k.cy;
      if (u < 0 || v < 0 || u >= f.width || v >= f.height) continue;
      ++mp.visible;
      c.push_back({mp.pos, mp.descriptor.ptr<uchar>(), p, -1, mp.min_dist, mp.max_dist});
    }
  }
  MatcherOptions local_opts = o_.matcher;
  local_opts.window_px = o_.matcher.window_px * 0.3;  // the pose is good now: a tight window
  local_opts.ratio = 0.8;
  const int nl = search_by_projection(f, c, scales, local_opts, 1.0);
  pose = optimise_pose(f, scales, o_.pose);
  log_.logf(LogLevel::kDebug, "  local: cands=%zu new=%d inliers=%d", c.size(), nl, pose.inliers);
  int inliers = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (!f.matched[i]) continue;
    if (f.outlier[i]) {
      f.matched[i] = 0, f.point[i] = -1, f.outlier[i] = 0;
      continue;
    }
    // Temporary points count too: they are real depth measurements of the last frame.
    ++inliers;
    if (f.point[i] >= 0) ++map_.points[f.point[i]].found;
  }
  return inliers;
}

bool Tracker::need_keyframe(const Frame& f, int inliers) const {
  const int since = frame_id_ - last_kf_frame_;
  if (since < o_.kf_min_frames) return false;
  if (since >= o_.kf_max_frames) return true;
  if (ref_kf_ < 0) return true;
  const KeyFrame& ref = map_.keyframes[ref_kf_];
  const size_t min_obs = map_.keyframes.size() <= 2 ? 2 : 3;
  int ref_points = 0;
  for (int p : ref.points) ref_points += p >= 0 && !map_.points[p].bad && map_.points[p].obs.size() >= min_obs;
  int tracked_close = 0, untracked_close = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    if (!(f.depth[i] > 0 && f.depth[i] < o_.close_depth_m)) continue;
    if (f.matched[i] && f.point[i] >= 0) ++tracked_close;
    else ++untracked_close;
  }
  const bool close = tracked_close < 100 && untracked_close > 70;
  const double ratio = map_.keyframes.size() < 2 ? 0.4 : o_.kf_ref_ratio;
  return (inliers < ratio * ref_points || close) && inliers > o_.weak_inliers;
}

void Tracker::take_background_ba(bool wait) {
  if (!background_ba_.valid()) return;
  if (!wait && background_ba_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  if (wait && background_ba_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) ++ba_waited;
  const LocalBaJob job = background_ba_.get();
  const LocalBaResult b = apply(map_, job, orb_.scales());
  ++ba_runs;
  ba_removed += b.removed;
  map_.update_covisibility(job.kf);
}

void Tracker::insert_keyframe(Frame& f) {
  take_background_ba(true);  // one solve in flight at a time, applied in keyframe order
  const std::vector<double>& scales = orb_.scales();
  const int kf = map_.add_keyframe(f);
  KeyFrame& k = map_.keyframes[kf];
  k.segment = segment_;
  // New points from every keypoint with depth that is not already a map point.
  for (size_t i = 0; i < f.size(); ++i) {
    if (k.points[i] >= 0 || !(f.depth[i] > 0)) continue;
    const int p = map_.add_point(f.T_wc * f.unproject(static_cast<int>(i)), kf, static_cast<int>(i));
    recent_points_.push_back(p);
  }
  for (int p : k.points)
    if (p >= 0) map_.update_point(p, scales);
  map_.update_covisibility(kf);
  cull_points();
  if (o_.local_ba && kf > 0 && o_.background_ba) {
    // The frame goes on from the keyframe as it is; the map takes the solve when it is done.
    background_ba_ = std::async(std::launch::async, [job = prepare_local_ba(map_, kf, scales, o_.ba)]() mutable {
      solve(job);
      return std::move(job);
    });
  } else if (o_.local_ba && kf > 0) {
    const Eigen::Isometry3d before = map_.keyframes[kf].frame.T_wc;
    const LocalBaResult b = local_bundle_adjustment(map_, kf, scales, o_.ba);
    if (log_.enabled(LogLevel::kDebug)) {
      const Eigen::AngleAxisd d(before.linear().transpose() * map_.keyframes[kf].frame.T_wc.linear());
      log_.logf(LogLevel::kDebug, "  ba: kf=%d free=%d fixed=%d points=%d obs=%d removed=%d moved %.3f deg axis [%.2f %.2f %.2f] %.4f m", kf, b.keyframes,
                   b.fixed, b.points, b.observations, b.removed, d.angle() * 57.2958, d.axis().x(), d.axis().y(), d.axis().z(),
                   (before.translation() - map_.keyframes[kf].frame.T_wc.translation()).norm());
    }
    ++ba_runs;
    ba_removed += b.removed;
    map_.update_covisibility(kf);
  }
  // The frame continues from the adjusted keyframe and points.
  f.T_wc = map_.keyframes[kf].frame.T_wc;
  for (size_t i = 0; i < f.size(); ++i) {
    const int p = map_.keyframes[kf].points[i];
    if (p >= 0 && !map_.points[p].bad) {
      f.point[i] = p, f.matched[i] = 1, f.outlier[i] = 0, f.xw[i] = map_.points[p].pos;
    } else if (f.point[i] >= 0) {
      f.point[i] = -1, f.matched[i] = 0;
    }
  }
  ref_kf_ = kf;
  last_kf_frame_ = frame_id_;
}

void Tracker::cull_points() {
  const int newest = static_cast<int>(map_.keyframes.size()) - 1;
  std::vector<int> keep;
  for (int p : recent_points_) {
    MapPoint& mp = map_.points[p];
    if (mp.bad) continue;
    const int age = newest - mp.first_kf;
    const bool rarely_found = mp.visible > 0 && double(mp.found) / mp.visible < o_.cull_found_ratio;
    const bool few_obs = age >= 2 && static_cast<int>(mp.obs.size()) < o_.cull_min_observations;
    if (rarely_found || few_obs) {
      while (!mp.obs.empty()) map_.erase_observation(p, mp.obs.begin()->first);
      mp.bad = true;
      ++culled_points;
    } else if (age < 3) {
      keep.push_back(p);
    }
  }
  recent_points_ = std::move(keep);
}

}  // namespace wisp::vision
