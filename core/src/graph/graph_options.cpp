#include "graph/graph_options.hpp"

#include <limits>

#include "wisp/option_binding.hpp"

namespace wisp {
namespace {

using O = GraphOptions;
using LossKind = LossOptions::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

const std::vector<std::pair<std::string, LossKind>>& loss_names() {
  static const std::vector<std::pair<std::string, LossKind>> names = {
      {"none", LossKind::kNone}, {"huber", LossKind::kHuber}, {"cauchy", LossKind::kCauchy}};
  return names;
}

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .enumeration<O::PoseType>(
          "pose", {{"se2", O::PoseType::kSe2}, {"se3", O::PoseType::kSe3}},
          "Pose parameterisation: se2 ([x y θ] a node, planar) or se3 (translation + quaternion).",
          [](O& o) -> O::PoseType& { return o.pose; })
      .enumeration<O::Mode>(
          "mode", {{"batch", O::Mode::kBatch}, {"sliding_window", O::Mode::kSlidingWindow}},
          "batch: every node stays variable. sliding_window: nodes older than window_s before "
          "the newest are held constant (a fixed-lag smoother by conditioning, not "
          "marginalisation).",
          [](O& o) -> O::Mode& { return o.mode; })
      .number("window_s", "s", 0, kInf,
              "Sliding-window length before the newest node (sliding_window mode).",
              [](O& o) -> double& { return o.window_s; })
      .read_by_plugin("solve_every", ValueType::kInt, "nodes",
                      "Optimise after this many new pose nodes; 0 = only at the end. Default: 1 in "
                      "sliding_window mode, 10 in batch mode.")
      .range(0, 1e9)
      .integer("max_iterations", "", 1, 1e6, "Ceres iterations per solve.",
               [](O& o) -> int& { return o.max_iterations; })
      .number("keyframe.min_translation_m", "m", 0, kInf,
              "New pose node once the odometry since the last node has moved this far.",
              [](O& o) -> double& { return o.keyframe_min_translation_m; })
      .number("keyframe.min_rotation_rad", "rad", 0, kInf,
              "New pose node once the odometry since the last node has turned this much.",
              [](O& o) -> double& { return o.keyframe_min_rotation_rad; })
      .number("keyframe.max_interval_s", "s", 0, kInf,
              "New pose node at the latest after this much odometry time.",
              [](O& o) -> double& { return o.keyframe_max_interval_s; })
      .number("prior.sigma_xy_m", "m", 1e-12, kInf,
              "Prior on the first pose's position (z too in se3): anchors the gauge.",
              [](O& o) -> double& { return o.prior_sigma_xy_m; })
      .number("prior.sigma_theta_rad", "rad", 1e-12, kInf,
              "Prior on the first pose's rotation (every axis in se3).",
              [](O& o) -> double& { return o.prior_sigma_theta_rad; })
      .enumeration<LossKind>("loss.relative_pose.kind", loss_names(),
                             "Robust loss of relative_pose factors.",
                             [](O& o) -> LossKind& { return o.loss_relative_pose.kind; })
      .number("loss.relative_pose.scale", "sigma", 1e-9, kInf,
              "Scale of the relative_pose loss, in standard deviations.",
              [](O& o) -> double& { return o.loss_relative_pose.scale; })
      .enumeration<LossKind>("loss.pose_fix.kind", loss_names(), "Robust loss of pose_fix factors.",
                             [](O& o) -> LossKind& { return o.loss_pose_fix.kind; })
      .number("loss.pose_fix.scale", "sigma", 1e-9, kInf,
              "Scale of the pose_fix loss, in standard deviations.",
              [](O& o) -> double& { return o.loss_pose_fix.scale; })
      .enumeration<LossKind>("loss.rssi.kind", loss_names(), "Robust loss of rssi factors.",
                             [](O& o) -> LossKind& { return o.loss_rssi.kind; })
      .number("loss.rssi.scale", "sigma", 1e-9, kInf,
              "Scale of the rssi loss, in standard deviations.",
              [](O& o) -> double& { return o.loss_rssi.scale; })
      .enumeration<LossKind>("loss.range.kind", loss_names(), "Robust loss of range factors.",
                             [](O& o) -> LossKind& { return o.loss_range.kind; })
      .number("loss.range.scale", "sigma", 1e-9, kInf,
              "Scale of the range loss, in standard deviations.",
              [](O& o) -> double& { return o.loss_range.scale; })
      .enumeration<LossKind>("loss.loop_closure.kind", loss_names(),
                             "Robust loss of loop_closure factors.",
                             [](O& o) -> LossKind& { return o.loss_loop_closure.kind; })
      .number("loss.loop_closure.scale", "sigma", 1e-9, kInf,
              "Scale of the loop_closure loss, in standard deviations.",
              [](O& o) -> double& { return o.loss_loop_closure.scale; })
      .integer("landmark.min_observations", "", 1, 1e6,
               "Readings buffered before a new landmark is initialised by trilateration (at "
               "least dim + 1 are used).",
               [](O& o) -> int& { return o.landmark_min_observations; })
      .number("landmark.min_baseline_m", "m", 0, kInf,
              "Spread (bounding-box diagonal) of the positions the buffered readings come from.",
              [](O& o) -> double& { return o.landmark_min_baseline_m; })
      .number("landmark.min_spread_m", "m", 0, kInf,
              "Standard deviation of the reading positions across their main direction: "
              "readings from a straight line cannot tell a landmark from its mirror image.",
              [](O& o) -> double& { return o.landmark_min_spread_m; })
      .number("landmark.max_init_dop", "", 0, kInf,
              "Largest dilution of precision (position σ / range σ) accepted from "
              "trilateration.",
              [](O& o) -> double& { return o.landmark_max_init_dop; })
      .integer("landmark.max_buffered", "", 0, 1e9,
               "With this many readings buffered, initialise at the best-effort point even if "
               "the geometry is poor (0 = wait for good geometry: a forced start from collinear "
               "positions can pick the mirror image, which a sliding window never undoes).",
               [](O& o) -> int& { return o.landmark_max_buffered; })
      .number("path_loss.p0_dbm", "dBm",
              "P(d0), received power at the reference distance (global value / prior mean).",
              [](O& o) -> double& { return o.path_loss.p0_dbm; })
      .number("path_loss.eta", "", 0.1, 10, "Path-loss exponent η (global value / prior mean).",
              [](O& o) -> double& { return o.path_loss.eta; })
      .number("path_loss.d0_m", "m", 1e-6, kInf, "Reference distance d0 of the path-loss model.",
              [](O& o) -> double& { return o.path_loss.d0_m; })
      .flag("path_loss.estimate", "Estimate [P(d0), η] per AP, with a prior toward the global values.",
            [](O& o) -> bool& { return o.path_loss_estimate; })
      .number("path_loss.p0_prior_sigma", "dB", 1e-9, kInf,
              "Prior σ of a per-AP P(d0) around path_loss.p0_dbm.",
              [](O& o) -> double& { return o.path_loss_p0_prior_sigma_db; })
      .number("path_loss.eta_prior_sigma", "", 1e-9, kInf,
              "Prior σ of a per-AP η around path_loss.eta.",
              [](O& o) -> double& { return o.path_loss_eta_prior_sigma; })
      .number("path_loss.min_distance_m", "m", 0, kInf,
              "Distance floor of the RSSI model (keeps it finite at the AP).",
              [](O& o) -> double& { return o.path_loss_min_distance_m; })
      .number("ap_height_m", "m", "se2 only: height of the APs above the receiver's plane.",
              [](O& o) -> double& { return o.ap_height_m; })
      .optional_path("map.file",
                     "Known landmarks, held constant (CSV with id/ap_id/bssid, x, y[, z, p0_dbm, "
                     "eta]; wifi_rssi's aps.csv and the simulator's are such files): entries "
                     "with a path loss are APs for Rssi, the others beacons for Range.",
                     [](O& o) -> std::optional<std::string>& { return o.map_file; })
      .integer("threads", "", 1, 256, "Ceres threads. 1 (default) makes runs bit-identical.",
               [](O& o) -> int& { return o.threads; })
      .integer("covariance.max_dense_size", "", 0, 1e9,
               "Largest problem (tangent size) for the DENSE_SVD covariance fallback.",
               [](O& o) -> int& { return o.covariance_max_dense_size; });
  return b;
}

}  // namespace

Schema GraphOptions::schema() { return binding().schema(); }

GraphOptions GraphOptions::from_config(const Config& c) {
  GraphOptions o = binding().read(c);
  o.solve_every = c.has("solve_every") ? static_cast<int>(c.get_int("solve_every"))
                                       : (o.mode == Mode::kSlidingWindow ? 1 : 10);
  return o;
}

}  // namespace wisp
