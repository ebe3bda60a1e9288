// The particle-filter backend (Lim 2009's estimator): particles over the walker's planar pose,
// moved by the measured relative motion (odometry, PDR) or by a human walking model, killed
// when a step crosses a wall of the floor plan, weighed by every observation through the
// residual functors the graph and the EKF use, resampled (low variance) when the effective
// sample size falls. Global localisation starts uniform over the walkable area.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <deque>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iomanip>
#include <map>
#include <thread>

#include "accessibility.hpp"
#include "learned_aps.hpp"
#include "likelihood.hpp"
#include "motion_model.hpp"
#include "particles.hpp"
#include "wall_loss_cache.hpp"
#include "pf_options.hpp"
#include "rank_likelihood.hpp"
#include "rss_gradient.hpp"
#include "wisp/error.hpp"
#include "wisp/estimator.hpp"
#include "wisp/floor_plan.hpp"
#include "wisp/splitmix.hpp"
#include "wisp/walkable_area.hpp"
#include "wisp/landmark_map.hpp"

namespace wisp::pf {
namespace {

constexpr size_t kChunk = 256;  // particles drawn from one random stream

Loss parse_loss(const std::string& s) {
  return s == "none" ? Loss::kNone : s == "huber" ? Loss::kHuber : Loss::kCauchy;
}

}  // namespace

class PfEstimator : public Estimator {
 public:
  static Schema schema() { return pf_schema(); }

  explicit PfEstimator(const Config& c)
      : o_(read_pf_options(c)), seed_(c.seed()), loss_(parse_loss(o_.loss)), learned_(o_, seed_) {
    radio_.d0_m = o_.d0_m;
    radio_.min_distance_m = o_.min_distance_m;
    radio_.ap_height_m = o_.ap_height_m;
    load_floor_plan_of(c);
    if (o_.init == "uniform" && !access_.bounded())
      c.fail("init", "a uniform start needs the walkable area: set floor_plan.file or "
                     "floor_plan.bounds, or init: origin / first_fix");
    if (o_.map_file) load_map(*o_.map_file);
    if (o_.trace_file) trace_path_ = *o_.trace_file;
    if (o_.cloud_file) cloud_path_ = *o_.cloud_file;
    cloud_times_ = o_.cloud_times_s;
    std::sort(cloud_times_.begin(), cloud_times_.end());
  }

  // A measurement older than the filter's time (the newest odometry or observation; a late
  // WiFi scan of a live link) weighs the particles as they are now, each taken back by the
  // motion the odometry made since the measurement's time (past particle sets are not kept; a
  // 2 s old fix would otherwise pull the cloud back 2 s of travel). Counted as
  // `late_measurements`.
  void add(const Measurement& m) override {
    const double t = measurement_time(m);
    const double now = odom_.empty() ? t_ : std::max(t_, odom_.back().t);
    if (started_ && t < now) {
      ++late_;
      late_now_ = now;
      const Pose2 at_t = odometry_at(t), at_now = odom_.empty() ? Pose2() : odom_.back().cum;
      const Pose2 since = at_t.inverse().compose(at_now);  // in the robot frame at t
      // Heading at t: the mean's at the filter's time, turned by the odometry from then to t.
      const double mean_th = trajectory_.empty() ? o_.init_theta_rad
                                                 : trajectory_.back().pose.to_pose2().theta;
      const double th = mean_th + (at_t.theta - odometry_at(t_).theta);
      late_dx_ = std::cos(th) * since.x - std::sin(th) * since.y;
      late_dy_ = std::sin(th) * since.x + std::cos(th) * since.y;
      late_dth_ = since.theta;
    }
    std::visit([this](const auto& v) { on(v); }, m);
    late_dx_ = late_dy_ = late_dth_ = 0;
    late_now_ = std::numeric_limits<double>::quiet_NaN();
  }

  void update() override {
    flush_rssi();
    if (!pending_) return;
    pending_ = false;
    particles_.normalise();
    const std::vector<double> w = particles_.weights();
    const double ess = effective_sample_size(w);
    const PoseSummary s = summarise(particles_, w, o_.radius_mass);
    summary_ = s;
    trajectory_.push_back({t_, Pose3::from_pose2(Pose2(s.mean.x(), s.mean.y(), s.mean.z()))});
    if (std::isnan(converged_at_) && s.radius <= o_.convergence_radius_m) converged_at_ = t_;
    if (!std::isnan(converged_at_)) radii_after_.push_back(s.radius);
    ess_min_ = std::min(ess_min_, ess);
    write_cloud_if_due(w);
    const bool resample = ess < o_.resample_ess_fraction * double(particles_.size());
    trace_.push_back({t_, s.mean, s.radius, ess, resample});
    if (resample) resample_particles(w);
  }

  void finish() override {
    if (!trace_path_.empty()) write_trace();
    if (!cloud_path_.empty()) write_text(cloud_path_, cloud_csv_);
  }

  std::optional<StampedPose> latest_pose() const override {
    if (trajectory_.empty()) return std::nullopt;
    return trajectory_.back();
  }
  std::optional<Pose3> pose_at(double t) const override {
    const StampedPose* p = nearest_in_time(trajectory_, t);
    return p ? std::optional<Pose3>(p->pose) : std::nullopt;
  }
  Trajectory trajectory() const override { return trajectory_; }

  std::vector<LandmarkEstimate> landmarks() const override {
    std::vector<LandmarkEstimate> out = map_;
    if (learned_.empty() || particles_.size() == 0) return out;
    // The learned APs of the heaviest particle (its map is consistent with its path).
    const size_t best = size_t(std::max_element(particles_.log_w.begin(), particles_.log_w.end()) -
                               particles_.log_w.begin());
    for (auto& l : learned_.of_particle(best)) out.push_back(std::move(l));
    return out;
  }

  double smallest_eigenvalue() const override {
    if (trajectory_.empty()) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::Matrix2d c = summary_.covariance.topLeftCorner<2, 2>();
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(c).eigenvalues().maxCoeff();
    return largest > 0 ? 1.0 / largest : std::numeric_limits<double>::quiet_NaN();
  }

  Metrics metrics() const override {
    Metrics m = base_metrics();
    if (o_.human.rss_gradient) m["rss_trend_cues"] = double(trend_cues_);
    return m;
  }

 private:
  Metrics base_metrics() const {
    std::vector<double> r = radii_after_;
    double median_after = std::numeric_limits<double>::quiet_NaN();
    if (!r.empty()) {
      std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
      median_after = r[r.size() / 2];
    }
    return {{"particles", double(o_.particles)},
            {"observations", double(observations_)},
            {"late_measurements", double(late_)},
            {"updates", double(trajectory_.size())},
            {"resamples", double(resamples_)},
            {"reinitialisations", double(reinitialisations_)},
            {"killed_by_walls", double(killed_)},
            {"breaks", double(breaks_)},
            {"measurements_dropped", double(dropped_)},
            {"rssi_unknown_ap", double(unknown_ap_)},
            {"range_unknown_landmark", double(unknown_beacon_)},
            {"ignored.loop_closures", double(ignored_loops_)},
            {"ignored.model_measurements", double(ignored_models_)},
            {"ignored.relative_poses", double(ignored_motion_)},
            {"ignored.before_first_fix", double(before_first_fix_)},
            {"converged_at_s", converged_at_},
            {"radius_final_m", trajectory_.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                   : summary_.radius},
            {"radius_median_after_convergence_m", median_after},
            {"ess_min", trajectory_.empty() ? 0.0 : ess_min_},
            {"map_landmarks", double(map_.size())},
            {"learned_aps", double(learned_.count())},
            {"slam_mapped_aps", double(landmarks().size() - map_.size())},
            {"slam_readings_unplaced", double(learned_.unplaced())},
            {"floor_plan_walls", double(access_.wall_count())},
            {"walkable_area_m2", access_.bounded() ? access_.walkable_m2() : 0.0}};
  }

  struct TraceRow {
    double t;
    Eigen::Vector3d mean;
    double radius, ess;
    bool resampled;
  };

  // --- configuration ---------------------------------------------------------------------

  void load_floor_plan_of(const Config& c) {
    std::vector<WallSegment> walls;
    Eigen::Vector2d lo, hi;
    bool have = false;
    std::string source;
    WalkableArea area;
    if (o_.floor_plan_file) {
      source = *o_.floor_plan_file;
      const FloorPlan plan = load_floor_plan(source, o_.wall_loss_db);
      area = load_walkable_area(source);
      radio_plan_ = plan;
      walls = plan.walls();
      have_radio_plan_ = true;
      lo = plan.lo();
      hi = plan.hi();
      have = true;
    }
    if (o_.floor_plan_bounds) {
      const std::vector<double>& b = *o_.floor_plan_bounds;
      if (b.size() != 4 || !(b[2] > b[0]) || !(b[3] > b[1]))
        c.fail("floor_plan.bounds", "expected [x_min, y_min, x_max, y_max] with x_max > x_min "
                                    "and y_max > y_min");
      lo = {b[0], b[1]};
      hi = {b[2], b[3]};
      have = true;
    }
    if (!have) return;
    if (!((hi - lo).prod() > 0))
      throw ConfigError(source + ": the floor plan has no walkable area (its walls span " +
                        std::to_string(hi.x() - lo.x()) + " m x " + std::to_string(hi.y() - lo.y()) +
                        " m); expected walls around an area, or floor_plan.bounds");
    const bool polygons = area.bounded();
    access_ = Accessibility(std::move(walls), lo, hi, std::move(area));
    if (polygons && !(access_.walkable_m2() > 0))
      throw ConfigError(source + ": the floor plan has no walkable area inside " +
                        std::to_string(hi.x() - lo.x()) + " m x " + std::to_string(hi.y() - lo.y()) +
                        " m (its outline is covered by its other polygons); expected an outline "
                        "with floor outside the shops");
    if (have_radio_plan_) wall_cache_ = WallLossCache(&radio_plan_, lo, hi, o_.wall_grid_m);
  }

  void load_map(const std::string& path) {
    map_ = read_landmark_map(path);
    for (const LandmarkEstimate& l : map_) {
      KnownLandmark k;
      k.position = l.position.head<2>();
      const bool ap = is_access_point(l);
      k.p0_dbm = std::isfinite(l.p0_dbm) ? l.p0_dbm : o_.p0_dbm;
      k.eta = std::isfinite(l.eta) ? l.eta : o_.eta;
      if (ap) {
        ap_index_[l.id] = ap_list_.size();
        ap_list_.push_back(k);
      } else {
        beacons_[l.id] = k;
      }
    }
  }

  // --- measurements ----------------------------------------------------------------------

  // Non-finite values are dropped and counted, as the graph does: a NaN in one likelihood would
  // be a NaN in every weight after normalising.
  static bool finite(const Pose3& p) { return p.t.allFinite() && p.q.coeffs().allFinite(); }

  void on(const RelativePose& m) {
    if (!finite(m.delta) || !m.covariance.allFinite() || !std::isfinite(m.t_from) ||
        !std::isfinite(m.t_to)) {
      ++dropped_;
      return;
    }
    if (o_.motion == "human") {
      ++ignored_motion_;
      return;
    }
    if (!started_ && o_.init == "origin") start_filter(m.t_from, nullptr);
    motion_seen_ = true;
    if (odom_.empty()) odom_.push_back({m.t_from, Pose2()});
    odom_.push_back({m.t_to, odom_.back().cum.compose(m.delta.to_pose2())});
    while (odom_.size() > 2 && odom_[1].t < m.t_to - kOdometryHistoryS) odom_.pop_front();
    // A motion that says the walker may be anywhere (PDR across the gap between two walks)
    // is a break: the filter starts again at the next observation, as at its first.
    const double sigma_xy = std::sqrt(std::max(m.covariance(0, 0), m.covariance(1, 1)));
    if (sigma_xy > o_.break_sigma_m) {
      composed_.clear();
      if (started_) {
        started_ = false;
        ++breaks_;
      }
      return;
    }
    composed_.add(m);
  }

  /// The composed odometry at time t: the last mark at or before it (the first when none).
  Pose2 odometry_at(double t) const {
    if (odom_.empty()) return Pose2();
    auto it = std::upper_bound(odom_.begin(), odom_.end(), t,
                               [](double v, const OdometryMark& k) { return v < k.t; });
    return it == odom_.begin() ? it->cum : std::prev(it)->cum;
  }

  // A heading taken back by a late measurement's turn (unchanged, bit for bit, otherwise).
  double heading_then(double theta) const {
    return late_dth_ != 0 ? wrap_angle(theta - late_dth_) : theta;
  }

  void on(const PoseFix& f) {
    if (!finite(f.pose) || !f.information.allFinite() || !std::isfinite(f.t)) {
      ++dropped_;
      return;
    }
    const bool starts = !started_;
    if (!begin_observation(f.t, &f)) return;
    // A uniform start drew its headings from this fix already (draw_start).
    if (starts && started_ && start_heading_from(&f)) return;
    const PoseFixLikelihood l(f);
    weigh([&](size_t i) {
      return l(particles_.x[i] - late_dx_, particles_.y[i] - late_dy_,
               heading_then(particles_.theta[i]), loss_, o_.loss_scale);
    });
  }

  // The readings of one scan are gathered and weighed in one pass (flush_rssi).
  void on(const Rssi& m) {
    if (!std::isfinite(m.rssi_dbm) || !(m.sigma_db > 0) || !std::isfinite(m.t)) {
      ++dropped_;
      return;
    }
    const auto it = ap_index_.find(m.ap_id);
    if (it == ap_index_.end() && !o_.slam) {
      ++unknown_ap_;
      return;
    }
    if ((!pending_rssi_.empty() || learned_.queued()) && m.t != t_) flush_rssi();
    if (!begin_observation(m.t, nullptr)) return;
    pending_dx_ = late_dx_;  // weighed at the flush, after add() has returned
    pending_dy_ = late_dy_;
    if (o_.human.rss_gradient) scan_.push_back({m.ap_id, m.rssi_dbm, m.sigma_db});
    if (it != ap_index_.end()) {
      pending_rssi_.push_back({it->second, RssiLikelihood(m, ap_list_[it->second], radio_)});
      return;
    }
    learned_.queue(m.ap_id, m.rssi_dbm, m.sigma_db);
  }

  // The serial part of the learned APs' scan (learned_.prepare); true when some of the queued
  // readings are to be weighed, the per-particle maps then sized.
  bool prepare_learned() {
    // A new AP is placed from the filter's mean positions: only where they mean something
    // (the cloud within convergence_radius_m), not the centre of a cloud spread over the floor.
    const bool ready = learned_.prepare([&]() -> std::optional<Eigen::Vector2d> {
      const PoseSummary s = summarise(particles_, particles_.weights(), o_.radius_mass);
      if (!(s.radius <= o_.convergence_radius_m)) return std::nullopt;
      return s.mean.head<2>().eval();
    });
    if (ready) learned_.resize(particles_.size());
    return ready;
  }

  // Each particle weighs the scan's unknown APs by its own map and updates it.
  void weigh_learned() {
    if (!learned_.queued()) return;
    if (prepare_learned())
      weigh([&](size_t i) {
        return learned_.weigh(i, particles_.x[i] - pending_dx_, particles_.y[i] - pending_dy_);
      });
    learned_.clear_queue();
  }

  // The wall losses of the pending readings' APs at every live particle's cell, computed
  // serially (the cache is filled here, read in parallel); false without the multi-wall model.
  bool fill_wall_losses() {
    const bool walls = o_.radio_walls && wall_cache_.enabled();
    if (walls)
      for (const PendingRssi& r : pending_rssi_)
        for (size_t i = 0; i < particles_.size(); ++i)
          if (std::isfinite(particles_.log_w[i]))
            wall_cache_.fill(r.ap, ap_list_[r.ap].position, particles_.x[i] - pending_dx_,
                             particles_.y[i] - pending_dy_);
    return walls;
  }

  void flush_rssi() {
    take_trends();
    if (rank_) {
      flush_rssi_ranked();
      return;
    }
    weigh_learned();
    if (pending_rssi_.empty()) {
      pending_dx_ = pending_dy_ = 0;
      return;
    }
    const bool walls = fill_wall_losses();
    weigh([&](size_t i) {
      const double x = particles_.x[i] - pending_dx_, y = particles_.y[i] - pending_dy_;
      double sum = 0;
      for (const PendingRssi& r : pending_rssi_)
        sum += r.likelihood(x, y, loss_, o_.loss_scale, walls ? wall_cache_.loss(r.ap, x, y) : 0.0);
      return sum;
    });
    pending_rssi_.clear();
    pending_dx_ = pending_dy_ = 0;
  }

  // radio.likelihood: rank. The scan's readings, of learned APs then of known ones, weigh each
  // particle by their order (rank_likelihood.hpp) under its map; the learned maps are updated
  // by the readings as with `rss`.
  void flush_rssi_ranked() {
    const bool learned = learned_.queued() && prepare_learned();
    std::vector<double> observed = learned ? learned_.queued_rssi() : std::vector<double>();
    for (const PendingRssi& r : pending_rssi_) observed.push_back(r.likelihood.rssi_dbm());
    if (!observed.empty()) {
      const bool walls = fill_wall_losses();
      const RankLikelihood rank(observed);
      weigh([&](size_t i) {
        thread_local std::vector<PredictedRss> predicted;  // no allocation per particle
        predicted.clear();
        const double x = particles_.x[i] - pending_dx_, y = particles_.y[i] - pending_dy_;
        if (learned) learned_.weigh(i, x, y, &predicted);
        for (const PendingRssi& r : pending_rssi_) {
          const double wall = walls ? wall_cache_.loss(r.ap, x, y) : 0.0;
          const double s = r.likelihood.sigma_db();
          predicted.push_back({r.likelihood.predicted_dbm(x, y, wall), s * s, true});
        }
        return rank(predicted, loss_, o_.loss_scale);
      });
    }
    learned_.clear_queue();
    pending_rssi_.clear();
    pending_dx_ = pending_dy_ = 0;
  }

  /// One reading of a scan, as the direction-of-travel cue keeps it.
  struct ScanReading {
    std::string ap_id;
    double rssi_dbm, sigma_db;
  };

  // human.rss_gradient: at the end of a scan, the trend of each AP heard in it and in the scan
  // before (rss_gradient.hpp), for the turn of the walk to the next observation.
  void take_trends() {
    if (!o_.human.rss_gradient || scan_.empty()) return;
    cues_.clear();
    const double interval = t_ - last_scan_t_;  // NaN at the first scan: nothing to compare with
    if (interval > 0)
      for (const ScanReading& now : scan_)
        if (const std::optional<TrendCue> c = trend_cue(now)) {
          trend_cues_ += c->trend != RssTrend::kFlat;
          cues_.push_back(*c);
        }
    cue_step_m_ = o_.human.speed_mps * (interval > 0 ? interval : 0.0);
    last_scan_ = std::move(scan_);
    scan_.clear();
    last_scan_t_ = t_;
  }

  // The trend of `now`'s AP since the last scan, when that scan heard it and some map has it.
  std::optional<TrendCue> trend_cue(const ScanReading& now) const {
    const auto before = std::find_if(last_scan_.begin(), last_scan_.end(),
                                     [&](const ScanReading& b) { return b.ap_id == now.ap_id; });
    if (before == last_scan_.end()) return std::nullopt;
    TrendCue c;
    // The test's √2 σ is the difference's σ, √(σ_before² + σ_now²).
    c.sigma_db = std::sqrt(0.5 * (before->sigma_db * before->sigma_db + now.sigma_db * now.sigma_db));
    c.trend = rss_trend(before->rssi_dbm, now.rssi_dbm, c.sigma_db);
    const auto known = ap_index_.find(now.ap_id);
    const std::optional<size_t> learned = learned_.index_of(now.ap_id);
    if (known != ap_index_.end())
      c.ap = known->second;
    else if (learned)
      c.ap = *learned, c.learned = true;
    else
      return std::nullopt;
    return c;
  }

  // The evidence of the last scans' trends on particle i's next turn, from where its map puts
  // each AP; false when its map has none of them (no bias).
  bool turn_evidence(size_t i, TurnEvidence& e) const {
    const Eigen::Vector2d at(particles_.x[i], particles_.y[i]);
    bool any = false;
    for (const TrendCue& c : cues_) {
      Eigen::Vector2d ap;
      double eta = o_.eta;
      if (c.learned) {
        const Eigen::Vector3d* mean = learned_.belief_mean(i, c.ap);
        if (!mean) continue;
        ap = mean->head<2>();
      } else {
        ap = ap_list_[c.ap].position;
        eta = ap_list_[c.ap].eta;
      }
      add_turn_evidence(e, c, at, particles_.theta[i], ap, cue_step_m_, eta, radio_);
      any = true;
    }
    return any;
  }

  void on(const Range& m) {
    if (!std::isfinite(m.range_m) || !(m.sigma_m > 0) || !std::isfinite(m.t)) {
      ++dropped_;
      return;
    }
    const auto it = beacons_.find(m.landmark_id);
    if (it == beacons_.end()) {
      ++unknown_beacon_;
      return;
    }
    if (!begin_observation(m.t, nullptr)) return;
    const RangeLikelihood l(m, it->second);
    weigh([&](size_t i) {
      return l(particles_.x[i] - late_dx_, particles_.y[i] - late_dy_, loss_, o_.loss_scale);
    });
  }

  void on(const LoopClosure&) { ++ignored_loops_; }

  // A plugin's measurement type: each particle weighed by exp(-ρ(|r|²)/2) of the model's
  // whitened residual at its pose (the same robust loss as the built-in likelihoods). A
  // particle holds one pose, so models of two poses are not used.
  void on(const ModelMeasurement& m) {
    if (!m.model || m.model->pose_count() != 1 || m.times.size() != 1 ||
        !std::isfinite(m.times[0])) {
      ++ignored_models_;
      return;
    }
    if (!begin_observation(m.times[0], nullptr)) return;
    const int n = m.model->residual_size();
    weigh([&](size_t i) {
      const double xyt[3] = {particles_.x[i] - late_dx_, particles_.y[i] - late_dy_,
                             heading_then(particles_.theta[i])};
      double pose[7];
      planar_pose_numbers(xyt, pose, nullptr);
      const double* poses[] = {pose};
      thread_local std::vector<double> r;  // weighed per particle: no allocation per call
      r.resize(n);
      if (!m.model->evaluate(poses, r.data(), nullptr)) return 0.0;  // says nothing there
      double sq = 0;
      for (int k = 0; k < n; ++k) sq += r[k] * r[k];
      return std::isfinite(sq) ? -0.5 * robust(sq, loss_, o_.loss_scale) : 0.0;
    });
  }

  // Starts the filter if needed and moves the particles to t. False when the observation
  // cannot be used yet (first_fix start before the first fix).
  bool begin_observation(double t, const PoseFix* fix) {
    if ((!pending_rssi_.empty() || learned_.queued()) && (t != t_ || fix)) flush_rssi();
    if (!started_) {
      // A first fix must say where: a heading-only fix (pdr's) does not.
      if (o_.init == "first_fix" && !(fix && fix->information.topLeftCorner<2, 2>().determinant() > 0)) {
        ++before_first_fix_;
        return false;
      }
      start_filter(t, fix);
    }
    // A late measurement: every motion up to now is applied (and the time is now's).
    propagate_to(std::isnan(late_now_) ? t : late_now_);
    ++observations_;
    pending_ = true;
    return true;
  }

  // --- the filter ------------------------------------------------------------------------

  std::mt19937_64 stream(size_t chunk) const {
    return std::mt19937_64(splitmix64(splitmix64(seed_ ^ splitmix64(step_)) + chunk));
  }

  // Runs fn(begin, end, rng) over the particles in chunks, on o_.threads threads; the chunks
  // and their streams do not depend on the thread count.
  template <typename Fn>
  void for_chunks(Fn fn) {
    const size_t n = particles_.size(), chunks = (n + kChunk - 1) / kChunk;
    auto run = [&](size_t first) {
      for (size_t c = first; c < chunks; c += size_t(o_.threads)) {
        std::mt19937_64 rng = stream(c);
        fn(c * kChunk, std::min(n, (c + 1) * kChunk), rng);
      }
    };
    if (o_.threads <= 1 || chunks <= 1) {
      run(0);
    } else {
      std::vector<std::thread> pool;
      for (int k = 1; k < o_.threads; ++k) pool.emplace_back(run, size_t(k));
      run(0);
      for (auto& th : pool) th.join();
    }
    ++step_;
  }

  template <typename LogLik>
  void weigh(const LogLik& loglik) {
    for_chunks([&](size_t b, size_t e, std::mt19937_64&) {
      for (size_t i = b; i < e; ++i)
        if (std::isfinite(particles_.log_w[i])) particles_.log_w[i] += loglik(i);
    });
  }

  void start_filter(double t, const PoseFix* fix) {
    started_ = true;
    t_ = t;
    particles_.resize(size_t(o_.particles));
    draw_start(fix);
  }

  void draw_start(const PoseFix* fix) {
    const Pose2 f = fix ? fix->pose.to_pose2() : Pose2(o_.init_x_m, o_.init_y_m, o_.init_theta_rad);
    // A first fix spreads the start by its own covariance too (when it has one in x, y).
    Eigen::Matrix2d spread = o_.init_sigma_xy_m * o_.init_sigma_xy_m * Eigen::Matrix2d::Identity();
    if (fix) {
      const Eigen::Matrix2d info = fix->information.topLeftCorner<2, 2>();
      if (info.determinant() > 0) spread += info.inverse();
    }
    const Eigen::Matrix2d L = Eigen::LLT<Eigen::Matrix2d>(spread).matrixL();
    const bool uniform = o_.init == "uniform";
    // Uniform where the fix says nothing, its heading where it gives one (pdr's compass yaw
    // at a walk's start): the draw is then the start's posterior, and the fix is not weighed.
    const bool fix_heading = uniform && start_heading_from(fix);
    const double heading_sigma =
        fix_heading ? 1.0 / std::sqrt(planar_block(fix->information)(2, 2)) : 0.0;
    for_chunks([&](size_t b, size_t e, std::mt19937_64& rng) {
      std::normal_distribution<double> n(0.0, 1.0);
      std::uniform_real_distribution<double> heading(-M_PI, M_PI);
      for (size_t i = b; i < e; ++i) {
        if (uniform) {
          const Eigen::Vector2d p = access_.sample(rng);
          particles_.x[i] = p.x();
          particles_.y[i] = p.y();
          particles_.theta[i] =
              fix_heading ? wrap_angle(f.theta + heading_sigma * n(rng)) : heading(rng);
        } else {
          const Eigen::Vector2d d = L * Eigen::Vector2d(n(rng), n(rng));
          particles_.x[i] = f.x + d.x();
          particles_.y[i] = f.y + d.y();
          particles_.theta[i] = fix ? heading(rng) : f.theta + o_.init_sigma_theta_rad * n(rng);
        }
        particles_.log_w[i] = 0.0;
      }
    });
  }

  // A fix that gives a heading and no position: a uniform start takes its heading from it.
  bool start_heading_from(const PoseFix* fix) const {
    if (!fix || o_.init != "uniform") return false;
    const Eigen::Matrix3d info = planar_block(fix->information);
    return info(2, 2) > 0 && info.topLeftCorner<2, 2>().norm() == 0 &&
           info.block<2, 1>(0, 2).norm() == 0;
  }

  void propagate_to(double t) {
    if (!(t > t_)) return;
    const double dt = t - t_;
    t_ = t;
    const bool human = o_.motion == "human" || (o_.motion == "auto" && !motion_seen_);
    if (composed_.empty() && !human) return;
    const Eigen::Vector3d delta = composed_.delta();
    const Eigen::Matrix3d L = composed_.cholesky(o_.motion_min_sigma_m, o_.motion_min_sigma_rad);
    const bool relative = !composed_.empty();
    composed_.clear();
    std::vector<size_t> killed_in_chunk((particles_.size() + kChunk - 1) / kChunk, 0);
    for_chunks([&](size_t b, size_t e, std::mt19937_64& rng) {
      for (size_t i = b; i < e; ++i) {
        if (!std::isfinite(particles_.log_w[i])) continue;
        double &x = particles_.x[i], &y = particles_.y[i], &th = particles_.theta[i];
        const Eigen::Vector2d from(x, y);
        const double from_theta = th;
        bool dead = false;
        if (relative) {
          sample_relative(x, y, th, delta, L, rng);
          dead = access_.blocked(from, Eigen::Vector2d(x, y));
        } else {
          dead = !walk_human(i, dt, rng);
        }
        if (dead) {
          // A dead particle stays where it last was (it never stands beyond a wall).
          x = from.x();
          y = from.y();
          th = from_theta;
          particles_.log_w[i] = -INFINITY;
          ++killed_in_chunk[b / kChunk];
        }
      }
    });
    for (size_t k : killed_in_chunk) killed_ += k;
    cues_.clear();  // they spoke of the turn of this walk only
    if (particles_.all_dead()) {
      // Every hypothesis walked through a wall: the motion or the map is wrong about where
      // the walker is. Start again from the walkable area (or the last estimate's spread).
      ++reinitialisations_;
      learned_.clear_maps();
      draw_start(nullptr);
      if (o_.init != "uniform" && !trajectory_.empty()) {
        const Pose2 last = trajectory_.back().pose.to_pose2();
        for (size_t i = 0; i < particles_.size(); ++i) {
          particles_.x[i] += last.x;
          particles_.y[i] += last.y;
          particles_.theta[i] += last.theta;
        }
      }
    }
  }

  // Particle i walked by the human model over dt, in sub-steps of at most human.step_s; false
  // when a sub-step crosses a wall (the particle is then where that sub-step ended).
  bool walk_human(size_t i, double dt, std::mt19937_64& rng) {
    double &x = particles_.x[i], &y = particles_.y[i], &th = particles_.theta[i];
    const int steps = std::max(1, int(std::ceil(dt / o_.human.step_s)));
    TurnEvidence evidence;
    // The trends speak of the heading now: the first turn is drawn given them.
    const bool cued = !cues_.empty() && turn_evidence(i, evidence);
    bool dead = false;
    for (int k = 0; k < steps && !dead; ++k) {
      const Eigen::Vector2d a(x, y);
      sample_human_step(x, y, th, dt / steps, o_.human, rng, k == 0 && cued ? &evidence : nullptr);
      dead = access_.blocked(a, Eigen::Vector2d(x, y));
    }
    return !dead;
  }

  void resample_particles(const std::vector<double>& w) {
    std::mt19937_64 rng = stream(0);
    ++step_;
    const double offset = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const std::vector<size_t> idx = low_variance_indices(w, offset);
    ParticleSet next;
    next.resize(particles_.size());
    const double log_uniform = -std::log(double(particles_.size()));
    learned_.resampled(idx);
    for (size_t m = 0; m < idx.size(); ++m) {
      next.x[m] = particles_.x[idx[m]];
      next.y[m] = particles_.y[idx[m]];
      next.theta[m] = particles_.theta[idx[m]];
      next.log_w[m] = log_uniform;
    }
    particles_ = std::move(next);
    ++resamples_;
  }

  // --- outputs ---------------------------------------------------------------------------

  void write_cloud_if_due(const std::vector<double>& w) {
    if (cloud_path_.empty()) return;
    while (next_cloud_ < cloud_times_.size() && cloud_times_[next_cloud_] <= t_) {
      std::ostringstream os;
      os << std::setprecision(10);
      for (size_t i = 0; i < particles_.size(); ++i)
        os << t_ << ',' << particles_.x[i] << ',' << particles_.y[i] << ','
           << particles_.theta[i] << ',' << w[i] << '\n';
      cloud_csv_ += os.str();
      ++next_cloud_;
    }
  }

  void write_trace() const {
    std::ostringstream os;
    os << "t_s,x_m,y_m,theta_rad,radius_m,ess,resampled\n" << std::setprecision(12);
    for (const TraceRow& r : trace_)
      os << r.t << ',' << r.mean.x() << ',' << r.mean.y() << ',' << r.mean.z() << ','
         << r.radius << ',' << r.ess << ',' << (r.resampled ? 1 : 0) << '\n';
    write_text(trace_path_, os.str());
  }

  void write_text(const std::string& path, const std::string& text) const {
    const std::string partial = path + ".partial";
    {
      std::ofstream out(partial);
      if (!out) throw Error(path + ": cannot write", kExitFailure);
      out << (path == cloud_path_ ? "t_s,x_m,y_m,theta_rad,weight\n" : "") << text;
      if (!out) throw Error(path + ": write failed (disk full?)", kExitFailure);
    }
    std::filesystem::rename(partial, path);
  }

  PfOptions o_;
  uint64_t seed_;
  Loss loss_;
  RadioModel radio_;
  Accessibility access_;
  FloorPlan radio_plan_;  ///< the same walls, with their radio losses
  bool have_radio_plan_ = false;
  std::vector<LandmarkEstimate> map_;
  std::map<std::string, KnownLandmark> beacons_;
  std::vector<KnownLandmark> ap_list_;
  std::map<std::string, size_t> ap_index_;
  WallLossCache wall_cache_;
  struct PendingRssi {
    size_t ap;
    RssiLikelihood likelihood;
  };
  std::vector<PendingRssi> pending_rssi_;  ///< the readings of the scan at t_, weighed at once
  bool rank_ = o_.radio_likelihood == "rank";  ///< radio.likelihood: rank
  /// human.rss_gradient: the scan being read, the one before it (at last_scan_t_), and the
  /// trends between them for the next walk (each a step of cue_step_m_).
  std::vector<ScanReading> scan_, last_scan_;
  double last_scan_t_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<TrendCue> cues_;
  double cue_step_m_ = 0;
  size_t trend_cues_ = 0;  ///< rises and falls seen (metric rss_trend_cues)
  LearnedAps learned_;  ///< APs not on the map, learned per particle (slam.enabled)

  ParticleSet particles_;
  ComposedMotion composed_;
  bool started_ = false, pending_ = false, motion_seen_ = false;
  double t_ = 0;
  uint64_t step_ = 0;
  PoseSummary summary_;
  Trajectory trajectory_;
  std::vector<TraceRow> trace_;
  std::vector<double> radii_after_;
  double converged_at_ = std::numeric_limits<double>::quiet_NaN();
  double ess_min_ = std::numeric_limits<double>::infinity();

  std::string trace_path_, cloud_path_, cloud_csv_;
  std::vector<double> cloud_times_;
  size_t next_cloud_ = 0;

  size_t late_ = 0;
  struct OdometryMark {
    double t;
    Pose2 cum;  // odometry composed from the first step
  };
  static constexpr double kOdometryHistoryS = 60;  // how late a measurement can be taken back
  std::deque<OdometryMark> odom_;
  double late_now_ = std::numeric_limits<double>::quiet_NaN();
  double late_dx_ = 0, late_dy_ = 0, late_dth_ = 0;  // motion since a late measurement's time
  double pending_dx_ = 0, pending_dy_ = 0;           // that of the RSSI readings pending
  size_t observations_ = 0, resamples_ = 0, reinitialisations_ = 0, killed_ = 0,
         unknown_ap_ = 0, unknown_beacon_ = 0, ignored_loops_ = 0, ignored_models_ = 0, ignored_motion_ = 0,
         before_first_fix_ = 0, breaks_ = 0, dropped_ = 0;
};

}  // namespace wisp::pf

WISP_PLUGIN(wisp::pf::PfEstimator, wisp::PluginKind::kEstimator, "pf", "0.1.0",
            "Particle filter (Lim 2009): motion or human model, floor-plan walls, global start")
