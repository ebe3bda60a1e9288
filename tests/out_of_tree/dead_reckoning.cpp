// A third-party estimator: chains relative-pose measurements into a trajectory (dead
// reckoning). It exists to prove that a plugin builds out of tree against the installed
// package and loads by YAML.
#include <wisp/estimator.hpp>

namespace {

class DeadReckoning : public wisp::Estimator {
 public:
  static wisp::Schema schema() {
    wisp::Schema s;
    s.add("start_x_m", wisp::ValueType::kDouble, "0", "m", "Initial x position.");
    return s;
  }
  explicit DeadReckoning(const wisp::Config& c) : start_x_(c.get_double("start_x_m")) {}

  void add(const wisp::Measurement& m) override {
    const auto* rel = std::get_if<wisp::RelativePose>(&m);
    if (!rel) return;
    if (trajectory_.empty()) {
      wisp::Pose3 start;
      start.t.x() = start_x_;
      trajectory_.push_back({rel->t_from, start});
    }
    trajectory_.push_back({rel->t_to, trajectory_.back().pose.compose(rel->delta)});
  }
  std::optional<wisp::StampedPose> latest_pose() const override {
    if (trajectory_.empty()) return std::nullopt;
    return trajectory_.back();
  }
  std::optional<wisp::Pose3> pose_at(double t) const override {
    for (auto it = trajectory_.rbegin(); it != trajectory_.rend(); ++it)
      if (it->t <= t) return it->pose;
    return std::nullopt;
  }
  wisp::Trajectory trajectory() const override { return trajectory_; }
  wisp::Metrics metrics() const override {
    return {{"poses", static_cast<double>(trajectory_.size())}};
  }

 private:
  double start_x_;
  wisp::Trajectory trajectory_;
};

}  // namespace

WISP_PLUGIN(DeadReckoning, wisp::PluginKind::kEstimator, "dead_reckoning", "1.0.0",
            "Out-of-tree example: integrates relative poses")
