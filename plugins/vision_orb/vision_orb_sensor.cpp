// vision_orb: ORB RGB-D visual SLAM front end. Tracks every `RgbdFrame` against a local map of
// keyframes and emits the camera's motion as `RelativePose` measurements (frame to frame, or
// keyframe to keyframe, with the covariance of the pose optimisation), a `HealthReport` per
// frame (smallest eigenvalue of JᵀJ of the pose optimisation: 0 when lost) and the tracking
// state counts in metrics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <optional>
#include <tuple>
#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "depth_icp.hpp"
#include "guess_error.hpp"
#include "lost_stretch_score.hpp"
#include "loop_detector.hpp"
#include "self_test.hpp"
#include "tracker.hpp"
#include "wifi_fingerprint.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/sensor.hpp"

namespace wisp::vision {
namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double p90_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, v.size() * 9 / 10)];
}

Pose3 to_pose3(const Eigen::Isometry3d& T) { return Pose3::from_isometry(T); }

// The element of a time-sorted container nearest to t (the earlier on a tie), nullptr when
// none is within max_dt.
template <typename C, typename TimeOf>
const typename C::value_type* nearest_in_time(const C& c, double t, double max_dt, TimeOf time_of) {
  auto it = std::lower_bound(c.begin(), c.end(), t,
                             [&](const auto& e, double x) { return time_of(e) < x; });
  const typename C::value_type* best = nullptr;
  if (it != c.end()) best = &*it;
  if (it != c.begin() && (!best || t - time_of(*std::prev(it)) <= time_of(*best) - t)) best = &*std::prev(it);
  return best && std::abs(time_of(*best) - t) <= max_dt ? best : nullptr;
}

}  // namespace

class VisionOrbSensor : public Sensor {
 public:
  static Schema schema() {
    Schema s;
    s.add("orb.features", ValueType::kInt, "1000", "", "ORB features per frame (all levels).").range(50, 20000);
    s.add("orb.levels", ValueType::kInt, "8", "", "Pyramid levels.").range(1, 16);
    s.add("orb.scale", ValueType::kDouble, "1.2", "", "Scale factor between levels.").range(1.01, 2);
    s.add("orb.fast_threshold", ValueType::kInt, "20", "", "FAST threshold tried first in each cell.").range(1, 255);
    s.add("orb.fast_min_threshold", ValueType::kInt, "7", "",
          "FAST threshold retried in cells where the first finds no corner.").range(1, 255);
    s.add("orb.cell_px", ValueType::kInt, "30", "px",
          "Side of the distribution grid's cells (pixels of each level's image).").range(8, 200);
    s.add("depth.min_m", ValueType::kDouble, "0.1", "m", "Nearer depths are invalid.").range(0, 100);
    s.add("depth.max_m", ValueType::kDouble, "4", "m",
          "Farther depths are invalid (depth 0 and 65535, the Kinect/7-Scenes no-depth values, "
          "always are). Keypoints without valid depth are matched but create no points.")
        .range(0, 1000);
    s.add("depth.bf", ValueType::kDouble, "40", "px·m",
          "Virtual stereo baseline × fx of the depth residual (u_R = u − bf/z); weighs depth "
          "error like disparity error. Kinect-like: ~0.07 m × fx.")
        .range(1e-3, 1e5);
    s.add("depth.register", ValueType::kBool, "false", "",
          "Warp depth into the colour camera with depth.intrinsics and depth.extrinsic "
          "(for sensors whose depth is not registered to colour, e.g. 7-Scenes).");
    s.add("depth.edge_radius_px", ValueType::kInt, "2", "px",
          "A keypoint whose depth differs from a valid depth within this radius by more than "
          "depth.edge_ratio × depth (a depth discontinuity) gets no depth; 0: off.")
        .range(0, 20);
    s.add("depth.edge_ratio", ValueType::kDouble, "0.05", "",
          "Relative depth step within depth.edge_radius_px that marks a discontinuity.")
        .range(0.001, 10);
    s.optional("depth.intrinsics", ValueType::kDoubleList, "px",
               "[fx, fy, cx, cy] of the depth camera (default: the colour intrinsics).");
    s.add("depth.extrinsic", ValueType::kDoubleList, "[0, 0, 0, 0, 0, 0]", "m, rad",
          "Depth-to-colour transform [tx, ty, tz, rx, ry, rz] (rotation vector).");
    s.add("match.max_distance", ValueType::kInt, "100", "bits",
          "Largest Hamming distance of a match (of 256).").range(1, 256);
    s.add("match.ratio", ValueType::kDouble, "0.9", "",
          "Ratio test of projection search: best < ratio × second best on the same level.").range(0.1, 1);
    s.add("match.window_px", ValueType::kDouble, "15", "px",
          "Search radius around a predicted projection (frame-to-frame; × level scale).").range(1, 500);
    s.add("tracking.ok_inliers", ValueType::kInt, "50", "",
          "Tracking state is ok with at least this many map-point inliers.").range(1, 10000);
    s.add("tracking.weak_inliers", ValueType::kInt, "15", "",
          "... weak with at least this many, lost below.").range(1, 10000);
    s.add("tracking.min_inlier_ratio", ValueType::kDouble, "0.6", "",
          "The first pose (frame to frame) is accepted when this share of its matches are "
          "inliers; otherwise the retry without motion, and the attempt with the best share.")
        .range(0, 1);
    s.add("tracking.min_init_points", ValueType::kInt, "100", "",
          "Keypoints with depth needed to start the map.").range(6, 100000);
    s.add("keyframe.max_frames", ValueType::kInt, "30", "frames", "A keyframe at least this often.").range(1, 100000);
    s.add("keyframe.min_frames", ValueType::kInt, "0", "frames", "No keyframe sooner than this after the last.").range(0, 100000);
    s.add("keyframe.ref_ratio", ValueType::kDouble, "0.75", "",
          "Keyframe when inliers drop below this share of the reference keyframe's points "
          "(seen by ≥ 3 keyframes).").range(0, 1);
    s.add("keyframe.close_depth_m", ValueType::kDouble, "3", "m",
          "Points nearer than this count as close: a keyframe when < 100 close points are "
          "tracked and > 70 could be created. Also the depth limit of temporary points.").range(0.1, 100);
    s.add("map.cull_found_ratio", ValueType::kDouble, "0.25", "",
          "A new point matched in fewer than this share of the frames it was predicted in is culled.").range(0, 1);
    s.add("map.cull_min_observations", ValueType::kInt, "2", "keyframes",
          "A point seen by fewer keyframes two keyframes after its birth is culled.").range(1, 100);
    s.add("ba.enabled", ValueType::kBool, "true", "", "Local bundle adjustment at each keyframe.");
    s.add("ba.mode", ValueType::kEnum, "inline", "",
          "inline: joined at each keyframe, in the tracking call: deterministic, for runs on "
          "files. background: on a thread of its own while tracking goes on (a keyframe's pose "
          "does not wait for it; the tracker takes the adjusted map once solved), for live "
          "runs: results vary with timing.")
        .one_of({"inline", "background"});
    s.add("ba.window", ValueType::kInt, "10", "keyframes",
          "Keyframes optimised: the newest and its best covisible ones.").range(2, 1000);
    s.add("ba.iterations", ValueType::kInt, "5", "", "Iterations of each of the two passes.").range(1, 1000);
    s.add("pnp.min_inliers", ValueType::kInt, "15", "", "PnP-RANSAC inliers needed to accept a pose.").range(4, 10000);
    s.add("pnp.iterations", ValueType::kInt, "200", "", "PnP-RANSAC iterations.").range(1, 100000);
    s.add("pnp.threshold_px", ValueType::kDouble, "4", "px", "PnP-RANSAC reprojection threshold.").range(0.1, 100);
    s.add("relocalise.keyframes", ValueType::kInt, "5", "keyframes",
          "Recent keyframes tried (PnP-RANSAC) when tracking is lost.").range(1, 10000);
    s.add("relocalise.reinit_after_frames", ValueType::kInt, "5", "frames",
          "Lost this many frames in a row: start a new map segment at the next frame with "
          "depth, placed where the estimator's fused trajectory says the camera is (or by "
          "constant velocity without one); its first motion is sent with the lost covariance. "
          "0: never, relocalise only.").range(0, 1000000);
    s.add("lost.velocity_frames", ValueType::kInt, "30", "frames",
          "A lost frame's constant-velocity guess is the mean motion of this many last tracked "
          "frames (2 s at 15 fps). One frame's motion carries its pose noise into every frame of "
          "the lost stretch: on the simulator 0.056 degrees of heading a frame, 12 degrees over "
          "15 s blind; 8 frames 0.019, 15 frames 0.006, 30 frames 0.001.").range(1, 1000);
    s.add("camera.body_from_camera", ValueType::kDoubleList, "[0, 0, 0, 0, 0, 0]", "m, rad",
          "Camera pose on the robot [tx, ty, tz, rx, ry, rz] (rotation vector), applied after "
          "camera.optical_forward. Motions are sent in the body frame.");
    s.add("camera.optical_forward", ValueType::kBool, "false", "",
          "The camera's optical frame (z forward, x right, y down) looks along the body's x "
          "axis with its y axis down (a forward-looking robot camera, e.g. the simulator's). "
          "false: the body frame is the camera frame (datasets whose ground truth is the camera).");
    s.add("emit", ValueType::kEnum, "frames", "",
          "frames: a RelativePose from each tracked frame to the next (the estimator's "
          "trajectory has every frame); keyframes: keyframe to keyframe; both.")
        .one_of({"frames", "keyframes", "both"});
    s.add("covariance.scale", ValueType::kDouble, "1", "",
          "Multiplies the inverse JᵀJ of the pose optimisation (pixel noise) into a covariance.").range(0, 1e12);
    s.add("covariance.min_sigma_m", ValueType::kDouble, "0.002", "m",
          "Floor of the translation standard deviation of one measurement.").range(1e-9, 100);
    s.add("covariance.min_sigma_rad", ValueType::kDouble, "0.002", "rad",
          "Floor of the rotation standard deviation of one measurement.").range(1e-9, 100);
    s.add("covariance.lost_sigma_m", ValueType::kDouble, "1", "m",
          "Translation standard deviation of a lost frame's constant-velocity guess.").range(1e-9, 1e6);
    s.add("covariance.lost_sigma_rad", ValueType::kDouble, "1", "rad",
          "Rotation standard deviation of a lost frame's guess.").range(1e-9, 1e6);
    s.add("covariance.lost_growth", ValueType::kEnum, "random_walk", "",
          "random_walk: the k-th lost frame in a row has k times the lost variances (the "
          "velocity the guess carries forward drifts as a random walk, so a long lost stretch "
          "constrains little and the other sensors place it); constant: every lost frame the same.")
        .one_of({"random_walk", "constant"});
    s.add("covariance.lost_from_tracking", ValueType::kBool, "false", "",
          "The lost frames' variances are estimated from the tracked frames instead of "
          "covariance.lost_sigma_* and lost_growth: how far the constant-velocity guess, "
          "carried 1, 2, 4 ... 64 frames ahead from each tracked frame, is from where tracking "
          "put the frame, per axis, fitted by c + a k + b k^2 over k frames; the k-th lost frame "
          "gets its increment (guess_error.hpp). The robust spread (median) while the depth "
          "fallback sees every frame of the stretch keep the guess's motion (chi2 99 %), the "
          "mean squared error once a frame is carried by the guess alone or ICP sees the "
          "motion change. lost_sigma_* and lost_growth stay in use until lost.velocity_frames "
          "frames were tracked.");
    s.add("icp.enabled", ValueType::kBool, "false", "",
          "Depth fallback: a frame the ORB tracker loses is aligned to the previous one by "
          "point-to-plane ICP on the depth images (depth_icp.hpp), pulled toward the "
          "constant-velocity guess by the lost covariance; its motion goes out with the "
          "information the geometry gives (a plain corridor leaves its axis to the guess). "
          "The frame still reports the lost state and eigenvalue 0.");
    s.add("icp.stride", ValueType::kInt, "4", "px", "Every stride-th pixel is an ICP point.").range(1, 64);
    s.add("icp.iterations", ValueType::kInt, "12", "", "Gauss-Newton iterations.").range(1, 1000);
    s.add("icp.max_depth_m", ValueType::kDouble, "6", "m", "Points further away are left out.").range(0.1, 100);
    s.add("icp.max_distance_m", ValueType::kDouble, "0.15", "m",
          "Associations further apart are rejected.").range(1e-4, 10);
    s.add("icp.information_scale", ValueType::kDouble, "0.01", "",
          "Multiplies the ICP information (per-pixel depth noise) before it goes out: "
          "neighbouring residuals are correlated, so their JᵀJ is over-confident.").range(0, 1e6);
    s.add("loop.enabled", ValueType::kBool, "false", "",
          "Loop closure: place recognition of each new keyframe against the older ones (bag of "
          "ORB words), geometric verification (PnP-RANSAC with depth), a LoopClosure "
          "measurement for the estimator.");
    s.optional("loop.vocabulary", ValueType::kPath, "",
               "Vocabulary file (default: the shipped vocabulary/orb_vocabulary.bin next to the plugin).");
    s.add("loop.min_inliers", ValueType::kInt, "80", "",
          "PnP inliers a loop needs (true loops on the simulator: 40-700, 10th percentile 78; "
          "pixel-identical doors: 40-73).").range(6, 100000);
    s.add("loop.min_gap_s", ValueType::kDouble, "10", "s",
          "Keyframes closer in time than this are never loop candidates.").range(0, 1e9);
    s.add("loop.min_score_ratio", ValueType::kDouble, "0.5", "",
          "A candidate's word score must reach this share of the query's best covisible one.").range(0, 10);
    s.add("loop.wifi_gate", ValueType::kBool, "true", "",
          "Reject a verified loop whose two keyframes' WiFi fixes (PoseFix of another sensor, "
          "the nearest within loop.wifi_max_dt_s) disagree: the position difference left after "
          "the loop's own offset has a squared Mahalanobis distance above loop.wifi_chi2 under "
          "the sum of the two fixes' covariances. A keyframe without a fix is not gated (so "
          "without WiFi the plugin is vision-only).");
    s.add("loop.wifi_chi2", ValueType::kDouble, "9.21", "",
          "Gate of loop.wifi_gate: 9.21 is the 99 % quantile of χ² with 2 degrees of freedom, "
          "so a true loop is rejected 1 time in 100 when the fixes' covariances are right.").range(0, 1e12);
    s.add("loop.wifi_max_dt_s", ValueType::kDouble, "1.5", "s",
          "A keyframe's WiFi fix is the nearest in time within this.").range(0, 1e9);
    s.optional("loop.wifi_stream", ValueType::kString, "",
               "Stream of WiFi scans (add it to inputs) whose fingerprints also gate loops: a "
               "verified loop is rejected when the scans nearest its two keyframes (within "
               "loop.wifi_max_dt_s) differ by more than loop.fingerprint_max_db RMS over their "
               "strongest APs. Position fixes cannot tell places ~15 m apart; their radio can.");
    s.add("loop.fingerprint_max_db", ValueType::kDouble, "20", "dB",
          "Gate of loop.wifi_stream. On the simulator's look-alike corridor (2 dB noise, 4 dB "
          "shadowing, APs unheard counted at the floor) true loops differed by at most 16.6 dB, "
          "the false ones (places 16 m apart) by at least 24.5 dB "
          "(loop.fingerprint_db_true_max / _false_min in metrics).").range(0, 1e6);
    s.add("loop.fingerprint_top_k", ValueType::kInt, "10", "APs",
          "The strongest APs of each scan that are compared.").range(1, 100000);
    s.add("loop.fingerprint_floor_dbm", ValueType::kDouble, "-95", "dBm",
          "An AP one scan did not hear counts at this level (and no reading below it).").range(-200, 0);
    s.optional("loop.truth_stream", ValueType::kString, "",
               "Stream of held-out ground truth (add it to inputs), used ONLY to score loops "
               "into metrics: a loop is true when its keyframes' true positions are within "
               "loop.true_radius_m (loop.{accepted,rejected}_{true,false}).");
    s.add("loop.true_radius_m", ValueType::kDouble, "2", "m", "See loop.truth_stream.").range(0, 1e9);
    s.add("self_test", ValueType::kEnum, "none", "",
          "Run a solver check on a synthetic scene at start and report it in metrics "
          "(pose: motion-only BA and PnP-RANSAC; ba: bundle adjustment of a toy scene).")
        .one_of({"none", "pose", "ba"});
    return s;
  }

  explicit VisionOrbSensor(const Config& c) : log_(c.log()), opts_(options(c)), tracker_(opts_, log_) {
    T_bc_ = body_from_camera(c);
    if (c.get_bool("loop.enabled")) {
      vocabulary_ = std::make_unique<Vocabulary>(
          load_default_vocabulary(c.has("loop.vocabulary") ? c.get_path("loop.vocabulary") : ""));
      LoopDetectorOptions lo;
      lo.min_inliers = static_cast<int>(c.get_int("loop.min_inliers"));
      lo.min_gap_s = c.get_double("loop.min_gap_s");
      lo.min_score_ratio = c.get_double("loop.min_score_ratio");
      lo.level_scales = tracker_.extractor().scales();
      lo.optimiser.bf = opts_.pose.bf;
      loops_ = std::make_unique<LoopDetector>(*vocabulary_, lo, c.seed());
      wifi_gate_ = c.get_bool("loop.wifi_gate");
      wifi_chi2_ = c.get_double("loop.wifi_chi2");
      wifi_max_dt_ = c.get_double("loop.wifi_max_dt_s");
      if (c.has("loop.wifi_stream")) wifi_stream_ = c.get_string("loop.wifi_stream");
      fingerprint_max_db_ = c.get_double("loop.fingerprint_max_db");
      fingerprint_top_k_ = static_cast<int>(c.get_int("loop.fingerprint_top_k"));
      fingerprint_floor_dbm_ = c.get_double("loop.fingerprint_floor_dbm");
      if (c.has("loop.truth_stream")) truth_stream_ = c.get_string("loop.truth_stream");
      true_radius_m_ = c.get_double("loop.true_radius_m");
    }
    emit_frames_ = c.get_string("emit") != "keyframes";
    emit_keyframes_ = c.get_string("emit") != "frames";
    cov_scale_ = c.get_double("covariance.scale");
    min_var_m_ = std::pow(c.get_double("covariance.min_sigma_m"), 2);
    min_var_rad_ = std::pow(c.get_double("covariance.min_sigma_rad"), 2);
    lost_var_m_ = std::pow(c.get_double("covariance.lost_sigma_m"), 2);
    lost_var_rad_ = std::pow(c.get_double("covariance.lost_sigma_rad"), 2);
    lost_growth_ = c.get_string("covariance.lost_growth") == "random_walk";
    lost_from_tracking_ = c.get_bool("covariance.lost_from_tracking");
    guess_error_ = GuessError(static_cast<size_t>(c.get_int("lost.velocity_frames")));
    icp_enabled_ = c.get_bool("icp.enabled");
    icp_.stride = static_cast<int>(c.get_int("icp.stride"));
    icp_.iterations = static_cast<int>(c.get_int("icp.iterations"));
    icp_.max_depth_m = c.get_double("icp.max_depth_m");
    icp_.max_distance_m = c.get_double("icp.max_distance_m");
    icp_scale_ = c.get_double("icp.information_scale");
    const std::string st = c.get_string("self_test");
    if (st == "pose") self_test_ = self_test_pose(c.seed());
    if (st == "ba") self_test_ = self_test_ba(c.seed());
  }

  bool accepts(const Sample& s) const override {
    return s.as<RgbdFrame>() != nullptr ||
           (!truth_stream_.empty() && s.stream == truth_stream_ && s.as<GroundTruthSample>()) ||
           (!wifi_stream_.empty() && s.stream == wifi_stream_ && s.as<WifiScan>());
  }

  void process(const Sample& s, const Estimator& estimator, SensorOutput& out) override {
    if (const auto* gt = s.as<GroundTruthSample>()) {
      truth_.emplace_back(s.t, gt->pose.t.head<2>());
      truth_pose_.emplace_back(s.t, gt->pose.to_pose2());
      return;
    }
    if (const auto* scan = s.as<WifiScan>()) {
      fingerprints_.emplace_back(s.t, fingerprint_of(*scan));
      return;
    }
    const RgbdFrame& f = *s.as<RgbdFrame>();
    ++frames_;
    cv::Mat gray, depth;
    const std::string problem = convert(f, gray, depth);
    TrackResult r;
    if (!problem.empty()) {
      ++bad_frames_;
      last_problem_ = problem;
      r = tracker_.skip(s.t);
      guess_error_.add_break();
    } else {
      std::optional<Eigen::Isometry3d> anchor;
      if (tracker_.reinit_due()) anchor = reanchor(estimator, s.t);
      const std::optional<Eigen::Isometry3d> guess = tracker_.lost_guess();
      r = tracker_.track(s.t, gray, depth, intrinsics(f), anchor ? &*anchor : nullptr);
      // The tracked frames say how far the guess carries (guess_error.hpp); kept only when used.
      const bool tracked = !r.reinitialised && (r.state == TrackState::kOk || r.state == TrackState::kWeak);
      if (lost_from_tracking_ && tracked)
        guess_error_.add_tracked(r.T_wc, lost_run_ == 0 && last_t_ ? guess : std::nullopt);
      else if (lost_from_tracking_)
        guess_error_.add_break();
      orb_ms_.push_back(r.timing.orb_ms);
      track_ms_.push_back(r.timing.track_ms);
      total_ms_.push_back(r.timing.orb_ms + r.timing.track_ms + r.timing.mapping_ms);
      if (r.keyframe) mapping_ms_.push_back(r.timing.mapping_ms);
      // A live run's latency breakdown (nothing is recorded unless a publisher asks).
      live_stages::mark(s.t, live_stages::kTrackingMs, r.timing.orb_ms + r.timing.track_ms);
      live_stages::mark(s.t, live_stages::kMappingMs, r.timing.mapping_ms);
      live_stages::mark(s.t, live_stages::kKeyframe, r.keyframe ? 1 : 0);
    }
    ++states_[static_cast<int>(r.state)];
    last_state_ = r.state;
    if (log_.enabled(LogLevel::kDebug))
      log_.logf(LogLevel::kDebug, "t=%.3f state=%s last=%d inl=%d kf=%d eig=%.3g orb=%.1f trk=%.1f map=%.1f rot=%.3f deg",
                   s.t,
                   to_string(r.state), r.matches_last, r.inliers, r.keyframe, r.pose.min_eigenvalue,
                   r.timing.orb_ms, r.timing.track_ms, r.timing.mapping_ms,
                   Eigen::AngleAxisd(last_T_.rotation().transpose() * r.T_wc.rotation()).angle() * 57.2958);
    out.health.push_back({s.t, r.state == TrackState::kLost || r.state == TrackState::kNoMap
                                   ? 0.0 : r.pose.min_eigenvalue});
    if (r.state == TrackState::kNoMap) return;
    // A re-initialised segment's first frame measured no motion: the lost covariance.
    const bool lost = r.state == TrackState::kLost || r.reinitialised;
    lost_run_ = lost ? lost_run_ + 1 : 0;
    if (!lost) lost_score_.end();
    if (!lost) last_good_ = std::pair{s.t, r.T_wc};
    // The first lost frame: the guess is the tracker's mean motion of its last frames, its
    // spread what the tracked frames so far say it is.
    if (lost_run_ == 1) {
      last_delta_c_ = tracker_.velocity();
      lost_growth_estimated_ = lost_from_tracking_ && guess_error_.ready();
      if (lost_growth_estimated_) {
        guess_growth_ = guess_error_.growth(true);
        guess_growth_mean_ = guess_error_.growth(false);
      }
      guess_confirmed_ = true;
    }
    // With the depth fallback a lost frame's motion is ICP's (or the guess when ICP fails),
    // chained from the last frame's pose, instead of the tracker's constant-velocity pose.
    const bool depth_carried = icp_enabled_ && r.state == TrackState::kLost && !r.reinitialised;
    std::optional<DepthIcpResult> icp;
    if (depth_carried && last_t_ && !prev_depth_.empty()) icp = depth_motion(depth, intrinsics(f));
    if (lost && guess_confirmed_) guess_confirmed_ = icp && motion_kept(*icp);
    if (lost && lost_growth_estimated_) ++(guess_confirmed_ ? lost_kept_ : lost_unconfirmed_);
    if (icp_enabled_ && problem.empty()) prev_depth_ = depth;
    if (depth_carried && last_t_) {
      const Eigen::Isometry3d d_c = icp ? icp->motion : last_delta_c_;
      if (log_.enabled(LogLevel::kDebug)) log_depth_motion(s.t, d_c, icp ? &*icp : nullptr);
      if (emit_frames_) {
        out.measurements.push_back(lost_relative(*last_t_, s.t, d_c, icp ? &*icp : nullptr));
        debug_motion(std::get<RelativePose>(out.measurements.back()), icp ? "icp" : "guess");
        score_lost(std::get<RelativePose>(out.measurements.back()));
      }
      last_delta_c_ = d_c;
      last_T_ = last_T_ * d_c;
      last_t_ = s.t;
      return;
    }
    if (emit_frames_ && last_t_) {
      out.measurements.push_back(relative(*last_t_, last_T_, s.t, r, lost));
      debug_motion(std::get<RelativePose>(out.measurements.back()), lost ? "guess" : "orb");
      if (lost) score_lost(std::get<RelativePose>(out.measurements.back()));
    }
    if (loops_ && r.keyframe && !lost) {
      close_loops(estimator, out);
      // Loop detection runs in line too: the frame's pose waited for it as for the local BA.
      live_stages::mark(s.t, live_stages::kMappingMs, r.timing.mapping_ms + loops_->last_stats().ms);
    }
    if (emit_keyframes_ && r.keyframe) {
      if (kf_t_) out.measurements.push_back(relative(*kf_t_, kf_T_, s.t, r, r.reinitialised));
      kf_t_ = s.t;
      kf_T_ = r.T_wc;
    }
    if (last_t_ && !r.reinitialised) last_delta_c_ = last_T_.inverse() * r.T_wc;
    last_t_ = s.t;
    last_T_ = r.T_wc;
  }

  void observe(const std::string&, const Measurement& m) override {
    const auto* fix = std::get_if<PoseFix>(&m);
    if (!fix || !loops_) return;
    // The fix's position block: information over [x, y] (WiFi fixes leave the rest free).
    const Eigen::Matrix2d info = fix->information.topLeftCorner<2, 2>();
    if (!(info.determinant() > 0)) return;
    wifi_.push_back({fix->t, fix->pose.t.head<2>(), info.inverse()});
  }

  std::string status() const override {
    if (!last_state_) return "";
    std::string s = *last_state_ == TrackState::kLost ? "LOST" : to_string(*last_state_);
    if (lost_run_ > 1) s += " " + std::to_string(lost_run_) + " frames";
    if (loops_) s += ", " + std::to_string(static_cast<long>(loops_accepted_)) + " loops";
    return s;
  }

  Metrics metrics() const override {
    Metrics m = self_test_;
    if (loops_) {
      m["loop.keyframes"] = loops_->size();
      m["loop.verified"] = loops_verified_;
      m["loop.accepted"] = loops_accepted_;
      m["loop.rejected_wifi"] = loops_rejected_;
      m["loop.unchecked_no_wifi"] = loops_unchecked_;
      m["loop.detect_ms_median"] = median_of(loop_ms_);
      if (!truth_stream_.empty()) {
        double counts[2][2] = {{0, 0}, {0, 0}};  // [accepted][true]
        for (const auto& [ta, tb, accepted] : loop_log_)
          if (const auto truly = true_loop(ta, tb)) counts[accepted][*truly] += 1;
        m["loop.accepted_true"] = counts[1][1];
        m["loop.accepted_false"] = counts[1][0];
        m["loop.rejected_true"] = counts[0][1];
        m["loop.rejected_false"] = counts[0][0];
        // How far apart the radio of true and false loops is: the gate's margin.
        double true_max = -1, false_min = -1;
        for (const auto& [ta, tb, db] : fingerprint_log_) {
          const auto truly = true_loop(ta, tb);
          if (!truly) continue;
          if (*truly) true_max = std::max(true_max, db);
          else false_min = false_min < 0 ? db : std::min(false_min, db);
        }
        if (true_max >= 0) m["loop.fingerprint_db_true_max"] = true_max;
        // Lost stretches of at least lost.velocity_frames frames against the truth.
        const auto scored = lost_score_.score(
            [&](double t) -> std::optional<Pose2> {
              const auto* e = nearest_in_time(truth_pose_, t, 0.1, [](const auto& x) { return x.first; });
              if (!e) return std::nullopt;
              return e->second;
            },
            opts_.lost_velocity_frames);
        if (!scored.nees.empty()) {
          m["lost.stretches_scored"] = static_cast<double>(scored.nees.size());
          m["lost.stretch_nees_min"] = *std::min_element(scored.nees.begin(), scored.nees.end());
          m["lost.stretch_nees_max"] = *std::max_element(scored.nees.begin(), scored.nees.end());
          m["lost.stretch_error_max_m"] = *std::max_element(scored.errors_m.begin(), scored.errors_m.end());
        }
        if (false_min >= 0) m["loop.fingerprint_db_false_min"] = false_min;
      }
      if (!wifi_stream_.empty()) m["loop.rejected_fingerprint"] = loops_rejected_fingerprint_;
    }
    m["frames"] = frames_;
    if (lost_from_tracking_ && guess_error_.ready()) {
      // How far the guess is off after 1 and 64 frames (largest translation / rotation axis).
      const GuessGrowth g = guess_error_.growth(true), mean = guess_error_.growth(false);
      const auto sigma = [](const GuessGrowth& g, int k, int from) {
        double v = 0;
        for (int c = from; c < from + 3; ++c) v = std::max(v, g.c(c) + g.a(c) * k + g.b(c) * k * k);
        return std::sqrt(v);
      };
      m["lost.guess_sigma_1_m"] = sigma(g, 1, 0);
      m["lost.guess_sigma_1_rad"] = sigma(g, 1, 3);
      m["lost.guess_sigma_64_m"] = sigma(g, 64, 0);
      m["lost.guess_sigma_64_rad"] = sigma(g, 64, 3);
      m["lost.guess_mean_sigma_1_m"] = sigma(mean, 1, 0);
      m["lost.guess_mean_sigma_64_m"] = sigma(mean, 64, 0);
      m["lost.motion_kept_frames"] = lost_kept_;
      m["lost.motion_unconfirmed_frames"] = lost_unconfirmed_;
      m["lost.guess_samples"] = static_cast<double>(guess_error_.samples());
    }
    if (icp_enabled_) {
      m["icp.frames"] = icp_frames_;
      m["icp.failed"] = icp_failed_;
      m["icp.min_eigenvalue_median"] = median_of(icp_eigen_);
    }
    m["frames_bad_input"] = bad_frames_;
    m["state.no_map"] = states_[0];
    m["state.ok"] = states_[1];
    m["state.weak"] = states_[2];
    m["state.lost"] = states_[3];
    m["keyframes"] = tracker_.map().keyframes.size();
    int good = 0;
    for (const auto& p : tracker_.map().points) good += !p.bad;
    m["map_points"] = good;
    m["map_points_culled"] = tracker_.culled_points;
    m["pnp_fallbacks"] = tracker_.pnp_fallbacks;
    m["relocalisations"] = tracker_.relocalisations;
    m["reinitialisations"] = tracker_.reinitialisations;
    m["ba_runs"] = tracker_.ba_runs;
    m["ba_removed_observations"] = tracker_.ba_removed;
    if (tracker_.options().background_ba) m["ba_waited"] = tracker_.ba_waited;
    m["time.orb_ms_median"] = median_of(orb_ms_);
    m["time.track_ms_median"] = median_of(track_ms_);
    m["time.frame_ms_median"] = median_of(total_ms_);
    m["time.frame_ms_p90"] = p90_of(total_ms_);
    m["time.keyframe_mapping_ms_median"] = median_of(mapping_ms_);
    return m;
  }

 private:
  static TrackerOptions options(const Config& c) {
    TrackerOptions o;
    o.orb.features = static_cast<int>(c.get_int("orb.features"));
    o.orb.levels = static_cast<int>(c.get_int("orb.levels"));
    o.orb.scale = c.get_double("orb.scale");
    o.orb.fast_threshold = static_cast<int>(c.get_int("orb.fast_threshold"));
    o.orb.fast_min_threshold = static_cast<int>(c.get_int("orb.fast_min_threshold"));
    o.orb.cell_px = static_cast<int>(c.get_int("orb.cell_px"));
    o.depth.min_m = c.get_double("depth.min_m");
    o.depth.max_m = c.get_double("depth.max_m");
    o.pose.bf = o.ba.bf = c.get_double("depth.bf");
    o.depth.register_depth = c.get_bool("depth.register");
    o.depth.edge_radius_px = static_cast<int>(c.get_int("depth.edge_radius_px"));
    o.depth.edge_ratio = c.get_double("depth.edge_ratio");
    if (c.has("depth.intrinsics")) {
      const auto k = c.get_doubles("depth.intrinsics");
      if (k.size() != 4) c.fail("depth.intrinsics", "expected [fx, fy, cx, cy]");
      o.depth.depth_intrinsics = {k[0], k[1], k[2], k[3], 0, 0};
    }
    const auto e = c.get_doubles("depth.extrinsic");
    if (e.size() != 6) c.fail("depth.extrinsic", "expected [tx, ty, tz, rx, ry, rz]");
    const Eigen::Vector3d rv(e[3], e[4], e[5]);
    o.depth.colour_from_depth.translation() = Eigen::Vector3d(e[0], e[1], e[2]);
    if (rv.norm() > 0) o.depth.colour_from_depth.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
    o.matcher.max_distance = static_cast<int>(c.get_int("match.max_distance"));
    o.matcher.ratio = c.get_double("match.ratio");
    o.matcher.window_px = c.get_double("match.window_px");
    o.ok_inliers = static_cast<int>(c.get_int("tracking.ok_inliers"));
    o.weak_inliers = static_cast<int>(c.get_int("tracking.weak_inliers"));
    o.min_inlier_ratio = c.get_double("tracking.min_inlier_ratio");
    o.min_init_points = static_cast<int>(c.get_int("tracking.min_init_points"));
    o.kf_max_frames = static_cast<int>(c.get_int("keyframe.max_frames"));
    o.kf_min_frames = static_cast<int>(c.get_int("keyframe.min_frames"));
    o.kf_ref_ratio = c.get_double("keyframe.ref_ratio");
    o.close_depth_m = c.get_double("keyframe.close_depth_m");
    o.cull_found_ratio = c.get_double("map.cull_found_ratio");
    o.cull_min_observations = static_cast<int>(c.get_int("map.cull_min_observations"));
    o.local_ba = c.get_bool("ba.enabled");
    o.background_ba = c.get_string("ba.mode") == "background";
    o.ba.window = static_cast<int>(c.get_int("ba.window"));
    o.ba.iterations = static_cast<int>(c.get_int("ba.iterations"));
    o.pnp.min_inliers = static_cast<int>(c.get_int("pnp.min_inliers"));
    o.pnp.iterations = static_cast<int>(c.get_int("pnp.iterations"));
    o.pnp.threshold_px = c.get_double("pnp.threshold_px");
    o.relocalise_keyframes = static_cast<int>(c.get_int("relocalise.keyframes"));
    o.reinit_after_lost = static_cast<int>(c.get_int("relocalise.reinit_after_frames"));
    o.lost_velocity_frames = static_cast<int>(c.get_int("lost.velocity_frames"));
    o.seed = c.seed();
    return o;
  }

  static Eigen::Isometry3d body_from_camera(const Config& c) {
    const auto e = c.get_doubles("camera.body_from_camera");
    if (e.size() != 6) c.fail("camera.body_from_camera", "expected [tx, ty, tz, rx, ry, rz]");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(e[0], e[1], e[2]);
    const Eigen::Vector3d rv(e[3], e[4], e[5]);
    if (rv.norm() > 0) T.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
    if (c.get_bool("camera.optical_forward")) {
      Eigen::Matrix3d R;  // columns: the camera's x (right), y (down), z (forward) in the body
      R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
      T.linear() = T.linear() * R;
    }
    return T;
  }

  // The motion from (t_from, T_from) to this frame, in the body frame: T_bc ΔT_c T_cb, its
  // covariance carried through the same change of frame (translation first, rotation vector).
  RelativePose relative(double t_from, const Eigen::Isometry3d& T_from, double t_to,
                        const TrackResult& r, bool lost) const {
    RelativePose m;
    m.t_from = t_from;
    m.t_to = t_to;
    // A new segment's first frame measured no motion: its map is placed on the fused
    // trajectory, but what goes to the estimator is the constant-velocity guess with the lost
    // covariance, like any lost frame (the jump to the anchor is not a measurement).
    Eigen::Isometry3d d_c = T_from.inverse() * r.T_wc;
    if (r.reinitialised) d_c = last_delta_c_;
    std::tie(m.delta, m.covariance) = to_body(d_c, covariance(r.pose, lost));
    return m;
  }

  // The depth-carried motion of a lost frame: ICP's with its information plus the lost prior,
  // or the constant-velocity guess with the lost covariance alone.
  RelativePose lost_relative(double t_from, double t_to, const Eigen::Isometry3d& d_c,
                             const DepthIcpResult* icp) const {
    RelativePose m;
    m.t_from = t_from;
    m.t_to = t_to;
    Matrix6d cov = covariance(PoseResult{}, true);
    if (icp) cov = (icp_scale_ * icp->information + cov.inverse()).inverse();
    std::tie(m.delta, m.covariance) = to_body(d_c, cov);
    return m;
  }

  // A lost frame's motion into the stretch's consistency score (scoring only).
  void score_lost(const RelativePose& m) {
    if (truth_stream_.empty()) return;
    const int i[3] = {0, 1, 5};  // x, y, yaw of [t, rotation vector]
    Eigen::Matrix3d c;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c(r, k) = m.covariance(i[r], i[k]);
    lost_score_.add(m.t_from, m.t_to, m.delta.to_pose2(), c);
  }

  // At debug level: one line per emitted frame motion, its planar part and covariance (body
  // x, y, yaw), for scoring against the truth offline.
  void debug_motion(const RelativePose& m, const char* kind) const {
    if (!log_.enabled(LogLevel::kDebug)) return;
    const Pose2 d = m.delta.to_pose2();
    const Matrix6d& c = m.covariance;
    log_.logf(LogLevel::kDebug, "motion %s %.6f %.6f %.9g %.9g %.9g %.6g %.6g %.6g %.6g %.6g %.6g", kind,
                 m.t_from, m.t_to, d.x, d.y, d.theta, c(0, 0), c(0, 1), c(1, 1), c(0, 5), c(1, 5),
                 c(5, 5));
  }

  // One debug line per depth-carried frame: its body motion against the true step length.
  void log_depth_motion(double t, const Eigen::Isometry3d& d_c, const DepthIcpResult* icp) const {
    const Eigen::Isometry3d d_b = T_bc_ * d_c * T_bc_.inverse();
    const auto a = truth_at(*last_t_), b = truth_at(t);
    log_.logf(LogLevel::kDebug, "icp t=%.3f ok=%d pts=%d eig=%.3g body dx=%.4f dy=%.4f dyaw=%.3f deg | truth step %.4f",
                 t, icp != nullptr, icp ? icp->points : 0, icp ? icp->min_eigenvalue : 0.0,
                 d_b.translation().x(), d_b.translation().y(),
                 std::atan2(d_b.rotation()(1, 0), d_b.rotation()(0, 0)) * 57.2958,
                 a && b ? (*b - *a).norm() : -1.0);
  }

  // Whether the depth fallback saw the robot keep its motion: the frame's motion against the
  // guess, in the directions the geometry constrains, within χ² 99 % of the guess's robust
  // spread and ICP's own. Else the guess's axis the geometry leaves free is no better known
  // than on average (a turn ended, the robot sets off): the mean spread from here on.
  bool motion_kept(const DepthIcpResult& icp) const {
    if (!lost_growth_estimated_) return true;
    const Eigen::Isometry3d d = last_delta_c_.inverse() * icp.motion;
    const Eigen::AngleAxisd aa(d.rotation());
    Vector6d nu;
    nu << d.translation(), aa.angle() * aa.axis();
    const Vector6d guess_var = guess_growth_.frame_variance(std::max(1, lost_run_));
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(icp_scale_ * icp.information);
    double d2 = 0;
    int dof = 0;
    for (int i = 0; i < 6; ++i) {
      const double lambda = es.eigenvalues()(i);
      if (!(lambda > 0)) continue;
      const Vector6d v = es.eigenvectors().col(i);
      const double e = v.dot(nu), var = v.dot(guess_var.asDiagonal() * v) + 1 / lambda;
      d2 += e * e / var;
      ++dof;
    }
    static constexpr double kChi2_99[] = {0, 6.635, 9.210, 11.345, 13.277, 15.086, 16.812};
    return dof == 0 || d2 <= kChi2_99[dof];
  }

  std::optional<DepthIcpResult> depth_motion(const cv::Mat& depth, const CameraIntrinsics& k) {
    const Matrix6d prior = covariance(PoseResult{}, true).inverse();
    DepthIcpResult res = align_depth(prev_depth_, depth, k, last_delta_c_, prior, icp_);
    if (!res.ok) {
      ++icp_failed_;
      return std::nullopt;
    }
    ++icp_frames_;
    icp_eigen_.push_back(icp_scale_ * res.min_eigenvalue);
    return res;
  }

  // A camera motion and its covariance (translation, rotation vector) in the body frame.
  std::pair<Pose3, Matrix6d> to_body(const Eigen::Isometry3d& d_c, const Matrix6d& c) const {
    const Eigen::Matrix3d R_bc = T_bc_.rotation();
    const Eigen::Vector3d p = T_bc_.inverse().translation();  // -R_cb t_bc
    Eigen::Matrix3d px;
    px << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
    Matrix6d J = Matrix6d::Zero();
    J.topLeftCorner<3, 3>() = R_bc;
    J.topRightCorner<3, 3>() = -R_bc * d_c.rotation() * px;
    J.bottomRightCorner<3, 3>() = R_bc;
    return {to_pose3(T_bc_ * d_c * T_bc_.inverse()), J * c * J.transpose()};
  }

  // Where a new segment's first camera pose goes: the last good camera pose moved by the
  // estimator's motion of the body since then (the fused trajectory carries the lost stretch).
  std::optional<Eigen::Isometry3d> reanchor(const Estimator& estimator, double t) const {
    if (!last_good_) return std::nullopt;
    const auto a = estimator.pose_at(last_good_->first);
    const auto b = estimator.latest_pose();
    if (!a || !b || std::abs(b->t - t) > 1.0) return std::nullopt;
    const Eigen::Isometry3d motion_b = a->isometry().inverse() * b->pose.isometry();
    return last_good_->second * T_bc_.inverse() * motion_b * T_bc_;
  }

  struct WifiFix {
    double t;
    Eigen::Vector2d p;
    Eigen::Matrix2d cov;
  };

  const WifiFix* wifi_near(double t) const {
    return nearest_in_time(wifi_, t, wifi_max_dt_, [](const WifiFix& w) { return w.t; });
  }

  // Loops of the newest keyframe: verified by the detector, then gated by WiFi, sent as
  // LoopClosure{t_a: older keyframe, t_b: this one, relative: body motion from a to b}.
  void close_loops(const Estimator& estimator, SensorOutput& out) {
    const Map& map = tracker_.map();
    const KeyFrame& q = map.keyframes.back();
    std::vector<LoopResult> found = loops_->detect(q, map);
    loop_ms_.push_back(loops_->last_stats().ms);
    loops_->add(q);
    for (const LoopResult& l : found) {
      ++loops_verified_;
      const KeyFrame& a = map.keyframes[l.match_kf];
      log_.logf(LogLevel::kDebug, "  loop: %.2f (segment %d) -> %.2f (segment %d)", a.frame.t, a.segment, q.frame.t, q.segment);
      Matrix6d cov = cov_scale_ * l.covariance;
      for (int i = 0; i < 3; ++i) cov(i, i) += min_var_m_, cov(i + 3, i + 3) += min_var_rad_;
      const auto [delta, delta_cov] = to_body(l.T_match_query, cov);
      if (wifi_gate_) {
        const WifiFix* wa = wifi_near(a.frame.t);
        const WifiFix* wb = wifi_near(q.frame.t);
        if (!wa || !wb) {
          ++loops_unchecked_;
        } else {
          // Where b should be seen from a: a's heading from the estimator (WiFi has none).
          const auto pa = estimator.pose_at(a.frame.t);
          const Eigen::Vector2d offset =
              pa ? Eigen::Vector2d((pa->q * delta.t).head<2>()) : Eigen::Vector2d::Zero();
          const Eigen::Vector2d d = wb->p - wa->p - offset;
          const Eigen::Matrix2d S = wa->cov + wb->cov + delta_cov.topLeftCorner<2, 2>();
          const double m2 = d.dot(S.ldlt().solve(d));
          if (!(m2 <= wifi_chi2_)) {
            ++loops_rejected_;
            loop_log_.emplace_back(a.frame.t, q.frame.t, false);
            continue;
          }
        }
      }
      if (!wifi_stream_.empty()) {
        const auto* fa = fingerprint_near(a.frame.t);
        const auto* fb = fingerprint_near(q.frame.t);
        const double db = fa && fb ? fingerprint_distance_db(fa->second, fb->second, fingerprint_top_k_,
                                                             fingerprint_floor_dbm_) : -1;
        if (db >= 0) fingerprint_log_.emplace_back(a.frame.t, q.frame.t, db);
        if (db > fingerprint_max_db_) {
          ++loops_rejected_fingerprint_;
          loop_log_.emplace_back(a.frame.t, q.frame.t, false);
          continue;
        }
      }
      ++loops_accepted_;
      loop_log_.emplace_back(a.frame.t, q.frame.t, true);
      LoopClosure lc;
      lc.t_a = a.frame.t;
      lc.t_b = q.frame.t;
      lc.relative = delta;
      lc.covariance = delta_cov;
      out.measurements.push_back(lc);
      break;  // the best verified loop is enough; more would double-count the same evidence
    }
  }

  const std::pair<double, Fingerprint>* fingerprint_near(double t) const {
    return nearest_in_time(fingerprints_, t, wifi_max_dt_, [](const auto& f) { return f.first; });
  }

  // Whether keyframes at t_a and t_b truly are one place (scoring only); none without truth.
  std::optional<bool> true_loop(double t_a, double t_b) const {
    const auto pa = truth_at(t_a), pb = truth_at(t_b);
    if (!pa || !pb) return std::nullopt;
    return (*pa - *pb).norm() <= true_radius_m_;
  }

  std::optional<Eigen::Vector2d> truth_at(double t) const {
    const auto* e = nearest_in_time(truth_, t, 0.1, [](const auto& x) { return x.first; });
    return e ? std::optional<Eigen::Vector2d>(e->second) : std::nullopt;
  }

  CameraIntrinsics intrinsics(const RgbdFrame& f) const {
    CameraIntrinsics k = f.intrinsics;
    k.width = f.color.width;
    k.height = f.color.height;
    return k;
  }

  // Grey image and depth in metres of a frame; a non-empty message when the frame is unusable.
  std::string convert(const RgbdFrame& f, cv::Mat& gray, cv::Mat& depth) const {
    const Image& c = f.color;
    const Image& d = f.depth;
    if (c.empty() || c.encoded()) return "no decoded colour image";
    if (c.data->size() < c.raw_size() || c.width < 64 || c.height < 64) return "colour image too small or truncated";
    if (d.empty() || d.encoded() || d.format != PixelFormat::kDepth16) return "no decoded 16-bit depth image";
    if (d.width != c.width || d.height != c.height)
      return "depth " + std::to_string(d.width) + "x" + std::to_string(d.height) +
             " differs from colour " + std::to_string(c.width) + "x" + std::to_string(c.height);
    if (d.data->size() < d.raw_size()) return "depth image truncated";
    if (!(f.intrinsics.fx > 0 && f.intrinsics.fy > 0)) return "no camera intrinsics";
    void* cp = const_cast<uint8_t*>(c.data->data());
    switch (c.format) {
      case PixelFormat::kGray8: gray = cv::Mat(c.height, c.width, CV_8UC1, cp).clone(); break;
      case PixelFormat::kBgr8: cv::cvtColor(cv::Mat(c.height, c.width, CV_8UC3, cp), gray, cv::COLOR_BGR2GRAY); break;
      case PixelFormat::kRgb8: cv::cvtColor(cv::Mat(c.height, c.width, CV_8UC3, cp), gray, cv::COLOR_RGB2GRAY); break;
      default: return "colour image of a depth pixel format";
    }
    const cv::Mat raw(d.height, d.width, CV_16UC1, const_cast<uint8_t*>(d.data->data()));
    depth = depth_to_metres(raw, d.depth_unit_m, depth_options(f), intrinsics(f));
    return "";
  }

  DepthOptions depth_options(const RgbdFrame& f) const {
    DepthOptions o = opts_.depth;
    if (o.register_depth && !(o.depth_intrinsics.fx > 0)) o.depth_intrinsics = f.intrinsics;
    return o;
  }

  Matrix6d covariance(const PoseResult& p, bool lost) const {
    Matrix6d c = Matrix6d::Zero();
    if (lost) {
      if (lost_growth_estimated_)
        return (guess_confirmed_ ? guess_growth_ : guess_growth_mean_)
            .frame_variance(std::max(1, lost_run_)).cwiseMax(1e-12).asDiagonal();
      const double k = lost_growth_ ? std::max(1, lost_run_) : 1;
      Vector6d d;
      d << lost_var_m_, lost_var_m_, lost_var_m_, lost_var_rad_, lost_var_rad_, lost_var_rad_;
      return (k * d).asDiagonal();
    }
    if (p.min_eigenvalue > 1e-9) c = cov_scale_ * p.covariance;
    for (int i = 0; i < 3; ++i) c(i, i) += min_var_m_, c(i + 3, i + 3) += min_var_rad_;
    return c;
  }

  Logger log_;
  TrackerOptions opts_;
  Tracker tracker_;
  bool emit_frames_ = true, emit_keyframes_ = false;
  double cov_scale_ = 1, min_var_m_ = 0, min_var_rad_ = 0, lost_var_m_ = 1, lost_var_rad_ = 1;
  bool lost_growth_ = true;
  bool lost_from_tracking_ = false;
  GuessError guess_error_;
  bool lost_growth_estimated_ = false;  ///< the current lost stretch's variances are estimated
  GuessGrowth guess_growth_, guess_growth_mean_;  ///< robust and mean spreads of the guess
  bool guess_confirmed_ = true;  ///< every frame of this lost stretch kept the guess's motion
  double lost_kept_ = 0, lost_unconfirmed_ = 0;
  bool icp_enabled_ = false;
  DepthIcpOptions icp_;
  double icp_scale_ = 0.01;
  cv::Mat prev_depth_;             ///< the last decoded depth (metres), for ICP
  int icp_frames_ = 0, icp_failed_ = 0;
  std::vector<double> icp_eigen_;  ///< smallest eigenvalue of each ICP motion's information
  int lost_run_ = 0;  ///< lost frames in a row, this one included
  Metrics self_test_;
  Eigen::Isometry3d T_bc_ = Eigen::Isometry3d::Identity();  ///< camera pose in the body
  std::unique_ptr<Vocabulary> vocabulary_;
  std::unique_ptr<LoopDetector> loops_;
  bool wifi_gate_ = true;
  double wifi_chi2_ = 9.21, wifi_max_dt_ = 1.5;
  std::deque<WifiFix> wifi_;  ///< every WiFi fix seen: the keyframes' WiFi poses by time
  size_t loops_verified_ = 0, loops_accepted_ = 0, loops_rejected_ = 0, loops_unchecked_ = 0;
  std::vector<double> loop_ms_;
  std::string truth_stream_;
  double true_radius_m_ = 2;
  std::vector<std::pair<double, Eigen::Vector2d>> truth_;   ///< scoring only
  std::vector<std::pair<double, Pose2>> truth_pose_;         ///< scoring only
  LostStretchScore lost_score_;                             ///< scoring only
  std::vector<std::tuple<double, double, bool>> loop_log_;  ///< (t_a, t_b, accepted)
  std::string wifi_stream_;
  double fingerprint_max_db_ = 20, fingerprint_floor_dbm_ = -95;
  int fingerprint_top_k_ = 10;
  std::deque<std::pair<double, Fingerprint>> fingerprints_;  ///< every scan's, by time
  std::vector<std::tuple<double, double, double>> fingerprint_log_;  ///< (t_a, t_b, dB) per verified loop
  size_t loops_rejected_fingerprint_ = 0;
  std::optional<std::pair<double, Eigen::Isometry3d>> last_good_;  ///< last tracked frame
  Eigen::Isometry3d last_delta_c_ = Eigen::Isometry3d::Identity();  ///< last frame-to-frame motion
  std::optional<double> last_t_, kf_t_;
  Eigen::Isometry3d last_T_ = Eigen::Isometry3d::Identity(), kf_T_ = Eigen::Isometry3d::Identity();
  size_t frames_ = 0, bad_frames_ = 0;
  std::string last_problem_;
  double states_[4] = {0, 0, 0, 0};
  std::optional<TrackState> last_state_;
  std::vector<double> orb_ms_, track_ms_, total_ms_, mapping_ms_;
};

}  // namespace wisp::vision

WISP_PLUGIN(wisp::vision::VisionOrbSensor, wisp::PluginKind::kSensor, "vision_orb", "0.1.0",
            "ORB RGB-D visual SLAM: tracking, local map, keyframes, local BA -> relative poses")
