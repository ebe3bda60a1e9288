// Pedestrian dead reckoning: IMU samples of a hand-held phone -> planar relative-pose steps.
// Steps from the bounce of the vertical acceleration, stride by Weinberg's model, heading from
// the rotation vector with the gyroscope in between, a covariance per step from stride and
// heading noise. Each step is one RelativePose; so is the motion up to each cut-stream sample
// (the WiFi scans), so that the estimator has a pose at those times.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "pdr_options.hpp"
#include "wisp/sensor.hpp"

namespace wisp::pdr {

class PdrSensor : public Sensor {
 public:
  static Schema schema() { return pdr_schema(); }

  explicit PdrSensor(const Config& c)
      : log_(c.log()), o_(read_pdr_options(c)), detector_(o_.step), heading_(o_.heading) {}

  bool accepts(const Sample& s) const override {
    return s.as<ImuSample>() != nullptr ||
           std::find(o_.cut_streams.begin(), o_.cut_streams.end(), s.stream) !=
               o_.cut_streams.end();
  }

  void process(const Sample& s, const Estimator&, SensorOutput& out) override {
    if (const auto* imu = s.as<ImuSample>())
      on_imu(s.t, *imu, out);
    else
      on_cut(s.t, out);
  }

  void finish(const Estimator&, SensorOutput&) override {
    if (cuts_without_imu_ > 0)
      log_.logf(LogLevel::kWarning,
                "%zu samples of %s had no IMU sample within max_gap_s before them (the first at "
                "t=%.6g s): no motion is emitted there (walks without IMU lines?)",
                size_t(cuts_without_imu_), cut_names().c_str(), double(first_cut_without_imu_));
  }

  Metrics metrics() const override {
    return {{"imu_samples", double(imu_samples_)},
            {"steps", double(steps_)},
            {"measurements", double(emitted_)},
            {"distance_m", distance_m_},
            {"stride_mean_m", steps_ ? distance_m_ / double(steps_) : 0.0},
            {"still_s", still_s_},
            {"unrecognised_motion_s", unrecognised_s_},
            {"breaks", double(breaks_)},
            {"cuts_without_imu", double(cuts_without_imu_)},
            {"heading_fixes", double(heading_fixes_)}};
  }

 private:
  void on_imu(double t, const ImuSample& imu, SensorOutput& out) {
    ++imu_samples_;
    if (!std::isfinite(t) || (started_ && t < last_imu_t_)) return;  // out of order or broken
    if (started_ && t - last_imu_t_ > o_.max_gap_s) {
      emit(last_imu_t_, out);
      detector_.reset();
      heading_.reset();
      started_ = false;
      gap_pending_ = true;
    }
    last_imu_t_ = t;
    heading_.add(t, imu);
    if (!started_) {
      if (!heading_.ready()) return;
      begin_walk(t, out);
    }
    pose_.z() = heading_.heading();
    if (!imu.accelerometer || !imu.accelerometer->allFinite()) return;
    const Eigen::Vector3d& a = *imu.accelerometer;
    const double vertical = heading_.orientation() ? (*heading_.orientation() * a).z() : a.norm();
    const std::optional<Step> step = detector_.add(t, vertical);
    if (!step) return;
    // The step's peak was the previous sample; it is placed at this one, so the measurements
    // stay in time order with the cuts.
    const double length = stride_length(*step, o_.stride);
    pose_.x() += length * std::cos(pose_.z());
    pose_.y() += length * std::sin(pose_.z());
    increment_.add_step(length, pose_.z(), o_.noise);
    distance_m_ += length;
    ++steps_;
    emit(t, out);
    last_step_t_ = t;
  }

  void on_cut(double t, SensorOutput& out) {
    if (!started_ || t - last_imu_t_ > o_.max_gap_s) {
      if (cuts_without_imu_++ == 0) first_cut_without_imu_ = t;
      return;
    }
    emit(t, out);
    // One absolute heading a walk: its error is a per-walk rotation (the magnetic field of the
    // building), the same at every cut, so repeating it would not add information.
    if (o_.absolute_heading_sigma_rad > 0 && heading_fix_due_) {
      heading_fix_due_ = false;
      PoseFix fix;
      fix.t = t;
      fix.pose = Pose3::from_pose2(Pose2(0, 0, pose_.z()));
      fix.information(5, 5) = 1.0 / (o_.absolute_heading_sigma_rad * o_.absolute_heading_sigma_rad);
      out.measurements.push_back(fix);
      ++heading_fixes_;
    }
  }

  std::string cut_names() const {
    std::string names;
    for (const auto& n : o_.cut_streams) names += (names.empty() ? "" : ", ") + n;
    return names;
  }

  // The first sample with a heading (of the run, or after a break).
  void begin_walk(double t, SensorOutput& out) {
    started_ = true;
    heading_fix_due_ = true;
    const Eigen::Vector3d before = pose_;
    pose_.z() = heading_.heading();
    last_step_t_ = t;
    if (gap_pending_) {
      // Across the break the motion is unknown: one loose measurement keeps the chain whole
      // without pulling the next walk towards the end of the last.
      RelativePose m = increment_.finish(t, Eigen::Vector3d(before.x(), before.y(), pose_.z()),
                                         o_.noise);
      const double m2 = o_.gap_sigma_m * o_.gap_sigma_m;
      m.covariance(0, 0) = m.covariance(1, 1) = m2;
      m.covariance(5, 5) = o_.gap_sigma_rad * o_.gap_sigma_rad;
      push(m, out);
      ++breaks_;
      gap_pending_ = false;
    }
    increment_.restart(t, pose_);
  }

  // The motion since the last measurement, as one RelativePose ending at t.
  void emit(double t, SensorOutput& out) {
    if (!(t > increment_.t_start())) return;
    const double idle = t - std::max(increment_.t_start(), last_step_t_);
    if (increment_.steps() == 0 && t - last_step_t_ > o_.stop_after_s) {
      // As much movement as in a step but no step: the phone swings, or is carried otherwise.
      if (2.0 * M_SQRT2 * detector_.rms() >= o_.step.min_swing_mps2) {
        const double reach = o_.max_speed_mps * idle;
        increment_.add_position_variance(reach * reach);
        unrecognised_s_ += idle;
      } else {
        still_s_ += idle;
      }
    }
    push(increment_.finish(t, pose_, o_.noise), out);
    increment_.restart(t, pose_);
  }

  void push(const RelativePose& m, SensorOutput& out) {
    out.measurements.push_back(m);
    ++emitted_;
    // Health: the smallest eigenvalue of the position information of the motion; it falls
    // when the motion is unrecognised or broken.
    const Eigen::Matrix2d info = m.covariance.topLeftCorner<2, 2>().inverse();
    out.health.push_back(
        {m.t_to, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(info).eigenvalues().minCoeff()});
  }

  Logger log_;
  PdrOptions o_;
  StepDetector detector_;
  HeadingFilter heading_;
  MotionIncrement increment_;
  Eigen::Vector3d pose_ = Eigen::Vector3d::Zero();  ///< x, y, heading in the PDR's frame
  bool started_ = false, gap_pending_ = false, heading_fix_due_ = false;
  double last_imu_t_ = 0, last_step_t_ = 0;
  size_t imu_samples_ = 0, steps_ = 0, emitted_ = 0, breaks_ = 0, cuts_without_imu_ = 0,
         heading_fixes_ = 0;
  double distance_m_ = 0, still_s_ = 0, unrecognised_s_ = 0, first_cut_without_imu_ = 0;
};

}  // namespace wisp::pdr

WISP_PLUGIN(wisp::pdr::PdrSensor, wisp::PluginKind::kSensor, "pdr", "0.1.0",
            "Pedestrian dead reckoning: phone IMU samples -> SE(2) steps with a covariance")
