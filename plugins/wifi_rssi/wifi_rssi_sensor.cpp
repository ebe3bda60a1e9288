// WiFi RSSI front end: maps access points from scans taken at known poses (Algorithm 1),
// tracks the receiver from single scans against that map (Algorithm 2), keeps a fingerprint
// radio map with NN / WKNN baselines, and persists both maps between runs.
#include <algorithm>
#include <chrono>
#include <deque>
#include <cmath>
#include <fstream>
#include <sstream>
#include <memory>
#include <random>

#include <Eigen/Eigenvalues>

#include "ap_mapper.hpp"
#include "fix_calibration.hpp"
#include "gp_locator.hpp"
#include "gp_options.hpp"
#include "gp_radio_map.hpp"
#include "error_stats.hpp"
#include "map_io.hpp"
#include "online_fix_calibration.hpp"
#include "radio_map.hpp"
#include "scan_filter.hpp"
#include "tracker.hpp"
#include "wall_loss_estimate.hpp"
#include "wifi_rssi_options.hpp"
#include "wisp/error.hpp"
#include "wisp/evaluators/planar_truth.hpp"
#include "wisp/evaluators/position_errors.hpp"
#include "wisp/evaluators/truth_frame.hpp"
#include "wisp/sensor.hpp"
#include "wisp/walkable_area.hpp"

namespace wisp {
namespace {

std::set<std::string> to_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

struct Stamped {
  double t;
  Eigen::Vector2d p;
};

// One line of tracking.estimates_file: a tracked scan's fix and baselines.
struct EstimateRow {
  double t = 0;
  std::optional<Eigen::Vector2d> fix, nn, wknn;
  std::string neighbour_t, neighbour_w;
  std::optional<Eigen::Matrix2d> fix_cov, wknn_cov;  ///< as handed to the estimator
};

}  // namespace

class WifiRssiSensor : public Sensor {
 public:
  static Schema schema() { return wifi::wifi_rssi_schema(); }

  explicit WifiRssiSensor(const Config& c)
      : WifiRssiSensor(c, wifi::read_wifi_rssi_options(c)) {}
  WifiRssiSensor(const Config& c, const wifi::WifiRssiOptions& o)
      : WifiRssiSensor(c, o, model_options(o)) {}

  // `model` is built once: its floor plan file is read once for mapper and tracker.
  WifiRssiSensor(const Config& c, const wifi::WifiRssiOptions& o,
                 const wifi::RssiModelOptions& model)
      : log_(c.log()),
        filter_(filter_options(o)),
        mapper_(mapper_options(o, model)),
        tracker_(tracker_options(o, model)),
        radio_(o.fingerprint),
        rng_(c.seed()),
        truth_(o.score_max_dt_s, TimeTie::kLater) {
    calibrate_ = o.calibrate;
    self_calibrate_ = o.self_calibrate;
    from_estimator_ = o.pose_source == "estimator";
    if (self_calibrate_ && !from_estimator_)
      c.fail("tracking.self_calibrate", "needs pose_source estimator (with a survey, use "
                                        "tracking.calibrate)");
    {
      wifi::OnlineFixCalibrationOptions calibration;
      calibration.min_fixes = static_cast<size_t>(o.self_calibrate_min_fixes);
      online_calibration_ = wifi::OnlineFixCalibration(calibration);
    }
    at_last_seen_ = o.map_at_last_seen;
    follow_estimator_ = o.map_follow_estimator;
    if (follow_estimator_ && !from_estimator_)
      c.fail("mapping.follow_estimator", "needs pose_source estimator (a survey's poses are "
                                         "not revised)");
    estimate_wall_loss_ = o.estimate_wall_loss;
    track_max_age_ = o.tracking_max_age_s;
    gp_ = o.model_kind == "gp";
    gp_opts_ = o.gp;
    const std::pair<const char*, const std::vector<double>*> candidates[] = {
        {"gp.length_m", &gp_opts_.map.length_m},
        {"gp.signal_sigma_db", &gp_opts_.map.signal_sigma_db},
        {"gp.noise_sigma_db", &gp_opts_.map.noise_sigma_db}};
    for (const auto& [key, values] : candidates)
      if (values->empty()) c.fail(key, "expected at least one candidate value");
    if (o.walkable_area_file)
      gp_opts_.locator.walkable =
          std::make_shared<const WalkableArea>(load_walkable_area(*o.walkable_area_file));
    temperature_ = gp_opts_.locator.temperature;
    if (gp_ && from_estimator_)
      c.fail("model.kind", "gp needs a fixed map: pose_source groundtruth (the survey) or "
                           "load_map, not pose_source estimator");
    if (model.floor_plan && !model.floor_plan->empty())
      floor_box_ = std::make_pair(model.floor_plan->lo(), model.floor_plan->hi());
    mapper_opts_ = mapper_options(o, model);
    tracker_opts_ = tracker_options(o, model);
    radio_opts_ = o.fingerprint;
    survey_stream_ = o.survey_stream;
    truth_stream_ = o.truth_stream;
    survey_max_dt_ = o.survey_max_dt_s;
    drift_ = o.survey_drift_m_per_sqrt_m;
    white_ = o.survey_sigma_m;
    reset_gap_ = o.survey_reset_gap_s;
    beta_ = o.rssi_threshold_dbm;
    strict_ = o.strict;
    update_every_ = o.update_every;
    wknn_start_ = o.wknn_start;
    min_eig_ = o.min_eigenvalue;
    info_scale_ = o.information_scale;
    model_fix_ = o.fix != "wknn";
    wknn_fix_ = o.fix != "model";
    wknn_floor_m_ = o.wknn_sigma_floor_m;
    emit_rssi_ = o.emit_rssi;
    rssi_every_scan_ = o.rssi_every_scan;
    sigma_db_ = o.model.sigma_db;
    fingerprints_ = o.fingerprints;
    fp_threshold_ = o.fingerprint_rssi_threshold_dbm;
    fp_max_age_ = o.fingerprint_max_age_s;
    score_dt_ = o.score_max_dt_s;
    report_aps_ = static_cast<size_t>(o.report_aps);
    if (o.truth_ap) {
      const std::vector<double>& v = *o.truth_ap;
      if (v.size() != 2) c.fail("truth_ap", "expected [x, y], found " + std::to_string(v.size()) + " numbers");
      truth_ap_ = Eigen::Vector2d(v[0], v[1]);
    }
    if (o.save_map) save_dir_ = *o.save_map;
    if (o.estimates_file) estimates_file_ = *o.estimates_file;
    if (o.load_map) load(*o.load_map);
  }

 private:
  // In the constructor, not start(): load errors then surface with the config errors,
  // before any plugin has started.
  void load(const std::string& dir) {
    const wifi::StoredMap stored = wifi::load_map(dir);
    for (const auto& ap : stored.aps) mapper_.restore(ap);
    for (const auto& fp : stored.fingerprints) {
      for (const auto& r : wifi::above(fp.readings, beta_)) mapper_.add(r.ap, fp.position, r.rssi_dbm, false);
      radio_.add(fp);
    }
    mapper_.mark_unsolved();
    mapper_.update();
    gp_stale_ = true;
    loaded_aps_ = stored.aps.size();
    loaded_fingerprints_ = stored.fingerprints.size();
  }

 public:

  bool accepts(const Sample& s) const override {
    return s.as<WifiScan>() || s.as<GroundTruthSample>();
  }

  void process(const Sample& s, const Estimator& estimator, SensorOutput& out) override {
    if (const auto* gt = s.as<GroundTruthSample>()) {
      const Eigen::Vector2d p = gt->pose.t.head<2>();
      if (s.stream == truth_stream_) truth_.add(s.t, gt->pose);
      if (s.stream == survey_stream_ && !from_estimator_) survey(s.t, p);
      return;
    }
    const auto* scan = s.as<WifiScan>();
    ++scans_;
    if (s.t < last_scan_t_) {
      ++time_backwards_;
      warn("scan at t=" + std::to_string(s.t) + " s comes after t=" +
           std::to_string(last_scan_t_) + " s: time went backwards; scan dropped");
      return;
    }
    last_scan_t_ = s.t;
    std::string problem;
    const auto usable = filter_.filter(*scan, issues_, &problem);
    if (!problem.empty()) warn("scan at t=" + std::to_string(s.t) + " s: " + problem);
    const auto strong = wifi::above(usable, beta_);
    below_threshold_ += usable.size() - strong.size();

    std::optional<Eigen::Vector2d> mapping_pose;
    if (from_estimator_) {
      if (auto p = estimator.pose_at(s.t)) mapping_pose = p->t.head<2>();
      track(s.t, usable, strong, out, &estimator);
    } else if (survey_ && std::abs(s.t - survey_->t) <= survey_max_dt_) {
      mapping_pose = survey_->p;
    } else {
      // Leaving a mapping walk: the tracked walk gets the fully solved map.
      if (map_stale_) {
        mapper_.update(/*force=*/true);
        if (estimate_wall_loss_) fit_wall_loss();
        gp_stale_ = true;
        if (calibrate_) calibrate();
      }
      map_stale_ = false;
      track(s.t, usable, strong, out);
    }
    if (mapping_pose) map(s.t, *mapping_pose, usable, strong, estimator);
  }

  void finish(const Estimator& estimator, SensorOutput&) override {
    // Fixes mapped from the estimator's poses are in its frame: scoring moves them.
    if (from_estimator_) score_frame_ = TruthFrame::fit(truth_, estimator.trajectory(), score_dt_);
    if (follow_estimator_) reanchor(estimator);
    mapper_.update(/*force=*/true);
    if (!save_dir_.empty()) wifi::save_map(save_dir_, mapper_.aps(), radio_.entries());
    if (!estimates_file_.empty()) write_estimates();
  }

  // The AP map built online (from the estimator's or the survey's poses), for the run's
  // landmarks_<instance>.csv and report.
  std::vector<LandmarkEstimate> mapped_landmarks() const override {
    std::vector<LandmarkEstimate> out;
    for (const auto& [id, ap] : mapper_.aps()) {
      LandmarkEstimate l;
      l.id = id;
      l.position = Eigen::Vector3d(ap.position.x(), ap.position.y(), 0.0);
      l.covariance.setZero();
      l.covariance.topLeftCorner<2, 2>() = ap.covariance;
      l.covariance(2, 2) = std::numeric_limits<double>::quiet_NaN();
      l.p0_dbm = ap.p0_dbm;
      l.eta = ap.eta;
      l.sigma_db = ap.sigma_db;
      l.observations = ap.observations;
      out.push_back(std::move(l));
    }
    return out;
  }

  std::string status() const override {
    return std::to_string(mapper_.aps().size()) + " APs, " + std::to_string(fixes_) + " fixes";
  }

  Metrics metrics() const override {
    Metrics m;
    m["scans"] = static_cast<double>(scans_);
    m["mapping_scans"] = static_cast<double>(mapping_scans_);
    m["tracking_scans"] = static_cast<double>(tracking_scans_);
    if (mapper_opts_.model.floor_plan) {
      m["model.wall_loss_db"] = mapper_opts_.model.floor_plan->default_loss_db();
      if (wall_loss_.ok) {
        m["model.wall_loss_se_db"] = wall_loss_.standard_error_db;
        m["model.wall_loss_readings"] = static_cast<double>(wall_loss_.readings);
      }
    }
    m["aps"] = static_cast<double>(mapper_.aps().size());
    m["aps_heard"] = static_cast<double>(mapper_.heard());
    m["mapping_readings"] = static_cast<double>(mapper_.readings());
    m["fingerprints"] = static_cast<double>(radio_.entries().size());
    m["loaded_aps"] = static_cast<double>(loaded_aps_);
    m["loaded_fingerprints"] = static_cast<double>(loaded_fingerprints_);
    m["fixes"] = static_cast<double>(fixes_);
    if (calibrate_) {
      m["tracking.covariance_inflation.model"] = inflation_.model;
      m["tracking.covariance_inflation.wknn"] = inflation_.wknn;
      m["tracking.calibration_fixes.model"] = static_cast<double>(inflation_.model_fixes);
      m["tracking.calibration_fixes.wknn"] = static_cast<double>(inflation_.wknn_fixes);
    }
    if (gp_) put_gp_metrics(m);
    if (follow_estimator_) m["mapping.readings_moved"] = static_cast<double>(reanchored_);
    if (self_calibrate_) {
      m["tracking.covariance_inflation.online"] = online_calibration_.inflation();
      m["tracking.correlation_factor.online"] = online_calibration_.correlation_factor();
      m["tracking.calibration_fixes.online"] = static_cast<double>(online_calibration_.samples());
      m["no_fix.uncalibrated"] = static_cast<double>(uncalibrated_);
    }
    m["no_fix.too_few_aps"] = static_cast<double>(too_few_);
    m["no_fix.degenerate"] = static_cast<double>(degenerate_);
    m["filtered.below_threshold"] = static_cast<double>(below_threshold_);
    m["filtered.denied"] = static_cast<double>(issues_.denied);
    m["filtered.stale"] = static_cast<double>(issues_.stale);
    m["warnings.duplicate_bssid"] = static_cast<double>(issues_.duplicates);
    m["warnings.rssi_out_of_range"] = static_cast<double>(issues_.out_of_range);
    m["warnings.time_backwards"] = static_cast<double>(time_backwards_);
    if (!track_ms_.empty()) m["timing.track_ms_median"] = wifi::upper_median(track_ms_);
    if (mapper_.aps().size() <= report_aps_) put_ap_metrics(m);
    put_position_error_stats("tracking", position_errors(truth_, score_frame_, tracked_), m);
    if (score_frame_.aligned()) m["tracking_frame_offset_m"] = score_frame_.offset_m();
    put_position_error_stats("baselines.nn", position_errors(truth_, score_frame_, nn_), m);
    put_position_error_stats("baselines.wknn", position_errors(truth_, score_frame_, wknn_), m);
    put_position_error_stats("baselines.hybrid", position_errors(truth_, score_frame_, hybrid_), m);
    return m;
  }

 private:
  // The GP model's fit, calibration and timing.
  void put_gp_metrics(Metrics& m) const {
    m["tracking.multimodal_scans"] = static_cast<double>(multimodal_);
    m["tracking.temperature"] = temperature_;
    if (calibrate_) {
      m["gp.threshold_dbm"] = gp_calibration_.threshold_dbm;
      for (const auto& [b, e] : gp_calibration_.threshold_rmse_m)
        if (std::isfinite(e))
          m["gp.calibration_rmse_m." + std::to_string(static_cast<int>(std::lround(b)))] = e;
      m["tracking.covariance_inflation.gp"] = gp_calibration_.inflation;
      m["tracking.calibration_fixes.gp"] = static_cast<double>(gp_calibration_.fixes);
    }
    if (gp_map_) {
      const auto& h = gp_map_->hyperparameters();
      m["gp.length_m"] = h.length_m;
      m["gp.signal_sigma_db"] = h.signal_sigma_db;
      m["gp.noise_sigma_db"] = h.noise_sigma_db;
      m["gp.estimation_aps"] = static_cast<double>(h.aps);
      m["gp.estimation_cells"] = static_cast<double>(h.cells);
      m["gp.aps"] = static_cast<double>(gp_map_->aps());
      if (gp_locator_) m["gp.grid_m"] = gp_locator_->cell_m();
      m["gp.aps_with_gp"] = static_cast<double>(gp_map_->aps_with_gp());
      m["timing.gp_build_s"] = gp_build_s_;
    }
  }

  // Each mapped AP's fit (a small map's: at most report_aps), against truth_ap when given.
  void put_ap_metrics(Metrics& m) const {
    double sum = 0;
    for (const auto& [id, ap] : mapper_.aps()) {
      const std::string k = "ap." + id + ".";
      m[k + "x_m"] = ap.position.x();
      m[k + "y_m"] = ap.position.y();
      m[k + "p0_dbm"] = ap.p0_dbm;
      m[k + "eta"] = ap.eta;
      m[k + "sigma_db"] = ap.sigma_db;
      m[k + "observations"] = ap.observations;
      if (truth_ap_) sum += m[k + "error_m"] = (ap.position - *truth_ap_).norm();
    }
    if (truth_ap_ && !mapper_.aps().empty())
      m["ap_error_mean_m"] = sum / static_cast<double>(mapper_.aps().size());
  }

  static wifi::ScanFilterOptions filter_options(const wifi::WifiRssiOptions& o) {
    wifi::ScanFilterOptions f;
    f.key_by_band = o.key_by_band;
    f.allow_ssids = to_set(o.allow_ssids);
    f.deny_ssids = to_set(o.deny_ssids);
    f.allow_bssids = to_set(o.allow_bssids);
    f.deny_bssids = to_set(o.deny_bssids);
    f.max_age_s = o.max_age_s;
    return f;
  }
  static wifi::RssiModelOptions model_options(const wifi::WifiRssiOptions& o) {
    wifi::RssiModelOptions m = o.model;
    if (o.floor_plan_file)
      m.floor_plan =
          std::make_shared<const FloorPlan>(load_floor_plan(*o.floor_plan_file, o.wall_loss_db));
    return m;
  }
  static wifi::ApMapperOptions mapper_options(const wifi::WifiRssiOptions& o,
                                              const wifi::RssiModelOptions& model) {
    wifi::ApMapperOptions m = o.mapping;
    m.model = model;
    return m;
  }
  static wifi::TrackerOptions tracker_options(const wifi::WifiRssiOptions& o,
                                              const wifi::RssiModelOptions& model) {
    wifi::TrackerOptions t = o.tracking;
    t.model = model;
    return t;
  }

  // The survey pose at `t`, interpolated between the walk's survey poses; none before the
  // walk's first (the AP was heard on another walk, or before the survey began).
  std::optional<Eigen::Vector2d> survey_pose_at(double t) const {
    if (survey_history_.empty() || t > survey_history_.back().t + survey_max_dt_) return std::nullopt;
    auto it = std::lower_bound(survey_history_.begin(), survey_history_.end(), t,
                               [](const Stamped& a, double u) { return a.t < u; });
    if (it == survey_history_.end()) return survey_history_.back().p;
    if (it == survey_history_.begin()) {
      if (it->t - t > survey_max_dt_) return std::nullopt;
      return it->p;
    }
    const Stamped& a = *std::prev(it);
    const Stamped& b = *it;
    if (b.t - a.t > reset_gap_) return std::nullopt;  // between two walks
    const double f = (t - a.t) / (b.t - a.t);
    return Eigen::Vector2d(a.p + f * (b.p - a.p));
  }

  // A survey pose, with the configured drift and noise added.
  void survey(double t, const Eigen::Vector2d& truth) {
    std::normal_distribution<double> n01(0.0, 1.0);
    if (!last_truth_ || t - last_truth_->t > reset_gap_) {
      drift_offset_.setZero();
    } else if (drift_ > 0) {
      const double d = (truth - last_truth_->p).norm();
      drift_offset_ += drift_ * std::sqrt(d) * Eigen::Vector2d(n01(rng_), n01(rng_));
    }
    last_truth_ = Stamped{t, truth};
    Eigen::Vector2d p = truth + drift_offset_;
    if (white_ > 0) p += white_ * Eigen::Vector2d(n01(rng_), n01(rng_));
    survey_ = Stamped{t, p};
    if (at_last_seen_) {
      survey_history_.push_back(*survey_);
      // Readings are never cached for minutes; two minutes of poses is plenty.
      while (survey_history_.size() > 2 && t - survey_history_.front().t > 120.0)
        survey_history_.pop_front();
    }
  }

  void map(double t, const Eigen::Vector2d& pose, const std::vector<wifi::UsableReading>& usable,
           const std::vector<wifi::UsableReading>& strong, const Estimator& estimator) {
    ++mapping_scans_;
    map_stale_ = true;
    std::vector<std::pair<wifi::UsableReading, Eigen::Vector2d>> mapped;
    for (const auto& r : strong) {
      std::optional<Eigen::Vector2d> at = pose;
      double taken = t;  // when the reading was taken: its pose's time
      if (at_last_seen_ && r.age_s > 0) {
        const double seen = t - r.age_s;
        taken = seen;
        auto [it, fresh] = last_mapped_.try_emplace(r.ap, seen);
        if (!fresh && std::abs(it->second - seen) < 1e-4) continue;  // a cached copy
        it->second = seen;
        at = survey_pose_at(seen);
      }
      if (!at) continue;
      if (follow_estimator_) mapper_.add_at(taken, r.ap, *at, r.rssi_dbm);
      else mapper_.add(r.ap, *at, r.rssi_dbm);
      if (calibrate_) mapped.emplace_back(r, *at);
    }
    if (fingerprints_) {
      wifi::Fingerprint fp{t, pose, fingerprint_of(usable)};
      if (!fp.readings.empty()) radio_.add(std::move(fp));
    }
    if (calibrate_)
      calibration_scans_.push_back(
          {t, pose, recent_of(strong), fingerprint_of(usable), std::move(mapped)});
    if (mapping_scans_ % update_every_ != 0) return;
    if (follow_estimator_ && reanchor(estimator) > 0) mapper_.update(/*force=*/true);
    else mapper_.update();
  }

  // The mapping readings moved to the estimator's current poses (mapping.follow_estimator).
  size_t reanchor(const Estimator& estimator) {
    const size_t moved = mapper_.reanchor([&estimator](double t) -> std::optional<Eigen::Vector2d> {
      if (const auto p = estimator.pose_at(t)) return p->t.head<2>();
      return std::nullopt;
    });
    reanchored_ += moved;
    return moved;
  }

  // The floor plan's default wall loss from the mapping readings, the map re-solved at it.
  void fit_wall_loss() {
    const wifi::WallLossEstimate e = wifi::fit_wall_loss(mapper_, mapper_opts_.model);
    if (!e.ok) return;
    wall_loss_ = e;
    tracker_opts_.model.floor_plan = mapper_opts_.model.floor_plan;
    tracker_ = wifi::Tracker(tracker_opts_);
  }

  void calibrate() {
    wifi::FixCalibrationOptions o;
    o.walk_gap_s = reset_gap_;
    o.wknn_floor_m = wknn_floor_m_;
    o.min_eigenvalue = min_eig_;
    inflation_ = wifi::calibrate_fix_covariances(calibration_scans_, o, mapper_opts_,
                                                 tracker_opts_, radio_opts_);
    if (gp_) {
      std::vector<double> betas = gp_opts_.thresholds_dbm;
      if (betas.empty()) betas.push_back(beta_);
      for (double b : betas)
        if (b < beta_)
          throw ConfigError("wifi_rssi: gp.calibration_thresholds_dbm holds " + std::to_string(b) +
                            " dBm, below rssi_threshold_dbm (" + std::to_string(beta_) +
                            " dBm): readings that weak are not kept");
      gp_calibration_ = wifi::calibrate_gp(calibration_scans_, o, mapper_opts_, gp_opts_,
                                           gp_opts_.locator.min_aps, betas, floor_box_);
      temperature_ = gp_calibration_.temperature;
      gp_beta_ = gp_calibration_.threshold_dbm;
      gp_mapper_.reset();
      if (gp_beta_ > beta_)
        gp_mapper_ = std::make_unique<wifi::ApMapper>(
            wifi::map_scans(calibration_scans_, mapper_opts_, gp_beta_));
      gp_stale_ = true;
    }
  }

  // A scan's readings as a fingerprint: strong enough and fresh enough.
  std::vector<wifi::UsableReading> fingerprint_of(const std::vector<wifi::UsableReading>& usable) const {
    std::vector<wifi::UsableReading> out;
    for (const auto& r : wifi::above(usable, fp_threshold_))
      if (r.age_s <= fp_max_age_) out.push_back(r);
    return out;
  }

  // The readings tracking uses: those not older than tracking.max_age_s.
  std::vector<wifi::UsableReading> recent_of(const std::vector<wifi::UsableReading>& strong) const {
    std::vector<wifi::UsableReading> recent;
    for (const auto& r : strong)
      if (r.age_s <= track_max_age_) recent.push_back(r);
    return recent;
  }

  // The GP map and its grid, rebuilt from the mapper's fits and readings when they changed.
  void refresh_gp() {
    if (!gp_stale_ && gp_locator_) return;
    const auto t0 = std::chrono::steady_clock::now();
    gp_locator_.reset();
    const wifi::ApMapper& mapper = gp_mapper_ ? *gp_mapper_ : mapper_;
    gp_map_ = std::make_unique<wifi::GpRadioMap>(mapper, mapper_opts_.model, gp_opts_.map);
    gp_locator_ = std::make_unique<wifi::GpLocator>(*gp_map_, mapper, gp_opts_.locator, floor_box_);
    gp_build_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    gp_stale_ = false;
  }

  // A GP fix in the Tracker's terms: the posterior covariance (inflated as calibrated) is
  // the fix's covariance, its inverse the information.
  wifi::TrackResult locate_gp(const std::vector<wifi::UsableReading>& strong) {
    refresh_gp();
    const wifi::GpFix f = gp_locator_->locate(wifi::above(strong, gp_beta_), temperature_);
    wifi::TrackResult r;
    r.aps_used = f.aps_used;
    if (!f.ok) return r;
    const Eigen::Matrix2d cov = gp_calibration_.inflation * f.covariance;
    if (!(cov.determinant() > 0)) return r;
    multimodal_ += f.multimodal ? 1 : 0;
    r.ok = true;
    r.position = f.position;
    r.covariance = cov;
    r.information = cov.inverse();
    r.min_eigenvalue = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(r.information).eigenvalues()(0);
    return r;
  }

  void track(double t, const std::vector<wifi::UsableReading>& usable,
             const std::vector<wifi::UsableReading>& strong, SensorOutput& out,
             const Estimator* estimator = nullptr) {
    ++tracking_scans_;
    std::optional<Eigen::Vector2d> wknn;
    EstimateRow row;
    row.t = t;
    struct Commit {
      const std::string& file;
      std::vector<EstimateRow>& rows;
      EstimateRow& row;
      ~Commit() {
        if (!file.empty()) rows.push_back(row);
      }
    } commit{estimates_file_, estimate_rows_, row};
    if (fingerprints_ && !radio_.entries().empty()) wknn = locate_fingerprint(t, usable, row, out);
    const bool rssi_now = emit_rssi_ && rssi_every_scan_;
    if (rssi_now) emit_readings(t, strong, out);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<wifi::UsableReading> recent = recent_of(strong);
    const wifi::TrackResult r =
        gp_ ? locate_gp(recent)
            : tracker_.locate(recent, mapper_.aps(), t, wknn_start_ ? wknn : std::nullopt);
    track_ms_.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    out.health.push_back(HealthReport{t, r.ok ? r.min_eigenvalue : 0.0});
    if (!r.ok) {
      ++too_few_;
      return;
    }
    if (r.min_eigenvalue < min_eig_) {
      ++degenerate_;
      return;
    }
    double online = 1.0;
    if (self_calibrate_) {
      const bool ready = online_calibration_.ready();
      online = online_calibration_.inflation() * online_calibration_.correlation_factor();
      if (estimator)
        if (const auto ref = estimator->pose_at(t))
          online_calibration_.add(r.position, r.information, ref->t.head<2>());
      if (!ready) {
        ++uncalibrated_;
        return;
      }
    }
    ++fixes_;
    row.fix = r.position;
    const Eigen::Matrix2d information =
        info_scale_ / (gp_ ? 1.0 : inflation_.model) / online * r.information;
    if (information.determinant() > 0) row.fix_cov = information.inverse();
    tracked_.push_back({t, r.position});
    if (wknn) hybrid_.push_back({t, 0.5 * (r.position + *wknn)});
    if (model_fix_) {
      PoseFix fix;
      fix.t = t;
      fix.pose.t = Eigen::Vector3d(r.position.x(), r.position.y(), 0.0);
      fix.information.topLeftCorner<2, 2>() = information;
      out.measurements.push_back(fix);
    }
    if (emit_rssi_ && !rssi_now) emit_readings(t, strong, out);
  }

  // The NN and WKNN baselines of a scan on the radio map (and the WKNN fix when that is
  // sent): the WKNN position, none when no fingerprint is a neighbour.
  std::optional<Eigen::Vector2d> locate_fingerprint(double t,
                                                    const std::vector<wifi::UsableReading>& usable,
                                                    EstimateRow& row, SensorOutput& out) {
    const auto nb = radio_.neighbours(fingerprint_of(usable));
    if (nb.empty()) return std::nullopt;
    nn_.push_back({t, radio_.entries()[nb.front().first].position});
    const Eigen::Vector2d wknn = radio_.weighted_mean(nb);
    wknn_.push_back({t, wknn});
    const Eigen::Matrix2d wknn_cov = wknn_covariance(radio_.weighted_covariance(nb, wknn));
    row.wknn_cov = wknn_cov;
    if (wknn_fix_) emit_wknn_fix(t, wknn, wknn_cov, out);
    if (!estimates_file_.empty()) {
      std::ostringstream times, weights;
      times.precision(17);
      weights.precision(6);
      for (size_t i = 0; i < nb.size(); ++i) {
        times << (i ? ";" : "") << radio_.entries()[nb[i].first].t;
        weights << (i ? ";" : "") << nb[i].second;
      }
      row.nn = nn_.back().p;
      row.wknn = wknn;
      row.neighbour_t = times.str();
      row.neighbour_w = weights.str();
    }
    return wknn;
  }

  void emit_readings(double t, const std::vector<wifi::UsableReading>& strong,
                     SensorOutput& out) const {
    for (const auto& s : strong) out.measurements.push_back(Rssi{t, s.ap, s.rssi_dbm, sigma_db_});
  }

  // The WKNN fix's covariance: its neighbours' spread plus the floor in quadrature.
  Eigen::Matrix2d wknn_covariance(const Eigen::Matrix2d& spread) const {
    return inflation_.wknn * (spread + wknn_floor_m_ * wknn_floor_m_ * Eigen::Matrix2d::Identity());
  }

  void emit_wknn_fix(double t, const Eigen::Vector2d& p, const Eigen::Matrix2d& cov,
                     SensorOutput& out) const {
    if (!(cov.determinant() > 0)) return;
    PoseFix fix;
    fix.t = t;
    fix.pose.t = Eigen::Vector3d(p.x(), p.y(), 0.0);
    fix.information.topLeftCorner<2, 2>() = info_scale_ * cov.inverse();
    out.measurements.push_back(fix);
  }

  // One line per tracked scan: the fix, NN and WKNN (empty when there is none), the WKNN
  // neighbours and the truth nearest in time (scoring only, as in metrics).
  void write_estimates() const {
    std::ofstream f(estimates_file_);
    if (!f) throw DataError("wifi_rssi: cannot write " + estimates_file_);
    f.precision(17);
    f << "t_s,fix_x_m,fix_y_m,nn_x_m,nn_y_m,wknn_x_m,wknn_y_m,neighbour_t_s,neighbour_weight,"
         "truth_x_m,truth_y_m,fix_cov_xx_m2,fix_cov_xy_m2,fix_cov_yy_m2,wknn_cov_xx_m2,"
         "wknn_cov_xy_m2,wknn_cov_yy_m2\n";
    auto xy = [&f](const std::optional<Eigen::Vector2d>& p) {
      if (p) f << p->x() << ',' << p->y();
      else f << ',';
    };
    auto scored = [this](const std::optional<Eigen::Vector2d>& p) -> std::optional<Eigen::Vector2d> {
      if (!p) return p;
      return score_frame_.apply(*p);
    };
    for (const auto& r : estimate_rows_) {
      f << r.t << ',';
      xy(scored(r.fix));
      f << ',';
      xy(scored(r.nn));
      f << ',';
      xy(scored(r.wknn));
      f << ',' << r.neighbour_t << ',' << r.neighbour_w << ',';
      xy(truth_.position_at(r.t));
      for (const auto& c : {r.fix_cov, r.wknn_cov}) {
        // In the truth's frame, as the positions (rotated by the score alignment).
        const std::optional<Eigen::Matrix2d> m =
            c ? std::optional<Eigen::Matrix2d>(score_frame_.apply_covariance(*c)) : std::nullopt;
        if (m) f << ',' << (*m)(0, 0) << ',' << (*m)(0, 1) << ',' << (*m)(1, 1);
        else f << ",,,";
      }
      f << '\n';
    }
    if (!f) throw DataError("wifi_rssi: cannot write " + estimates_file_);
  }

  void warn(const std::string& what) {
    if (strict_) throw DataError("wifi_rssi: " + what);
    if (++warnings_printed_ <= 5) log_.warning(what);
    if (warnings_printed_ == 5) log_.warning("further warnings are only counted in metrics.json");
  }

  Logger log_;
  wifi::ScanFilter filter_;
  wifi::ApMapper mapper_;
  wifi::Tracker tracker_;
  bool estimate_wall_loss_ = false;  // set from the options
  wifi::WallLossEstimate wall_loss_;
  wifi::RadioMap radio_;
  std::mt19937_64 rng_;

  // Set from the options in the constructor (their defaults are WifiRssiOptions').
  bool from_estimator_ = false, strict_ = false, wknn_start_ = false, emit_rssi_ = false;
  bool model_fix_ = true, wknn_fix_ = false, rssi_every_scan_ = false, calibrate_ = false;
  wifi::ApMapperOptions mapper_opts_;
  wifi::TrackerOptions tracker_opts_;
  wifi::RadioMapOptions radio_opts_;
  std::vector<wifi::CalibrationScan> calibration_scans_;
  wifi::FixInflation inflation_;
  bool gp_ = false, gp_stale_ = true, at_last_seen_ = false, self_calibrate_ = false;
  bool follow_estimator_ = false;
  size_t reanchored_ = 0;
  wifi::OnlineFixCalibration online_calibration_;
  size_t uncalibrated_ = 0;
  double track_max_age_ = 0;
  std::deque<Stamped> survey_history_;
  std::map<std::string, double> last_mapped_;  ///< AP -> last-seen time of its last mapped reading
  wifi::GpOptions gp_opts_;
  wifi::GpCalibration gp_calibration_;
  double temperature_ = 1, gp_build_s_ = 0;
  size_t multimodal_ = 0;
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> floor_box_;
  std::unique_ptr<wifi::ApMapper> gp_mapper_;  ///< at the calibrated β, when above rssi_threshold_dbm
  double gp_beta_ = -1e9;
  std::unique_ptr<wifi::GpRadioMap> gp_map_;
  std::unique_ptr<wifi::GpLocator> gp_locator_;
  double wknn_floor_m_ = 0;
  bool fingerprints_ = false, map_stale_ = false;
  std::string survey_stream_, truth_stream_, save_dir_, estimates_file_;
  std::vector<EstimateRow> estimate_rows_;
  double survey_max_dt_ = 0, drift_ = 0, white_ = 0, reset_gap_ = 0, beta_ = 0;
  double fp_max_age_ = 0;
  double min_eig_ = 0, info_scale_ = 0, sigma_db_ = 0, fp_threshold_ = 0, score_dt_ = 0;
  int64_t update_every_ = 0;
  size_t report_aps_ = 0;
  std::optional<Eigen::Vector2d> truth_ap_;

  std::optional<Stamped> survey_, last_truth_;
  TruthFrame score_frame_;  // estimator frame -> truth frame, for scoring only
  Eigen::Vector2d drift_offset_ = Eigen::Vector2d::Zero();
  double last_scan_t_ = -std::numeric_limits<double>::infinity();

  wifi::ScanIssues issues_;
  size_t scans_ = 0, mapping_scans_ = 0, tracking_scans_ = 0, fixes_ = 0, too_few_ = 0;
  size_t degenerate_ = 0, below_threshold_ = 0, time_backwards_ = 0, warnings_printed_ = 0;
  size_t loaded_aps_ = 0, loaded_fingerprints_ = 0;
  PlanarTruth truth_;  ///< scoring only
  std::vector<StampedPosition2> tracked_, nn_, wknn_, hybrid_;
  std::vector<double> track_ms_;
};

}  // namespace wisp

WISP_PLUGIN(wisp::WifiRssiSensor, wisp::PluginKind::kSensor, "wifi_rssi", "0.1.0",
            "WiFi scans -> AP map (path-loss LM), single-scan pose fixes, NN/WKNN fingerprints")
