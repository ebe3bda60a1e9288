#include "vision_orb_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::vision {
namespace {

using O = VisionOrbOptions;
using OptionalNumbers = std::optional<std::vector<double>>;

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .integer("orb.features", "", 50, 20000, "ORB features per frame (all levels).",
               [](O& o) -> int& { return o.tracker.orb.features; })
      .integer("orb.levels", "", 1, 16, "Pyramid levels.",
               [](O& o) -> int& { return o.tracker.orb.levels; })
      .number("orb.scale", "", 1.01, 2, "Scale factor between levels.",
              [](O& o) -> double& { return o.tracker.orb.scale; })
      .integer("orb.fast_threshold", "", 1, 255, "FAST threshold tried first in each cell.",
               [](O& o) -> int& { return o.tracker.orb.fast_threshold; })
      .integer("orb.fast_min_threshold", "", 1, 255,
               "FAST threshold retried in cells where the first finds no corner.",
               [](O& o) -> int& { return o.tracker.orb.fast_min_threshold; })
      .integer("orb.cell_px", "px", 8, 200,
               "Side of the distribution grid's cells (pixels of each level's image).",
               [](O& o) -> int& { return o.tracker.orb.cell_px; })
      .number("depth.min_m", "m", 0, 100, "Nearer depths are invalid.",
              [](O& o) -> double& { return o.tracker.depth.min_m; })
      .number("depth.max_m", "m", 0, 1000,
              "Farther depths are invalid (depth 0 and 65535, the Kinect/7-Scenes no-depth "
              "values, always are). Keypoints without valid depth are matched but create no "
              "points.",
              [](O& o) -> double& { return o.tracker.depth.max_m; })
      .number("depth.bf", "px·m", 1e-3, 1e5,
              "Virtual stereo baseline × fx of the depth residual (u_R = u − bf/z); weighs depth "
              "error like disparity error. Kinect-like: ~0.07 m × fx.",
              [](O& o) -> double& { return o.tracker.pose.bf; })
      .flag("depth.register",
            "Warp depth into the colour camera with depth.intrinsics and depth.extrinsic (for "
            "sensors whose depth is not registered to colour, e.g. 7-Scenes).",
            [](O& o) -> bool& { return o.tracker.depth.register_depth; })
      .integer("depth.edge_radius_px", "px", 0, 20,
               "A keypoint whose depth differs from a valid depth within this radius by more "
               "than depth.edge_ratio × depth (a depth discontinuity) gets no depth; 0: off.",
               [](O& o) -> int& { return o.depth_edge_radius_px; })
      .number("depth.edge_ratio", "", 0.001, 10,
              "Relative depth step within depth.edge_radius_px that marks a discontinuity.",
              [](O& o) -> double& { return o.tracker.depth.edge_ratio; })
      .optional_numbers("depth.intrinsics", "px",
                        "[fx, fy, cx, cy] of the depth camera (default: the colour intrinsics).",
                        [](O& o) -> OptionalNumbers& { return o.depth_intrinsics; })
      .numbers("depth.extrinsic", "m, rad",
               "Depth-to-colour transform [tx, ty, tz, rx, ry, rz] (rotation vector).",
               [](O& o) -> std::vector<double>& { return o.depth_extrinsic; })
      .integer("match.max_distance", "bits", 1, 256,
               "Largest Hamming distance of a match (of 256).",
               [](O& o) -> int& { return o.tracker.matcher.max_distance; })
      .number("match.ratio", "", 0.1, 1,
              "Ratio test of projection search: best < ratio × second best on the same level.",
              [](O& o) -> double& { return o.tracker.matcher.ratio; })
      .number("match.window_px", "px", 1, 500,
              "Search radius around a predicted projection (frame-to-frame; × level scale).",
              [](O& o) -> double& { return o.tracker.matcher.window_px; })
      .integer("tracking.ok_inliers", "", 1, 10000,
               "Tracking state is ok with at least this many map-point inliers.",
               [](O& o) -> int& { return o.tracker.ok_inliers; })
      .integer("tracking.weak_inliers", "", 1, 10000,
               "... weak with at least this many, lost below.",
               [](O& o) -> int& { return o.tracker.weak_inliers; })
      .number("tracking.min_inlier_ratio", "", 0, 1,
              "The first pose (frame to frame) is accepted when this share of its matches are "
              "inliers; otherwise the retry without motion, and the attempt with the best share.",
              [](O& o) -> double& { return o.tracker.min_inlier_ratio; })
      .integer("tracking.min_init_points", "", 6, 100000,
               "Keypoints with depth needed to start the map.",
               [](O& o) -> int& { return o.tracker.min_init_points; })
      .integer("keyframe.max_frames", "frames", 1, 100000, "A keyframe at least this often.",
               [](O& o) -> int& { return o.tracker.kf_max_frames; })
      .integer("keyframe.min_frames", "frames", 0, 100000,
               "No keyframe sooner than this after the last.",
               [](O& o) -> int& { return o.tracker.kf_min_frames; })
      .number("keyframe.ref_ratio", "", 0, 1,
              "Keyframe when inliers drop below this share of the reference keyframe's points "
              "(seen by ≥ 3 keyframes).",
              [](O& o) -> double& { return o.tracker.kf_ref_ratio; })
      .number("keyframe.close_depth_m", "m", 0.1, 100,
              "Points nearer than this count as close: a keyframe when < 100 close points are "
              "tracked and > 70 could be created. Also the depth limit of temporary points.",
              [](O& o) -> double& { return o.tracker.close_depth_m; })
      .number("map.cull_found_ratio", "", 0, 1,
              "A new point matched in fewer than this share of the frames it was predicted in is "
              "culled.",
              [](O& o) -> double& { return o.tracker.cull_found_ratio; })
      .integer("map.cull_min_observations", "keyframes", 1, 100,
               "A point seen by fewer keyframes two keyframes after its birth is culled.",
               [](O& o) -> int& { return o.tracker.cull_min_observations; })
      .flag("ba.enabled", "Local bundle adjustment at each keyframe.",
            [](O& o) -> bool& { return o.tracker.local_ba; })
      .choice("ba.mode", {"inline", "background"},
              "inline: joined at each keyframe, in the tracking call: deterministic, for runs on "
              "files. background: on a thread of its own while tracking goes on (a keyframe's "
              "pose does not wait for it; the tracker takes the adjusted map once solved), for "
              "live runs: results vary with timing.",
              [](O& o) -> std::string& { return o.ba_mode; })
      .integer("ba.window", "keyframes", 2, 1000,
               "Keyframes optimised: the newest and its best covisible ones.",
               [](O& o) -> int& { return o.tracker.ba.window; })
      .integer("ba.iterations", "", 1, 1000, "Iterations of each of the two passes.",
               [](O& o) -> int& { return o.tracker.ba.iterations; })
      .integer("pnp.min_inliers", "", 4, 10000, "PnP-RANSAC inliers needed to accept a pose.",
               [](O& o) -> int& { return o.tracker.pnp.min_inliers; })
      .integer("pnp.iterations", "", 1, 100000, "PnP-RANSAC iterations.",
               [](O& o) -> int& { return o.tracker.pnp.iterations; })
      .number("pnp.threshold_px", "px", 0.1, 100, "PnP-RANSAC reprojection threshold.",
              [](O& o) -> double& { return o.tracker.pnp.threshold_px; })
      .integer("relocalise.keyframes", "keyframes", 1, 10000,
               "Recent keyframes tried (PnP-RANSAC) when tracking is lost.",
               [](O& o) -> int& { return o.tracker.relocalise_keyframes; })
      .integer("relocalise.reinit_after_frames", "frames", 0, 1000000,
               "Lost this many frames in a row: start a new map segment at the next frame with "
               "depth, placed where the estimator's fused trajectory says the camera is (or by "
               "constant velocity without one); its first motion is sent with the lost "
               "covariance. 0: never, relocalise only.",
               [](O& o) -> int& { return o.tracker.reinit_after_lost; })
      .integer("lost.velocity_frames", "frames", 1, 1000,
               "A lost frame's constant-velocity guess is the mean motion of this many last "
               "tracked frames (2 s at 15 fps). One frame's motion carries its pose noise into "
               "every frame of the lost stretch: on the simulator 0.056 degrees of heading a "
               "frame, 12 degrees over 15 s blind; 8 frames 0.019, 15 frames 0.006, 30 frames "
               "0.001.",
               [](O& o) -> int& { return o.tracker.lost_velocity_frames; })
      .numbers("camera.body_from_camera", "m, rad",
               "Camera pose on the robot [tx, ty, tz, rx, ry, rz] (rotation vector), applied "
               "after camera.optical_forward. Motions are sent in the body frame.",
               [](O& o) -> std::vector<double>& { return o.body_from_camera; })
      .flag("camera.optical_forward",
            "The camera's optical frame (z forward, x right, y down) looks along the body's x "
            "axis with its y axis down (a forward-looking robot camera, e.g. the simulator's). "
            "false: the body frame is the camera frame (datasets whose ground truth is the "
            "camera).",
            [](O& o) -> bool& { return o.optical_forward; })
      .choice("emit", {"frames", "keyframes", "both"},
              "frames: a RelativePose from each tracked frame to the next (the estimator's "
              "trajectory has every frame); keyframes: keyframe to keyframe; both.",
              [](O& o) -> std::string& { return o.emit; })
      .number("covariance.scale", "", 0, 1e12,
              "Multiplies the inverse JᵀJ of the pose optimisation (pixel noise) into a "
              "covariance.",
              [](O& o) -> double& { return o.covariance_scale; })
      .number("covariance.min_sigma_m", "m", 1e-9, 100,
              "Floor of the translation standard deviation of one measurement.",
              [](O& o) -> double& { return o.min_sigma_m; })
      .number("covariance.min_sigma_rad", "rad", 1e-9, 100,
              "Floor of the rotation standard deviation of one measurement.",
              [](O& o) -> double& { return o.min_sigma_rad; })
      .number("covariance.lost_sigma_m", "m", 1e-9, 1e6,
              "Translation standard deviation of a lost frame's constant-velocity guess.",
              [](O& o) -> double& { return o.lost_sigma_m; })
      .number("covariance.lost_sigma_rad", "rad", 1e-9, 1e6,
              "Rotation standard deviation of a lost frame's guess.",
              [](O& o) -> double& { return o.lost_sigma_rad; })
      .choice("covariance.lost_growth", {"random_walk", "constant"},
              "random_walk: the k-th lost frame in a row has k times the lost variances (the "
              "velocity the guess carries forward drifts as a random walk, so a long lost "
              "stretch constrains little and the other sensors place it); constant: every lost "
              "frame the same.",
              [](O& o) -> std::string& { return o.lost_growth; })
      .flag("covariance.lost_from_tracking",
            "The lost frames' variances are estimated from the tracked frames instead of "
            "covariance.lost_sigma_* and lost_growth: how far the constant-velocity guess, "
            "carried 1, 2, 4 ... 64 frames ahead from each tracked frame, is from where tracking "
            "put the frame, per axis, fitted by c + a k + b k^2 over k frames; the k-th lost "
            "frame gets its increment (guess_error.hpp). The robust spread (median) while the "
            "depth fallback sees every frame of the stretch keep the guess's motion (chi2 99 %), "
            "the mean squared error once a frame is carried by the guess alone or ICP sees the "
            "motion change. lost_sigma_* and lost_growth stay in use until lost.velocity_frames "
            "frames were tracked.",
            [](O& o) -> bool& { return o.lost_from_tracking; })
      .flag("covariance.lost_unconfirmed_floor",
            "With covariance.lost_from_tracking: a lost frame carried by the mean squared error "
            "(its motion unconfirmed) gets at least lost_sigma_* with lost_growth, the robot's "
            "dynamics. The mean spread holds only the motion changes the tracked frames saw: "
            "a run that has only driven straight has seen no set-off after a turn in place.",
            [](O& o) -> bool& { return o.lost_unconfirmed_floor; })
      .flag("icp.enabled",
            "Depth fallback: a frame the ORB tracker loses is aligned to the previous one by "
            "point-to-plane ICP on the depth images (depth_icp.hpp), pulled toward the "
            "constant-velocity guess by the lost covariance; its motion goes out with the "
            "information the geometry gives (a plain corridor leaves its axis to the guess). The "
            "frame still reports the lost state and eigenvalue 0.",
            [](O& o) -> bool& { return o.depth_fallback.enabled; })
      .integer("icp.stride", "px", 1, 64, "Every stride-th pixel is an ICP point.",
               [](O& o) -> int& { return o.depth_fallback.icp.stride; })
      .integer("icp.iterations", "", 1, 1000, "Gauss-Newton iterations.",
               [](O& o) -> int& { return o.depth_fallback.icp.iterations; })
      .number("icp.max_depth_m", "m", 0.1, 100, "Points further away are left out.",
              [](O& o) -> double& { return o.depth_fallback.icp.max_depth_m; })
      .number("icp.max_distance_m", "m", 1e-4, 10, "Associations further apart are rejected.",
              [](O& o) -> double& { return o.depth_fallback.icp.max_distance_m; })
      .number("icp.information_scale", "", 0, 1e6,
              "Multiplies the ICP information (per-pixel depth noise) before it goes out: "
              "neighbouring residuals are correlated, so their JᵀJ is over-confident.",
              [](O& o) -> double& { return o.depth_fallback.information_scale; })
      .flag("icp.calibrate",
            "ICP's information is measured against ORB instead of icp.information_scale: on "
            "every two tracked frames in a row ICP is also run from rest (no motion, no prior) "
            "and compared with ORB's motion along each eigenvector of JᵀJ (rotations as "
            "displacement at the points' mean depth). Per kind of direction (the camera axis it "
            "mostly lies along, and the decade of its eigenvalue's share of the largest) the "
            "inflation that makes the median squared whitened error that of chi2(1), given "
            "ORB's own covariance, divides the information sent (never stated better than "
            "ORB's); a direction the geometry cannot resolve stays near rest and comes out with "
            "its error. Kinds with fewer than lost.velocity_frames samples are dropped (left to "
            "the prior); icp.information_scale is used until any kind has them "
            "(depth_icp.hpp).",
            [](O& o) -> bool& { return o.depth_fallback.calibrate; })
      .flag("loop.enabled",
            "Loop closure: place recognition of each new keyframe against the older ones (bag of "
            "ORB words), geometric verification (PnP-RANSAC with depth), a LoopClosure "
            "measurement for the estimator.",
            [](O& o) -> bool& { return o.loop; })
      .optional_path("loop.vocabulary",
                     "Vocabulary file (default: the shipped vocabulary/orb_vocabulary.bin next "
                     "to the plugin).",
                     [](O& o) -> std::optional<std::string>& { return o.vocabulary; })
      .integer("loop.min_inliers", "", 6, 100000,
               "PnP inliers a loop needs (true loops on the simulator: 40-700, 10th percentile "
               "78; pixel-identical doors: 40-73).",
               [](O& o) -> int& { return o.loop_detector.min_inliers; })
      .number("loop.min_gap_s", "s", 0, 1e9,
              "Keyframes closer in time than this are never loop candidates.",
              [](O& o) -> double& { return o.loop_detector.min_gap_s; })
      .number("loop.min_score_ratio", "", 0, 10,
              "A candidate's word score must reach this share of the query's best covisible one.",
              [](O& o) -> double& { return o.loop_detector.min_score_ratio; })
      .flag("loop.wifi_gate",
            "Reject a verified loop whose two keyframes' WiFi fixes (PoseFix of another sensor, "
            "the nearest within loop.wifi_max_dt_s) disagree: the position difference left after "
            "the loop's own offset has a squared Mahalanobis distance above loop.wifi_chi2 under "
            "the sum of the two fixes' covariances. A keyframe without a fix is not gated (so "
            "without WiFi the plugin is vision-only).",
            [](O& o) -> bool& { return o.loop_gate.wifi_gate; })
      .number("loop.wifi_chi2", "", 0, 1e12,
              "Gate of loop.wifi_gate: 9.21 is the 99 % quantile of χ² with 2 degrees of "
              "freedom, so a true loop is rejected 1 time in 100 when the fixes' covariances are "
              "right.",
              [](O& o) -> double& { return o.loop_gate.wifi_chi2; })
      .number("loop.wifi_max_dt_s", "s", 0, 1e9,
              "A keyframe's WiFi fix is the nearest in time within this.",
              [](O& o) -> double& { return o.loop_gate.max_dt_s; })
      .optional_text("loop.wifi_stream",
                     "Stream of WiFi scans (add it to inputs) whose fingerprints also gate "
                     "loops: a verified loop is rejected when the scans nearest its two "
                     "keyframes (within loop.wifi_max_dt_s) differ by more than "
                     "loop.fingerprint_max_db RMS over their strongest APs: places too near for "
                     "the position fixes to tell apart are not too near for their radio.",
                     [](O& o) -> std::optional<std::string>& { return o.wifi_stream; })
      .number("loop.fingerprint_max_db", "dB", 0, 1e6,
              "Gate of loop.wifi_stream: the largest RMS difference still called one place. "
              "With loop.truth_stream, loop.fingerprint_db_true_max / _false_min in metrics "
              "say where a run's true and false loops fell (the README's figures).",
              [](O& o) -> double& { return o.loop_gate.fingerprint_max_db; })
      .integer("loop.fingerprint_top_k", "APs", 1, 100000,
               "The strongest APs of each scan that are compared.",
               [](O& o) -> int& { return o.loop_gate.fingerprint_top_k; })
      .number("loop.fingerprint_floor_dbm", "dBm", -200, 0,
              "An AP one scan did not hear counts at this level (and no reading below it).",
              [](O& o) -> double& { return o.loop_gate.fingerprint_floor_dbm; })
      .optional_text("loop.truth_stream",
                     "Stream of held-out ground truth (add it to inputs), used ONLY to score "
                     "loops into metrics: a loop is true when its keyframes' true positions are "
                     "within loop.true_radius_m (loop.{accepted,rejected}_{true,false}).",
                     [](O& o) -> std::optional<std::string>& { return o.truth_stream; })
      .number("loop.true_radius_m", "m", 0, 1e9, "See loop.truth_stream.",
              [](O& o) -> double& { return o.true_radius_m; })
      .choice("self_test", {"none", "pose", "ba"},
              "Run a solver check on a synthetic scene at start and report it in metrics (pose: "
              "motion-only BA and PnP-RANSAC; ba: bundle adjustment of a toy scene).",
              [](O& o) -> std::string& { return o.self_test; });
  return b;
}

}  // namespace

Schema vision_orb_schema() { return binding().schema(); }

VisionOrbOptions read_vision_orb_options(const Config& c) {
  VisionOrbOptions o = binding().read(c);
  o.tracker.ba.bf = o.tracker.pose.bf;
  o.tracker.depth.edge_radius_px = o.depth_edge_radius_px;
  o.tracker.background_ba = o.ba_mode == "background";
  o.tracker.seed = c.seed();
  o.loop_gate.fingerprints = o.wifi_stream && !o.wifi_stream->empty();
  return o;
}

}  // namespace wisp::vision
