// vision_orb: ORB RGB-D visual SLAM front end. Tracks every `RgbdFrame` against a local map of
// keyframes and emits the camera's motion as `RelativePose` measurements (frame to frame, or
// keyframe to keyframe, with the covariance of the pose optimisation), a `HealthReport` per
// frame (smallest eigenvalue of JᵀJ of the pose optimisation: 0 when lost) and the tracking
// state counts in metrics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <tuple>
#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "depth_fallback.hpp"
#include "guess_error.hpp"
#include "lost_stretch_score.hpp"
#include "loop_detector.hpp"
#include "loop_gate.hpp"
#include "motion_error.hpp"
#include "self_test.hpp"
#include "tracker.hpp"
#include "vision_orb_options.hpp"
#include "wisp/evaluators/loop_truth_score.hpp"
#include "wisp/evaluators/planar_truth.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/sensor.hpp"

namespace wisp::vision {
namespace {

double median_of(std::vector<double> v) { return v.empty() ? 0 : median_in_place(v); }
double p90_of(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, v.size() * 9 / 10)];
}

Pose3 to_pose3(const Eigen::Isometry3d& T) { return Pose3::from_isometry(T); }

// Truth samples answer for times this close to their own (scoring only).
constexpr double kTruthMaxDtS = 0.1;

}  // namespace

class VisionOrbSensor : public Sensor {
 public:
  static Schema schema() { return vision_orb_schema(); }

  explicit VisionOrbSensor(const Config& c) : VisionOrbSensor(c, read_vision_orb_options(c)) {}

  VisionOrbSensor(const Config& c, const VisionOrbOptions& o)
      : log_(c.log()), opts_(tracker_options(c, o)), tracker_(opts_, log_),
        depth_(o.depth_fallback, static_cast<size_t>(o.tracker.lost_velocity_frames)),
        loop_gate_(o.loop_gate), loop_score_(o.true_radius_m) {
    T_bc_ = body_from_camera(c, o);
    if (o.loop) {
      vocabulary_ = std::make_unique<Vocabulary>(load_default_vocabulary(o.vocabulary.value_or("")));
      LoopDetectorOptions lo = o.loop_detector;
      lo.level_scales = tracker_.extractor().scales();
      lo.optimiser.bf = opts_.pose.bf;
      loops_ = std::make_unique<LoopDetector>(*vocabulary_, lo, c.seed());
      if (o.loop_gate.fingerprints) wifi_stream_ = *o.wifi_stream;
      if (o.truth_stream) truth_stream_ = *o.truth_stream;
    }
    emit_frames_ = o.emit != "keyframes";
    emit_keyframes_ = o.emit != "frames";
    cov_scale_ = o.covariance_scale;
    min_var_m_ = std::pow(o.min_sigma_m, 2);
    min_var_rad_ = std::pow(o.min_sigma_rad, 2);
    lost_var_m_ = std::pow(o.lost_sigma_m, 2);
    lost_var_rad_ = std::pow(o.lost_sigma_rad, 2);
    lost_growth_ = o.lost_growth == "random_walk";
    lost_from_tracking_ = o.lost_from_tracking;
    unconfirmed_floor_ = o.lost_unconfirmed_floor;
    guess_error_ = GuessError(static_cast<size_t>(o.tracker.lost_velocity_frames));
    if (o.self_test == "pose") self_test_ = self_test_pose(c.seed());
    if (o.self_test == "ba") self_test_ = self_test_ba(c.seed());
  }

  bool accepts(const Sample& s) const override {
    return s.as<RgbdFrame>() != nullptr ||
           (!truth_stream_.empty() && s.stream == truth_stream_ && s.as<GroundTruthSample>()) ||
           (!wifi_stream_.empty() && s.stream == wifi_stream_ && s.as<WifiScan>());
  }

  void process(const Sample& s, const Estimator& estimator, SensorOutput& out) override {
    if (const auto* gt = s.as<GroundTruthSample>()) {
      truth_.add(s.t, gt->pose);
      return;
    }
    if (const auto* scan = s.as<WifiScan>()) {
      loop_gate_.add_scan(s.t, *scan);
      return;
    }
    const RgbdFrame& f = *s.as<RgbdFrame>();
    ++frames_;
    cv::Mat gray, depth;
    const std::string problem = convert(f, gray, depth);
    const TrackResult r =
        problem.empty() ? track_frame(s.t, f, gray, depth, estimator) : skip_frame(s.t, problem);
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
    // Two tracked frames in a row: ICP's information measured against ORB's motion.
    if (depth_.calibrating() && !lost && lost_run_ == 0 && last_t_ && problem.empty() &&
        depth_.has_previous())
      depth_.calibrate(depth, intrinsics(f), last_T_.inverse() * r.T_wc, covariance(r.pose, false));
    lost_run_ = lost ? lost_run_ + 1 : 0;
    if (!lost) lost_score_.end();
    if (!lost) last_good_ = std::pair{s.t, r.T_wc};
    if (lost_run_ == 1) start_lost_stretch();
    // With the depth fallback a lost frame's motion is ICP's (or the guess when ICP fails),
    // chained from the last frame's pose, instead of the tracker's constant-velocity pose.
    const bool depth_carried = depth_.enabled() && r.state == TrackState::kLost && !r.reinitialised;
    std::optional<DepthIcpResult> icp;
    if (depth_carried && last_t_ && depth_.has_previous())
      icp = depth_.motion(depth, intrinsics(f), last_delta_c_, covariance(PoseResult{}, true).inverse());
    if (lost && guess_confirmed_) {
      guess_confirmed_ = icp && motion_kept(*icp);
      if (!guess_confirmed_) unconfirmed_from_ = lost_run_;
    }
    if (lost && lost_growth_estimated_) ++(guess_confirmed_ ? lost_kept_ : lost_unconfirmed_);
    if (problem.empty()) depth_.remember(depth);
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

  // A frame that cannot be decoded: the tracker skips it, the guess's record breaks.
  TrackResult skip_frame(double t, const std::string& problem) {
    ++bad_frames_;
    last_problem_ = problem;
    const TrackResult r = tracker_.skip(t);
    guess_error_.add_break();
    return r;
  }

  // A decoded frame tracked (re-anchored on the estimator when a new segment is due), its
  // timing recorded.
  TrackResult track_frame(double t, const RgbdFrame& f, const cv::Mat& gray, const cv::Mat& depth,
                          const Estimator& estimator) {
    std::optional<Eigen::Isometry3d> anchor;
    if (tracker_.reinit_due()) anchor = reanchor(estimator, t);
    const std::optional<Eigen::Isometry3d> guess = tracker_.lost_guess();
    const TrackResult r = tracker_.track(t, gray, depth, intrinsics(f), anchor ? &*anchor : nullptr);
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
    live_stages::mark(t, live_stages::kTrackingMs, r.timing.orb_ms + r.timing.track_ms);
    live_stages::mark(t, live_stages::kMappingMs, r.timing.mapping_ms);
    live_stages::mark(t, live_stages::kKeyframe, r.keyframe ? 1 : 0);
    return r;
  }

  // The first lost frame: the guess is the tracker's mean motion of its last frames, its
  // spread what the tracked frames so far say it is.
  void start_lost_stretch() {
    last_delta_c_ = tracker_.velocity();
    lost_growth_estimated_ = lost_from_tracking_ && guess_error_.ready();
    if (lost_growth_estimated_) {
      guess_growth_ = guess_error_.growth(true);
      guess_growth_mean_ = guess_error_.growth(false);
    }
    guess_confirmed_ = true;
    depth_.start_stretch();
  }

  void observe(const std::string&, const Measurement& m) override {
    const auto* fix = std::get_if<PoseFix>(&m);
    if (!fix || !loops_) return;
    // The fix's position block: information over [x, y] (WiFi fixes leave the rest free).
    const Eigen::Matrix2d info = fix->information.topLeftCorner<2, 2>();
    if (!(info.determinant() > 0)) return;
    loop_gate_.add_fix(fix->t, fix->pose.t.head<2>(), info.inverse());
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
      loop_gate_.put_metrics(m);
      m["loop.detect_ms_median"] = median_of(loop_ms_);
      if (!truth_stream_.empty()) {
        loop_score_.put_metrics(truth_, "loop.", m);
        // Lost stretches of at least lost.velocity_frames frames against the truth.
        const auto scored =
            lost_score_.score([&](double t) { return truth_.pose_at(t); }, opts_.lost_velocity_frames);
        if (!scored.nees.empty()) {
          m["lost.stretches_scored"] = static_cast<double>(scored.nees.size());
          m["lost.stretch_nees_min"] = *std::min_element(scored.nees.begin(), scored.nees.end());
          m["lost.stretch_nees_max"] = *std::max_element(scored.nees.begin(), scored.nees.end());
          m["lost.stretch_error_max_m"] = *std::max_element(scored.errors_m.begin(), scored.errors_m.end());
        }
      }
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
    if (depth_.enabled()) depth_.put_metrics(m);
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
  // The tracker's options with the depth camera's calibration, checked against `c`'s keys.
  static TrackerOptions tracker_options(const Config& c, const VisionOrbOptions& vo) {
    TrackerOptions o = vo.tracker;
    if (vo.depth_intrinsics) {
      const std::vector<double>& k = *vo.depth_intrinsics;
      if (k.size() != 4) c.fail("depth.intrinsics", "expected [fx, fy, cx, cy]");
      o.depth.depth_intrinsics = {k[0], k[1], k[2], k[3], 0, 0};
    }
    const std::vector<double>& e = vo.depth_extrinsic;
    if (e.size() != 6) c.fail("depth.extrinsic", "expected [tx, ty, tz, rx, ry, rz]");
    const Eigen::Vector3d rv(e[3], e[4], e[5]);
    o.depth.colour_from_depth.translation() = Eigen::Vector3d(e[0], e[1], e[2]);
    if (rv.norm() > 0) o.depth.colour_from_depth.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
    return o;
  }

  static Eigen::Isometry3d body_from_camera(const Config& c, const VisionOrbOptions& o) {
    const std::vector<double>& e = o.body_from_camera;
    if (e.size() != 6) c.fail("camera.body_from_camera", "expected [tx, ty, tz, rx, ry, rz]");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(e[0], e[1], e[2]);
    const Eigen::Vector3d rv(e[3], e[4], e[5]);
    if (rv.norm() > 0) T.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
    if (o.optical_forward) {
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
    if (icp) cov = (depth_.information(*icp) + cov.inverse()).inverse();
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
    const auto a = truth_.position_at(*last_t_), b = truth_.position_at(t);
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
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(depth_.information(icp));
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
    return dof == 0 || d2 <= kChi2Quantile99[dof];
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
      // Where b should be seen from a: a's heading from the estimator (WiFi has none).
      const auto pa = loop_gate_.checks_fixes() ? estimator.pose_at(a.frame.t) : std::nullopt;
      const Eigen::Vector2d offset =
          pa ? Eigen::Vector2d((pa->q * delta.t).head<2>()) : Eigen::Vector2d::Zero();
      const LoopVerdict verdict =
          loop_gate_.check(a.frame.t, q.frame.t, offset, delta_cov.topLeftCorner<2, 2>());
      if (verdict.fingerprint_db)
        loop_score_.add_fingerprint_distance(a.frame.t, q.frame.t, *verdict.fingerprint_db);
      if (!verdict.accepted()) {
        loop_score_.add_decision(a.frame.t, q.frame.t, false);
        continue;
      }
      ++loops_accepted_;
      loop_score_.add_decision(a.frame.t, q.frame.t, true);
      LoopClosure lc;
      lc.t_a = a.frame.t;
      lc.t_b = q.frame.t;
      lc.relative = delta;
      lc.covariance = delta_cov;
      out.measurements.push_back(lc);
      break;  // the best verified loop is enough; more would double-count the same evidence
    }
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
      const double k = lost_growth_ ? std::max(1, lost_run_) : 1;
      Vector6d d;
      d << lost_var_m_, lost_var_m_, lost_var_m_, lost_var_rad_, lost_var_rad_, lost_var_rad_;
      if (!lost_growth_estimated_) return (k * d).asDiagonal();
      Vector6d v = (guess_confirmed_ ? guess_growth_ : guess_growth_mean_).frame_variance(std::max(1, lost_run_));
      // The mean spread holds the motion changes the tracked frames saw; one they did not
      // (a set-off after a turn, early in a run) is bounded by the hand-set dynamics only,
      // counted from the frame the motion was no longer confirmed.
      const double ku = lost_growth_ ? std::max(1, lost_run_ - unconfirmed_from_ + 1) : 1;
      if (!guess_confirmed_ && unconfirmed_floor_) v = v.cwiseMax(ku * d);
      return v.cwiseMax(1e-12).asDiagonal();
    }
    if (p.min_eigenvalue > 1e-9) c = cov_scale_ * p.covariance;
    for (int i = 0; i < 3; ++i) c(i, i) += min_var_m_, c(i + 3, i + 3) += min_var_rad_;
    return c;
  }

  Logger log_;
  TrackerOptions opts_;
  Tracker tracker_;
  // The options' values, set in the constructor (their defaults are VisionOrbOptions').
  bool emit_frames_ = false, emit_keyframes_ = false;
  double cov_scale_ = 0, min_var_m_ = 0, min_var_rad_ = 0, lost_var_m_ = 0, lost_var_rad_ = 0;
  bool lost_growth_ = false;
  bool lost_from_tracking_ = false;
  bool unconfirmed_floor_ = false;
  GuessError guess_error_;
  bool lost_growth_estimated_ = false;  ///< the current lost stretch's variances are estimated
  GuessGrowth guess_growth_, guess_growth_mean_;  ///< robust and mean spreads of the guess
  bool guess_confirmed_ = true;  ///< every frame of this lost stretch kept the guess's motion
  int unconfirmed_from_ = 0;     ///< the lost frame (of lost_run_) that did not
  double lost_kept_ = 0, lost_unconfirmed_ = 0;
  DepthFallback depth_;
  int lost_run_ = 0;  ///< lost frames in a row, this one included
  Metrics self_test_;
  Eigen::Isometry3d T_bc_ = Eigen::Isometry3d::Identity();  ///< camera pose in the body
  std::unique_ptr<Vocabulary> vocabulary_;
  std::unique_ptr<LoopDetector> loops_;
  LoopGate loop_gate_;
  size_t loops_verified_ = 0, loops_accepted_ = 0;
  std::vector<double> loop_ms_;
  std::string truth_stream_;
  PlanarTruth truth_{kTruthMaxDtS, TimeTie::kEarlier};       ///< scoring only
  LostStretchScore lost_score_;                             ///< scoring only
  LoopTruthScore loop_score_;                               ///< scoring only
  std::string wifi_stream_;  ///< the scans the loop gate's fingerprints come from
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
