// The EKF baseline (Menegatti et al. 2009, range-only SLAM with a wireless sensor network):
// state [x, y, θ, ap_1.x, ap_1.y, …], odometry prediction, RSSI updates through the same
// residual functor the graph backend optimises, least-squares trilateration for new APs, the
// odometry-bounded RSSI pre-filter, Joseph-form updates and Mahalanobis gating.
#include <ceres/jet.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <map>

#include "ekf_filter.hpp"
#include "ekf_options.hpp"
#include "rssi_prefilter.hpp"
#include "wisp/error.hpp"
#include "wisp/estimator.hpp"
#include "wisp/landmark_init.hpp"
#include "wisp/landmark_map.hpp"
#include "wisp/residuals/pose_fix2.hpp"
#include "wisp/residuals/range.hpp"
#include "wisp/residuals/rssi.hpp"
#include "wisp/residuals/whitening.hpp"

namespace wisp::ekf {
namespace {

// Evaluates a residual functor with Jets over a local parameter vector and returns the
// residual and its Jacobian. `blocks` are the functor's parameter pointers into `local`.
template <int kLocal, int kRes, typename Eval>
void linearise(const Eigen::Matrix<double, kLocal, 1>& local, const Eval& eval,
               Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  using Jet = ceres::Jet<double, kLocal>;
  Jet v[kLocal];
  for (int i = 0; i < kLocal; ++i) v[i] = Jet(local(i), i);
  Jet out[kRes];
  eval(v, out);
  r->resize(kRes);
  J->resize(kRes, kLocal);
  for (int i = 0; i < kRes; ++i) {
    (*r)(i) = out[i].a;
    J->row(i) = out[i].v.transpose();
  }
}

double chi2_quantile(double probability, int dof) {
  return boost::math::quantile(boost::math::chi_squared(dof), probability);
}

}  // namespace

class EkfEstimator : public Estimator {
 public:
  static Schema schema() { return ekf_schema(); }

  explicit EkfEstimator(const Config& c) : EkfEstimator(c, read_ekf_options(c)) {}

  EkfEstimator(const Config& c, const EkfOptions& o)
      : sigma0_xy_(o.initial_sigma_xy_m),
        sigma0_th_(o.initial_sigma_theta_rad),
        q_xy_(o.process_sigma_xy_m),
        q_th_(o.process_sigma_theta_rad),
        estimate_p0_(o.estimate_p0),
        p0_sigma_(o.p0_prior_sigma_db),
        gate_p_(o.gate_probability),
        prefilter_on_(o.prefilter),
        prefilter_(PathLoss{}, 0) {
    model_ = o.path_loss;
    min_distance_ = o.min_distance_m;
    height_ = o.ap_height_m;
    init_.dim = 2;
    init_.min_observations = o.landmark_min_observations;
    init_.min_baseline_m = o.landmark_min_baseline_m;
    init_.min_spread_m = o.landmark_min_spread_m;
    init_.max_dop = o.landmark_max_init_dop;
    init_.max_buffered = 0;
    init_.path_loss = model_;
    init_.min_distance_m = min_distance_;
    init_.height_m = height_;
    prefilter_ = RssiPrefilter(model_, o.prefilter_slack_m);
    read_known_landmarks(c, o);
  }

  // A measurement older than the filter's time (a late WiFi scan of a live link) updates the
  // current state, but is evaluated at the robot pose of its own time: the current pose less
  // the motion the filter's trajectory made since (a 2 s old fix would otherwise pull the
  // robot back 2 s of travel). The covariance is the current one. Counted as
  // `late_measurements`.
  void add(const Measurement& m) override {
    const double t = measurement_time(m);
    if (started_ && t < t_ && !trajectory_.empty()) {
      ++late_;
      const Pose2 then = nearest_in_time(trajectory_, t)->pose.to_pose2();
      const Pose2 now = filter_.robot();
      late_offset_ = Eigen::Vector3d(now.x - then.x, now.y - then.y,
                                     wrap_angle(now.theta - then.theta));
    }
    std::visit([this](const auto& v) { on(v); }, m);
    late_offset_.setZero();
  }

  // One trajectory entry per time: the filter's pose after every measurement of that time (a
  // scan right after the odometry of its time updates the entry the odometry made).
  void update() override {
    if (!started_) return;
    const StampedPose now{t_, Pose3::from_pose2(filter_.robot())};
    if (!trajectory_.empty() && t_ <= trajectory_.back().t)
      trajectory_.back().pose = now.pose;
    else
      trajectory_.push_back(now);
  }

  std::optional<StampedPose> latest_pose() const override {
    if (!started_) return std::nullopt;
    return StampedPose{t_, Pose3::from_pose2(filter_.robot())};
  }

  std::optional<Pose3> pose_at(double t) const override {
    if (trajectory_.empty()) return latest_pose() ? std::optional<Pose3>(latest_pose()->pose)
                                                  : std::nullopt;
    return nearest_in_time(trajectory_, t)->pose;
  }

  Trajectory trajectory() const override { return trajectory_; }

  std::vector<LandmarkEstimate> landmarks() const override {
    std::vector<LandmarkEstimate> out;
    for (const auto& [id, lm] : landmarks_) {
      if (lm.index < 0 && !lm.fixed) continue;
      LandmarkEstimate e;
      e.id = id;
      e.covariance.setZero();
      if (lm.fixed) {
        e.position = Eigen::Vector3d(lm.position.x(), lm.position.y(), lm.rssi ? height_ : 0.0);
        if (lm.rssi) {
          e.p0_dbm = lm.p0_dbm;
          e.eta = model_.eta;
        }
      } else {
        const int i = lm.index;
        e.position =
            Eigen::Vector3d(filter_.x()(i), filter_.x()(i + 1), lm.rssi ? height_ : 0.0);
        e.covariance.topLeftCorner<2, 2>() = filter_.P().block<2, 2>(i, i);
        if (lm.rssi) {
          e.p0_dbm = estimate_p0_ && lm.has_p0_state ? filter_.x()(i + 2) : lm.p0_dbm;
          e.eta = model_.eta;
        }
      }
      e.observations = lm.observations;
      out.push_back(e);
    }
    return out;
  }

  /// Information of the robot's position and heading: 1 / the largest eigenvalue of its
  /// marginal covariance.
  double smallest_eigenvalue() const override {
    if (!started_) return std::numeric_limits<double>::quiet_NaN();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(filter_.P().topLeftCorner<3, 3>());
    return 1.0 / eig.eigenvalues().maxCoeff();
  }

  Metrics metrics() const override {
    Metrics m{{"state_size", static_cast<double>(filter_.size())},
              {"predictions", static_cast<double>(predictions_)},
              {"prefilter_clamped", static_cast<double>(prefilter_.clamped())},
              {"loop_closures_ignored", static_cast<double>(loops_ignored_)},
              {"model_measurements_ignored", static_cast<double>(models_ignored_)},
              {"late_measurements", static_cast<double>(late_)}};
    size_t initialised = 0, fixed = 0;
    for (const auto& [id, lm] : landmarks_) {
      initialised += lm.index >= 0 || lm.fixed;
      fixed += lm.fixed;
    }
    m["landmarks"] = static_cast<double>(initialised);
    m["landmarks_fixed"] = static_cast<double>(fixed);
    // The robot's current marginal covariance [x, y, θ] (m², m·rad, rad²): what a consistency
    // check (NEES) needs; in metrics.json it is the one at the end of the run.
    if (started_) {
      const Eigen::Matrix3d& P = filter_.P().topLeftCorner<3, 3>();
      const char* names[3] = {"x", "y", "theta"};
      for (int r = 0; r < 3; ++r)
        for (int c2 = r; c2 < 3; ++c2)
          m[std::string("robot_cov.") + names[r] + "_" + names[c2]] = P(r, c2);
    }
    m["landmarks_pending"] = static_cast<double>(landmarks_.size() - initialised);
    for (const auto& [key, n] : counts_) m[key] = static_cast<double>(n);
    return m;
  }

 private:
  struct Landmark {
    int index = -1;  // first state index, -1 while buffering (and for a fixed known landmark)
    bool rssi = false;
    bool fixed = false;          // known and held fixed: not in the state
    bool has_p0_state = false;   // its block carries P(d0)
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  // fixed landmarks only
    double p0_dbm = 0;           // P(d0) when not in the state
    int observations = 0;
    std::vector<BufferedReading> pending;
  };

  // map.landmarks: known landmarks, fixed (map.sigma_m 0) or in the state with that prior.
  void read_known_landmarks(const Config& c, const EkfOptions& o) {
    known_sigma_ = o.map_sigma_m;
    for (const Config& item : c.items("map.landmarks")) {
      const ConfigNode* n = item.node();
      if (!n || !n->is_map())
        throw ConfigError(item.where().str() + ": " + item.path() +
                          ": expected a map {id: ..., position: [x, y], p0_dbm: ...}");
      for (const auto& [key, value] : n->entries)
        if (key != "id" && key != "position" && key != "p0_dbm")
          throw ConfigError(value.location.str() + ": " + item.path() + "." + key +
                            ": unknown key; a known landmark has id, position and p0_dbm");
      if (!item.has("id")) item.fail("id", "missing: every known landmark needs an id");
      if (!item.has("position")) item.fail("position", "missing: expected [x, y] in metres");
      const std::string id = item.get_string("id");
      const std::vector<double> p = item.get_doubles("position");
      if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1]))
        item.fail("position", "expected [x, y] (two finite numbers), found " +
                                  std::to_string(p.size()) + " numbers");
      if (landmarks_.count(id)) item.fail("id", "landmark '" + id + "' is listed twice");
      Landmark& lm = landmarks_[id];
      lm.p0_dbm = item.has("p0_dbm") ? item.get_double("p0_dbm") : model_.p0_dbm;
      lm.position = Eigen::Vector2d(p[0], p[1]);
      lm.fixed = true;  // until start(): then in the state when map.sigma_m > 0
    }
    if (!o.map_file) return;
    for (const LandmarkEstimate& k : read_landmark_map(*o.map_file)) {
      if (landmarks_.count(k.id))
        c.fail("map.file", "landmark '" + k.id + "' is both in map.landmarks and in the file");
      Landmark& lm = landmarks_[k.id];
      lm.p0_dbm = std::isfinite(k.p0_dbm) ? k.p0_dbm : model_.p0_dbm;
      lm.position = k.position.head<2>();
      lm.fixed = true;
    }
  }

  // Known landmarks with a position prior enter the state once the robot exists.
  void add_known_to_state() {
    if (!(known_sigma_ > 0)) return;
    for (auto& [id, lm] : landmarks_) {
      if (!lm.fixed) continue;
      Eigen::VectorXd value = lm.position;
      const Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2, 3);
      const Eigen::MatrixXd cov = Eigen::MatrixXd::Identity(2, 2) * known_sigma_ * known_sigma_;
      lm.index = filter_.augment(value, g, cov);
      lm.fixed = false;
    }
  }

  /// The robot's [x y θ] a measurement is evaluated at: the current state, or for a late one
  /// the state of its time (see add()).
  Eigen::Vector3d robot() const {
    Eigen::Vector3d r = filter_.x().head<3>();
    if (late_offset_.isZero(0)) return r;  // on time: the state as it is, bit for bit
    r -= late_offset_;
    r.z() = wrap_angle(r.z());
    return r;
  }

  void start(double t, const Pose2& pose, double sxy, double sth) {
    filter_.reset(pose, sxy, sth);
    t_ = t;
    started_ = true;
    add_known_to_state();
  }

  // Without odometry the robot moves by a random walk between measurements.
  void advance(double t) {
    if (!started_) start(t, Pose2(), sigma0_xy_, sigma0_th_);
    if (!has_odometry_ && t > t_) {
      const double dt = t - t_;
      filter_.inflate_robot(
          Eigen::Vector3d(q_xy_ * q_xy_ * dt, q_xy_ * q_xy_ * dt, q_th_ * q_th_ * dt).asDiagonal());
    }
    t_ = std::max(t_, t);
  }

  void count(const std::string& type, Filter::Outcome o) {
    static const char* names[] = {"applied", "gated", "failed"};
    ++counts_["updates." + type + "." + names[static_cast<int>(o)]];
  }

  double gate(int dof) const { return gate_p_ >= 1.0 ? 0.0 : chi2_quantile(gate_p_, dof); }

  void on(const RelativePose& m) {
    if (!started_) start(m.t_from, Pose2(), sigma0_xy_, sigma0_th_);
    has_odometry_ = true;
    const Pose2 d = m.delta.to_pose2();
    filter_.predict(d, planar_block(m.covariance));
    prefilter_.moved(std::hypot(d.x, d.y));
    t_ = std::max(t_, m.t_to);
    ++predictions_;
  }

  void on(const PoseFix& m) {
    const Eigen::Matrix3d info = planar_block(m.information);
    const Pose2 fix = m.pose.to_pose2();
    if (!started_) {
      // Start at the fix; components it leaves free start wide open.
      const double sxy = info(0, 0) > 0 ? 1.0 / std::sqrt(info(0, 0)) : 1e3;
      const double sth = info(2, 2) > 0 ? 1.0 / std::sqrt(info(2, 2)) : M_PI;
      start(m.t, fix, sxy, sth);
      return;
    }
    advance(m.t);
    const PoseFix2Residual f(fix, sqrt_information<3>(info));
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    const Eigen::Vector3d local = robot();
    linearise<3, 3>(local, [&](const auto* v, auto* out) { f(v, out); }, &r, &J);
    const int dof = (info.diagonal().array() > 0).count();
    count("pose_fix", filter_.update(r, J, {0, 1, 2}, gate(std::max(dof, 1))));
  }

  void on(const Range& m) {
    advance(m.t);
    Landmark& lm = landmarks_[m.landmark_id];
    ++lm.observations;
    const RangeResidual<2> f(m.range_m, m.sigma_m);
    if (lm.fixed) {
      Eigen::Matrix<double, 5, 1> local;
      local << robot(), lm.position;
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      linearise<5, 1>(local, [&](const auto* v, auto* out) { f(v, v + 3, out); }, &r, &J);
      const Eigen::MatrixXd Jr = J.leftCols(3);
      count("range", filter_.update(r, Jr, {0, 1, 2}, gate(1)));
      return;
    }
    if (lm.index < 0) {
      buffer(lm, m.range_m, m.sigma_m, false);
      return;
    }
    Eigen::Matrix<double, 5, 1> local;
    local << robot(), filter_.x().segment<2>(lm.index);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    linearise<5, 1>(local, [&](const auto* v, auto* out) { f(v, v + 3, out); }, &r, &J);
    count("range", filter_.update(r, J, {0, 1, 2, lm.index, lm.index + 1}, gate(1)));
  }

  void on(const Rssi& m) {
    advance(m.t);
    Landmark& lm = landmarks_[m.ap_id];
    lm.rssi = true;
    ++lm.observations;
    const double rssi = prefilter_on_ ? prefilter_.filter(m.ap_id, m.rssi_dbm) : m.rssi_dbm;
    const RssiResidual<2> f(rssi, m.sigma_db, model_.d0_m, min_distance_, height_);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    if (lm.fixed || (lm.index >= 0 && !lm.has_p0_state)) {
      // P(d0) held at its value: the AP's own (known map) or the global model's.
      const bool in_state = !lm.fixed;
      Eigen::Matrix<double, 5, 1> local;
      local << robot(),
          in_state ? Eigen::Vector2d(filter_.x().segment<2>(lm.index)) : lm.position;
      linearise<5, 1>(local, [&](const auto* v, auto* out) {
        using T = std::decay_t<decltype(v[0])>;
        const T pl[2] = {T(lm.p0_dbm), T(model_.eta)};
        f(v, v + 3, pl, out);
      }, &r, &J);
      if (in_state) {
        count("rssi", filter_.update(r, J, {0, 1, 2, lm.index, lm.index + 1}, gate(1)));
      } else {
        const Eigen::MatrixXd Jr = J.leftCols(3);
        count("rssi", filter_.update(r, Jr, {0, 1, 2}, gate(1)));
      }
      return;
    }
    if (lm.index < 0) {
      buffer(lm, rssi, m.sigma_db, true);
      return;
    }
    // P(d0) in the state: [x y θ | l.x l.y P(d0) | η (constant)].
    const int i = lm.index;
    Eigen::Matrix<double, 7, 1> local;
    local << robot(), filter_.x().segment<3>(i), model_.eta;
    linearise<7, 1>(local, [&](const auto* v, auto* out) {
      using T = std::decay_t<decltype(v[0])>;
      const T pl[2] = {v[5], v[6]};
      f(v, v + 3, pl, out);
    }, &r, &J);
    // η is a constant: drop its column.
    const Eigen::MatrixXd Jk = J.leftCols(6);
    count("rssi", filter_.update(r, Jk, {0, 1, 2, i, i + 1, i + 2}, gate(1)));
  }

  void on(const LoopClosure&) { ++loops_ignored_; }

  // A plugin's measurement type on the current pose: h(x) and H from the model, through the
  // planar state [x y θ]. A filter holds one pose, so models of two poses are not used.
  void on(const ModelMeasurement& m) {
    if (!m.model || m.model->pose_count() != 1 || m.times.size() != 1 ||
        !std::isfinite(m.times[0])) {
      ++models_ignored_;
      return;
    }
    advance(m.times[0]);
    const int n = m.model->residual_size();
    double pose[7], conversion[21];
    const Eigen::Vector3d at = robot();
    planar_pose_numbers(at.data(), pose, conversion);
    Eigen::VectorXd r(n);
    Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> J(n, 7);
    const double* poses[] = {pose};
    double* jacobians[] = {J.data()};
    if (!m.model->evaluate(poses, r.data(), jacobians) || !r.allFinite() || !J.allFinite()) {
      count(m.model->type(), Filter::Outcome::kFailed);
      return;
    }
    const Eigen::MatrixXd H =
        J * Eigen::Map<const Eigen::Matrix<double, 7, 3, Eigen::RowMajor>>(conversion);
    count(m.model->type(), filter_.update(r, H, {0, 1, 2}, gate(n)));
  }

  // Buffers a reading of an unknown landmark, and adds the landmark to the state once the
  // readings fix it by trilateration (the trilateration covariance grows the state).
  void buffer(Landmark& lm, double value, double sigma, bool rssi) {
    const Pose2 robot = filter_.robot();
    lm.pending.push_back({Eigen::Vector3d(robot.x, robot.y, 0.0), value, sigma});
    const auto init = initialise_landmark(lm.pending, rssi, init_);
    if (!init) return;
    const Eigen::Matrix2d cov = init->forced ? Eigen::Matrix2d(Eigen::Matrix2d::Identity() * 4.0)
                                             : Eigen::Matrix2d(init->covariance.topLeftCorner<2, 2>());
    const int m = rssi && estimate_p0_ ? 3 : 2;
    const Eigen::Vector2d offset_world = init->position.head<2>() - Eigen::Vector2d(robot.x, robot.y);
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(m, 3);
    g(0, 0) = g(1, 1) = 1.0;
    g(0, 2) = -offset_world.y();  // ∂(R(θ)·o)/∂θ = [-s -c; c -s]·o = perp(R·o)
    g(1, 2) = offset_world.x();
    Eigen::VectorXd value_vec(m);
    Eigen::MatrixXd cov_self = Eigen::MatrixXd::Zero(m, m);
    value_vec.head<2>() = init->position.head<2>();
    cov_self.topLeftCorner<2, 2>() = cov;
    if (m == 3) {
      value_vec(2) = model_.p0_dbm;
      cov_self(2, 2) = p0_sigma_ * p0_sigma_;
    }
    lm.index = filter_.augment(value_vec, g, cov_self);
    lm.has_p0_state = m == 3;
    lm.p0_dbm = model_.p0_dbm;
    lm.pending.clear();
    ++counts_[std::string("landmarks_initialised.") + (rssi ? "rssi" : "range")];
  }

  double sigma0_xy_, sigma0_th_, q_xy_, q_th_;
  bool estimate_p0_;
  double p0_sigma_, gate_p_;
  bool prefilter_on_;
  RssiPrefilter prefilter_;
  PathLoss model_;
  double min_distance_, height_;
  LandmarkInitOptions init_;
  double known_sigma_ = 0;

  Filter filter_;
  bool started_ = false, has_odometry_ = false;
  double t_ = 0;
  std::map<std::string, Landmark> landmarks_;
  Trajectory trajectory_;
  size_t predictions_ = 0, loops_ignored_ = 0, models_ignored_ = 0, late_ = 0;
  Eigen::Vector3d late_offset_ = Eigen::Vector3d::Zero();
  std::map<std::string, size_t> counts_;
};

}  // namespace wisp::ekf

WISP_PLUGIN(wisp::ekf::EkfEstimator, wisp::PluginKind::kEstimator, "ekf", "0.1.0",
            "EKF SLAM baseline (range-only, Menegatti et al. 2009) on the shared residual models")
