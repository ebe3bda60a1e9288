#include "graph/graph_options.hpp"

#include <limits>

namespace wisp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The measurement types that carry their own robust loss, with their defaults.
struct LossKey {
  const char* type;
  LossOptions GraphOptions::*member;
};
constexpr LossKey kLossKeys[] = {
    {"relative_pose", &GraphOptions::loss_relative_pose},
    {"pose_fix", &GraphOptions::loss_pose_fix},
    {"rssi", &GraphOptions::loss_rssi},
    {"range", &GraphOptions::loss_range},
    {"loop_closure", &GraphOptions::loss_loop_closure},
};

const char* loss_name(LossOptions::Kind kind) {
  switch (kind) {
    case LossOptions::Kind::kHuber:
      return "huber";
    case LossOptions::Kind::kCauchy:
      return "cauchy";
    default:
      return "none";
  }
}

LossOptions::Kind parse_loss(const std::string& name) {
  if (name == "huber") return LossOptions::Kind::kHuber;
  if (name == "cauchy") return LossOptions::Kind::kCauchy;
  return LossOptions::Kind::kNone;
}

std::string number(double v) {
  std::string s = std::to_string(v);
  // std::to_string prints 6 decimals; trim zeros so defaults read as written ("0.25").
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

Schema GraphOptions::schema() {
  const GraphOptions d;
  Schema s;
  s.add("pose", ValueType::kEnum, "se2", "",
        "Pose parameterisation: se2 ([x y θ] a node, planar) or se3 (translation + quaternion).")
      .one_of({"se2", "se3"});
  s.add("mode", ValueType::kEnum, "batch", "",
        "batch: every node stays variable. sliding_window: nodes older than window_s before the "
        "newest are held constant (a fixed-lag smoother by conditioning, not marginalisation).")
      .one_of({"batch", "sliding_window"});
  s.add("window_s", ValueType::kDouble, number(d.window_s), "s",
        "Sliding-window length before the newest node (sliding_window mode).")
      .range(0, kInf);
  s.optional("solve_every", ValueType::kInt, "nodes",
             "Optimise after this many new pose nodes; 0 = only at the end. Default: 1 in "
             "sliding_window mode, 10 in batch mode.")
      .range(0, 1e9);
  s.add("max_iterations", ValueType::kInt, std::to_string(d.max_iterations), "",
        "Ceres iterations per solve.")
      .range(1, 1e6);
  s.add("keyframe.min_translation_m", ValueType::kDouble, number(d.keyframe_min_translation_m), "m",
        "New pose node once the odometry since the last node has moved this far.")
      .range(0, kInf);
  s.add("keyframe.min_rotation_rad", ValueType::kDouble, number(d.keyframe_min_rotation_rad), "rad",
        "New pose node once the odometry since the last node has turned this much.")
      .range(0, kInf);
  s.add("keyframe.max_interval_s", ValueType::kDouble, number(d.keyframe_max_interval_s), "s",
        "New pose node at the latest after this much odometry time.")
      .range(0, kInf);
  s.add("prior.sigma_xy_m", ValueType::kDouble, "0.001", "m",
        "Prior on the first pose's position (z too in se3): anchors the gauge.")
      .range(1e-12, kInf);
  s.add("prior.sigma_theta_rad", ValueType::kDouble, "0.001", "rad",
        "Prior on the first pose's rotation (every axis in se3).")
      .range(1e-12, kInf);
  for (const LossKey& k : kLossKeys) {
    const LossOptions& def = d.*(k.member);
    const std::string base = std::string("loss.") + k.type;
    s.add(base + ".kind", ValueType::kEnum, loss_name(def.kind), "",
          std::string("Robust loss of ") + k.type + " factors.")
        .one_of({"none", "huber", "cauchy"});
    s.add(base + ".scale", ValueType::kDouble, number(def.scale), "sigma",
          std::string("Scale of the ") + k.type + " loss, in standard deviations.")
        .range(1e-9, kInf);
  }
  s.add("landmark.min_observations", ValueType::kInt, std::to_string(d.landmark_min_observations),
        "",
        "Readings buffered before a new landmark is initialised by trilateration (at least "
        "dim + 1 are used).")
      .range(1, 1e6);
  s.add("landmark.min_baseline_m", ValueType::kDouble, number(d.landmark_min_baseline_m), "m",
        "Spread (bounding-box diagonal) of the positions the buffered readings come from.")
      .range(0, kInf);
  s.add("landmark.min_spread_m", ValueType::kDouble, number(d.landmark_min_spread_m), "m",
        "Standard deviation of the reading positions across their main direction: readings "
        "from a straight line cannot tell a landmark from its mirror image.")
      .range(0, kInf);
  s.add("landmark.max_init_dop", ValueType::kDouble, number(d.landmark_max_init_dop), "",
        "Largest dilution of precision (position σ / range σ) accepted from trilateration.")
      .range(0, kInf);
  s.add("landmark.max_buffered", ValueType::kInt, std::to_string(d.landmark_max_buffered), "",
        "With this many readings buffered, initialise at the best-effort point even if the "
        "geometry is poor (0 = wait for good geometry: a forced start from collinear "
        "positions can pick the mirror image, which a sliding window never undoes).")
      .range(0, 1e9);
  s.add("path_loss.p0_dbm", ValueType::kDouble, number(d.path_loss.p0_dbm), "dBm",
        "P(d0), received power at the reference distance (global value / prior mean).");
  s.add("path_loss.eta", ValueType::kDouble, number(d.path_loss.eta), "",
        "Path-loss exponent η (global value / prior mean).")
      .range(0.1, 10);
  s.add("path_loss.d0_m", ValueType::kDouble, number(d.path_loss.d0_m), "m",
        "Reference distance d0 of the path-loss model.")
      .range(1e-6, kInf);
  s.add("path_loss.estimate", ValueType::kBool, "false", "",
        "Estimate [P(d0), η] per AP, with a prior toward the global values.");
  s.add("path_loss.p0_prior_sigma", ValueType::kDouble, number(d.path_loss_p0_prior_sigma_db), "dB",
        "Prior σ of a per-AP P(d0) around path_loss.p0_dbm.")
      .range(1e-9, kInf);
  s.add("path_loss.eta_prior_sigma", ValueType::kDouble, number(d.path_loss_eta_prior_sigma), "",
        "Prior σ of a per-AP η around path_loss.eta.")
      .range(1e-9, kInf);
  s.add("path_loss.min_distance_m", ValueType::kDouble, number(d.path_loss_min_distance_m), "m",
        "Distance floor of the RSSI model (keeps it finite at the AP).")
      .range(0, kInf);
  s.add("ap_height_m", ValueType::kDouble, number(d.ap_height_m), "m",
        "se2 only: height of the APs above the receiver's plane.");
  s.optional("map.file", ValueType::kPath, "",
             "Known landmarks, held constant (CSV with id/ap_id/bssid, x, y[, z, p0_dbm, eta]; "
             "wifi_rssi's aps.csv and the simulator's are such files): entries with a path loss "
             "are APs for Rssi, the others beacons for Range.");
  s.add("threads", ValueType::kInt, "1", "", "Ceres threads. 1 (default) makes runs bit-identical.")
      .range(1, 256);
  s.add("covariance.max_dense_size", ValueType::kInt, std::to_string(d.covariance_max_dense_size),
        "", "Largest problem (tangent size) for the DENSE_SVD covariance fallback.")
      .range(0, 1e9);
  return s;
}

GraphOptions GraphOptions::from_config(const Config& c) {
  GraphOptions o;
  o.pose = c.get_string("pose") == "se3" ? PoseType::kSe3 : PoseType::kSe2;
  o.mode = c.get_string("mode") == "sliding_window" ? Mode::kSlidingWindow : Mode::kBatch;
  o.window_s = c.get_double("window_s");
  o.solve_every = c.has("solve_every") ? static_cast<int>(c.get_int("solve_every"))
                                       : (o.mode == Mode::kSlidingWindow ? 1 : 10);
  o.max_iterations = static_cast<int>(c.get_int("max_iterations"));
  o.keyframe_min_translation_m = c.get_double("keyframe.min_translation_m");
  o.keyframe_min_rotation_rad = c.get_double("keyframe.min_rotation_rad");
  o.keyframe_max_interval_s = c.get_double("keyframe.max_interval_s");
  o.prior_sigma_xy_m = c.get_double("prior.sigma_xy_m");
  o.prior_sigma_theta_rad = c.get_double("prior.sigma_theta_rad");
  for (const LossKey& k : kLossKeys) {
    const std::string base = std::string("loss.") + k.type;
    (o.*(k.member)).kind = parse_loss(c.get_string(base + ".kind"));
    (o.*(k.member)).scale = c.get_double(base + ".scale");
  }
  o.landmark_min_observations = static_cast<int>(c.get_int("landmark.min_observations"));
  o.landmark_min_baseline_m = c.get_double("landmark.min_baseline_m");
  o.landmark_min_spread_m = c.get_double("landmark.min_spread_m");
  o.landmark_max_init_dop = c.get_double("landmark.max_init_dop");
  o.landmark_max_buffered = static_cast<int>(c.get_int("landmark.max_buffered"));
  o.path_loss.p0_dbm = c.get_double("path_loss.p0_dbm");
  o.path_loss.eta = c.get_double("path_loss.eta");
  o.path_loss.d0_m = c.get_double("path_loss.d0_m");
  o.path_loss_estimate = c.get_bool("path_loss.estimate");
  o.path_loss_p0_prior_sigma_db = c.get_double("path_loss.p0_prior_sigma");
  o.path_loss_eta_prior_sigma = c.get_double("path_loss.eta_prior_sigma");
  o.path_loss_min_distance_m = c.get_double("path_loss.min_distance_m");
  o.ap_height_m = c.get_double("ap_height_m");
  o.threads = static_cast<int>(c.get_int("threads"));
  if (c.has("map.file")) o.map_file = c.get_path("map.file");
  o.covariance_max_dense_size = static_cast<int>(c.get_int("covariance.max_dense_size"));
  return o;
}

}  // namespace wisp
