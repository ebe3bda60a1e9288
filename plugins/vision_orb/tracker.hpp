#pragma once
// The RGB-D tracker: per frame, predict with constant velocity, match the last frame's points
// by projection, optimise the pose, then match the local map (points of the keyframes that
// share points with this frame and their covisible neighbours) and optimise again. Falls back
// to PnP-RANSAC against the reference keyframe, relocalises against recent keyframes when
// lost, inserts keyframes when tracking weakens and runs local bundle adjustment in-line.
#include "wisp/log.hpp"
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <future>

#include "local_ba.hpp"
#include "map.hpp"
#include "matcher.hpp"
#include "orb_extractor.hpp"
#include "pnp.hpp"
#include "pose_optimizer.hpp"

namespace wisp::vision {

enum class TrackState { kNoMap, kOk, kWeak, kLost };
const char* to_string(TrackState s);

struct TrackerOptions {
  OrbOptions orb;
  DepthOptions depth;
  MatcherOptions matcher;
  PoseOptimizerOptions pose;
  PnpOptions pnp;
  LocalBaOptions ba;
  bool local_ba = true;
  /// The local BA on a thread of its own while tracking goes on (ORB-SLAM's local mapping):
  /// a keyframe's pose no longer waits for it, and the tracker takes the adjusted map at the
  /// first frame after the solve ended. Off: joined at each keyframe, deterministic.
  bool background_ba = false;
  int min_init_points = 100;   ///< keypoints with depth needed to start the map
  int ok_inliers = 50;         ///< tracking is ok at or above this many inliers
  int weak_inliers = 15;       ///< ... weak at or above this, lost below
  double min_inlier_ratio = 0.6;  ///< first-pass pose accepted at once with this share of
                                  ///< inliers among its matches (else the best attempt)
  int kf_max_frames = 30;      ///< a keyframe at least this often
  int kf_min_frames = 0;       ///< and never more often than this
  double kf_ref_ratio = 0.75;  ///< keyframe when inliers drop below this share of the
                               ///< reference keyframe's well-observed points
  double close_depth_m = 3.0;  ///< "close" points (reliable depth) for the keyframe rule
  int relocalise_keyframes = 5;///< recent keyframes tried when lost
  int reinit_after_lost = 5;   ///< lost this many frames in a row: start a new map segment
  /// A lost frame's constant-velocity guess is the mean motion of this many last tracked
  /// frames: one frame's motion carries its pose noise into every frame of a lost stretch.
  int lost_velocity_frames = 30;
                               ///< (0: never, only relocalise)
  double cull_found_ratio = 0.25;  ///< a new point found in fewer of the frames it was
                                   ///< predicted in is culled
  int cull_min_observations = 2;   ///< ... or seen by fewer keyframes, 2 keyframes after birth
  uint64_t seed = 1;
};

struct TrackTiming {
  double orb_ms = 0, track_ms = 0, mapping_ms = 0;
};

struct TrackResult {
  TrackState state = TrackState::kNoMap;
  Eigen::Isometry3d T_wc = Eigen::Isometry3d::Identity();
  PoseResult pose;
  bool keyframe = false;
  bool reinitialised = false;  ///< a new map segment starts at this frame: no motion measured
  int matches_last = 0, inliers = 0;
  TrackTiming timing;
};

class Tracker {
 public:
  /// `log`: debug lines of each frame's matching and bundle adjustment.
  explicit Tracker(const TrackerOptions& o, Logger log = Logger());
  /// Tracks one frame (grey 8-bit image, depth CV_32F metres already validated). When the
  /// tracker re-initialises at this frame, the new segment starts at `reinit_pose` if given
  /// (the caller's best knowledge, e.g. the fused estimate), else at the motion prediction.
  TrackResult track(double t, const cv::Mat& gray, const cv::Mat& depth_m, const CameraIntrinsics& k,
                    const Eigen::Isometry3d* reinit_pose = nullptr);
  /// Whether the next track() call may start a new segment (lost long enough).
  bool reinit_due() const {
    return state_ == TrackState::kLost && o_.reinit_after_lost > 0 && lost_frames_ >= o_.reinit_after_lost;
  }
  int segment() const { return segment_; }
  /// A frame whose input was unusable: lost, pose predicted by constant velocity.
  TrackResult skip(double t);
  /// The constant-velocity motion per frame (camera frame, last⁻¹ · current): the last
  /// frame's while tracking, the mean of the last tracked frames' once lost.
  const Eigen::Isometry3d& velocity() const { return velocity_; }
  /// The guess the next frame would get if it were lost (the mean motion of the last tracked
  /// frames); none while lost or before two tracked frames.
  std::optional<Eigen::Isometry3d> lost_guess() const;

  const Map& map() const { return map_; }
  const TrackerOptions& options() const { return o_; }
  const OrbExtractor& extractor() const { return orb_; }
  // Counters for metrics.
  int pnp_fallbacks = 0, relocalisations = 0, reinitialisations = 0, culled_points = 0, ba_runs = 0, ba_removed = 0;
  /// Background BA: keyframes whose solve the next keyframe had to wait for.
  int ba_waited = 0;

 private:
  /// A new map segment (or the first) begins at `f`: its first keyframe at `reinit_pose` (a
  /// re-initialisation), else at the last frame's pose.
  void start_segment(Frame& f, bool reinit, const Eigen::Isometry3d* reinit_pose, TrackResult& r);
  /// The pose of `f` from the last frame (PnP against the reference keyframe if that fails).
  bool track_from_last(Frame& f);
  /// Lost: the pose of `f` from the recent keyframe of this segment with most PnP inliers.
  bool relocalise(Frame& f);
  bool track_last_frame(Frame& f);
  int track_local_map(Frame& f, PoseResult& pose);
  bool need_keyframe(const Frame& f, int inliers) const;
  void insert_keyframe(Frame& f);
  void cull_points();
  // Background BA: writes a finished solve into the map (`wait`: waits for it first).
  void take_background_ba(bool wait);
  Eigen::Isometry3d predict() const;
  void become_lost();
  Eigen::Isometry3d mean_motion() const;

  TrackerOptions o_;
  OrbExtractor orb_;
  Logger log_;
  Map map_;
  Frame last_;
  bool has_last_ = false;
  TrackState state_ = TrackState::kNoMap;
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();  ///< last⁻¹ · current
  std::deque<Eigen::Isometry3d> recent_;  ///< poses of the last tracked frames, oldest first
  int ref_kf_ = -1;
  int frame_id_ = 0, last_kf_frame_ = 0;
  int lost_frames_ = 0, segment_ = 0;
  std::vector<int> recent_points_;
  std::future<LocalBaJob> background_ba_;  // at most one solve in flight
};

}  // namespace wisp::vision
