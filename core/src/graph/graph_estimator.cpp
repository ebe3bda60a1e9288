#include "graph/graph_estimator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include <Eigen/Eigenvalues>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "graph/factors.hpp"
#include "graph/model_factor.hpp"
#include "graph/information.hpp"
#include "wisp/landmark_init.hpp"
#include "graph/motion_accumulator.hpp"
#include "graph/pose_store.hpp"
#include "wisp/residuals/whitening.hpp"
#include "wisp/landmark_map.hpp"

namespace wisp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A landmark that never gets a usable geometry keeps only its newest readings.
constexpr size_t kMaxPendingReadings = 1000;
// The final solve in finish() may need more iterations than an incremental one.
constexpr int kMinFinalIterations = 100;

struct Factor {
  FactorType type;
  ceres::ResidualBlockId id = nullptr;  ///< nullptr once removed from the problem
  std::vector<double*> blocks;
};

struct Reading {
  PoseNode* node;
  double value;  ///< range (m) or RSSI (dBm)
  double sigma;
};

struct Landmark {
  bool ap = false;
  bool initialised = false;
  std::array<double, 3> position{};
  std::array<double, 2> path_loss{};  ///< [P(d0) dBm, η]
  std::vector<Reading> pending;       ///< buffered until initialised
  std::vector<Reading> attached;      ///< RSSI readings in the graph (for sigma_db)
  int observations = 0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(kNaN);
};

bool finite(const Pose3& p) { return p.t.allFinite() && p.q.coeffs().allFinite(); }

// The motion over k times the time of `delta` at the same velocity: translation and rotation
// angle scaled (exact for straight motion, first order in the turn for short steps).
Pose3 scaled_motion(const Pose3& delta, double k) {
  const Eigen::AngleAxisd aa(delta.q);
  return Pose3(k * delta.t, Eigen::Quaterniond(Eigen::AngleAxisd(k * aa.angle(), aa.axis())));
}

std::vector<double*> concat(std::vector<double*> a, const std::vector<double*>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Projector onto the null space of a symmetric PSD matrix (eigenvalues ≤ 1e-9 of the largest).
template <int N>
Eigen::Matrix<double, N, N> null_space_projector(const Eigen::Matrix<double, N, N>& info) {
  using Mat = Eigen::Matrix<double, N, N>;
  Eigen::SelfAdjointEigenSolver<Mat> eig(0.5 * (info + info.transpose()));
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  Mat p = Mat::Zero();
  for (int i = 0; i < N; ++i) {
    if (largest <= 0 || eig.eigenvalues()(i) <= 1e-9 * largest) {
      p += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose();
    }
  }
  return p;
}

}  // namespace

struct GraphEstimator::Impl {
  explicit Impl(const GraphOptions& o)
      : opt(o), se3(o.pose == GraphOptions::PoseType::kSe3), dim(se3 ? 3 : 2), poses(se3) {
    ceres::Problem::Options po;
    po.enable_fast_removal = true;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem = std::make_unique<ceres::Problem>(po);
    loss[static_cast<int>(FactorType::kRelativePose)] = make_loss(o.loss_relative_pose);
    loss[static_cast<int>(FactorType::kPoseFix)] = make_loss(o.loss_pose_fix);
    loss[static_cast<int>(FactorType::kRssi)] = make_loss(o.loss_rssi);
    loss[static_cast<int>(FactorType::kRange)] = make_loss(o.loss_range);
    loss[static_cast<int>(FactorType::kLoopClosure)] = make_loss(o.loss_loop_closure);

    init.dim = dim;
    init.min_observations = o.landmark_min_observations;
    init.min_baseline_m = o.landmark_min_baseline_m;
    init.max_dop = o.landmark_max_init_dop;
    init.min_spread_m = o.landmark_min_spread_m;
    init.max_buffered = o.landmark_max_buffered;
    init.path_loss = o.path_loss;
    init.min_distance_m = o.path_loss_min_distance_m;
    init.height_m = o.ap_height_m;
    if (o.map_file) add_known_landmarks(read_landmark_map(*o.map_file));
  }

  GraphOptions opt;
  bool se3;
  int dim;
  LandmarkInitOptions init;

  // Shared by the problem's blocks and factors, so declared before it (destroyed after it).
  ceres::EigenQuaternionManifold quaternion_manifold;
  std::unique_ptr<ceres::LossFunction> loss[kNumFactorTypes];
  std::unique_ptr<ceres::Problem> problem;

  PoseStore poses;
  MotionAccumulator motion;  ///< odometry since its base node
  bool odometry_seen = false;
  double odom_period = 0;  ///< duration of the last RelativePose
  double last_odom_t = 0;  ///< end of the odometry chain
  double frozen_before = -std::numeric_limits<double>::infinity();

  std::vector<Factor> factors;
  std::map<std::string, Landmark> beacons, aps;
  // landmarks() as of the last change (sensors may ask for the map at every scan).
  mutable std::optional<std::vector<LandmarkEstimate>> landmark_cache;

  // Bookkeeping for metrics().
  int nodes_since_solve = 0;
  std::array<int, kNumFactorTypes> factor_counts{};
  std::map<std::string, size_t> model_counts;  // by PoseResidualModel::type()
  int removed_factors = 0, skipped_constant = 0, dropped = 0, odometry_gaps = 0;
  // Measurements older than the newest one before them (a live link's late WiFi scan): they
  // attach to the node nearest their own time like any other, so the graph uses them where
  // they belong; counted so a run shows how many came late.
  int late = 0;
  double newest_t = -std::numeric_limits<double>::infinity();
  int forced_inits = 0, solves = 0, failed_solves = 0, cov_fallbacks = 0, cov_failures = 0;
  long solver_iterations = 0;
  double final_cost = kNaN;

  // --- parameter blocks -----------------------------------------------------------------

  // Landmarks of a given map: initialised from the start and constant.
  void add_known_landmarks(const std::vector<LandmarkEstimate>& known) {
    for (const LandmarkEstimate& k : known) {
      const bool ap = is_access_point(k);
      Landmark& lm = (ap ? aps : beacons)[k.id];
      lm.ap = ap;
      lm.initialised = true;
      lm.position = {k.position.x(), k.position.y(), se3 ? k.position.z() : 0.0};
      problem->AddParameterBlock(lm.position.data(), dim);
      problem->SetParameterBlockConstant(lm.position.data());
      if (ap) {
        lm.path_loss = {std::isfinite(k.p0_dbm) ? k.p0_dbm : opt.path_loss.p0_dbm,
                        std::isfinite(k.eta) ? k.eta : opt.path_loss.eta};
        problem->AddParameterBlock(lm.path_loss.data(), 2);
        problem->SetParameterBlockConstant(lm.path_loss.data());
      }
    }
  }

  void ensure_in_problem(const PoseNode& n) {
    const std::vector<double*> b = poses.blocks(n);
    if (problem->HasParameterBlock(b[0])) return;
    problem->AddParameterBlock(b[0], 3);
    if (se3) problem->AddParameterBlock(b[1], 4, &quaternion_manifold);
    if (n.frozen) {
      for (double* p : b) problem->SetParameterBlockConstant(p);
    }
  }

  PoseNode& create_node(double t, const Pose3& value) {
    const size_t before = poses.size();
    PoseNode& n = poses.insert(t, value);
    ensure_in_problem(n);
    if (poses.size() != before) ++nodes_since_solve;
    return n;
  }

  // Adds a factor unless every block it touches is constant (it could not change anything).
  void add_factor(FactorType type, ceres::CostFunction* cost, const std::vector<double*>& blocks,
                  std::initializer_list<PoseNode*> nodes) {
    std::unique_ptr<ceres::CostFunction> owned(cost);
    if (!owned) {
      ++dropped;
      return;
    }
    for (PoseNode* n : nodes) ensure_in_problem(*n);
    bool all_constant = true;
    for (double* b : blocks) all_constant = all_constant && problem->IsParameterBlockConstant(b);
    if (all_constant) {
      ++skipped_constant;
      return;
    }
    const ceres::ResidualBlockId id =
        problem->AddResidualBlock(owned.release(), loss[static_cast<int>(type)].get(), blocks);
    const size_t index = factors.size();
    factors.push_back({type, id, blocks});
    for (PoseNode* n : nodes) n->factors.push_back(index);
    ++factor_counts[static_cast<int>(type)];
  }

  // --- pose nodes ------------------------------------------------------------------------

  // The gauge prior on the first node. With a fix, only the directions it leaves free.
  void add_gauge_prior(PoseNode& n, const Matrix6d* fix_information) {
    const double ixy = 1.0 / (opt.prior_sigma_xy_m * opt.prior_sigma_xy_m);
    const double ith = 1.0 / (opt.prior_sigma_theta_rad * opt.prior_sigma_theta_rad);
    Matrix6d info = Matrix6d::Zero();
    if (se3) {
      Vector6d d;
      d << ixy, ixy, ixy, ith, ith, ith;
      info = d.asDiagonal();
      if (fix_information) {
        const Matrix6d p = null_space_projector<6>(*fix_information);
        info = p * info * p;
      }
    } else {
      Eigen::Matrix3d planar = Eigen::Vector3d(ixy, ixy, ith).asDiagonal();
      if (fix_information) {
        const Eigen::Matrix3d p = null_space_projector<3>(planar_block(*fix_information));
        planar = p * planar * p;
      }
      const int idx[3] = {0, 1, 5};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) info(idx[r], idx[c]) = planar(r, c);
    }
    if (info.cwiseAbs().maxCoeff() <= 0) return;
    add_factor(FactorType::kPrior, make_pose_fix_cost(se3, poses.pose(n), info), poses.blocks(n),
               {&n});
  }

  bool keyframe_due() const {
    return !motion.empty() && (motion.delta().t.norm() >= opt.keyframe_min_translation_m ||
                               motion.rotation_angle() >= opt.keyframe_min_rotation_rad ||
                               motion.t_end() - motion.t_base() >= opt.keyframe_max_interval_s);
  }

  // Turns the pending motion into a node at its end time, linked to its base node.
  PoseNode* flush_pending() {
    if (motion.empty()) return nullptr;
    PoseNode* base = poses.find(motion.t_base());
    PoseNode& n = create_node(motion.t_end(), poses.pose(*base).compose(motion.delta()));
    if (&n != base) {
      add_factor(FactorType::kRelativePose,
                 make_relative_pose_cost(se3, motion.delta(), motion.covariance()),
                 concat(poses.blocks(*base), poses.blocks(n)), {base, &n});
    }
    motion.restart(n.t);
    return &n;
  }

  // The node a measurement at time t attaches to: the nearest, after creating one at the end
  // of the pending odometry when that is nearer. nullptr before the first node.
  PoseNode* node_for(double t) {
    PoseNode* n = poses.nearest(t);
    if (!motion.empty() && (!n || std::abs(t - motion.t_end()) < std::abs(t - n->t))) {
      n = flush_pending();
    }
    return n;
  }

  // --- measurements ----------------------------------------------------------------------

  void add(const RelativePose& r) {
    const double period = r.t_to - r.t_from;
    if (!(period > 0) || !finite(r.delta) || !r.covariance.allFinite()) {
      ++dropped;
      return;
    }
    if (!odometry_seen) {
      odometry_seen = true;
      PoseNode* base = poses.nearest(r.t_from);
      if (!base || std::abs(base->t - r.t_from) > period) {
        const bool first = poses.empty();
        base = &create_node(r.t_from, first ? Pose3() : poses.pose(*poses.newest()));
        if (first) add_gauge_prior(*base, nullptr);
      }
      motion.restart(base->t);
      last_odom_t = r.t_from;
    }
    odom_period = period;
    const double eps = 1e-6 + 1e-3 * period;
    if (r.t_from >= last_odom_t - eps) {
      // Continues the chain (a forward gap is bridged as if the motion were continuous).
      if (r.t_from > last_odom_t + eps) ++odometry_gaps;
      motion.add(r);
      last_odom_t = r.t_to;
      if (keyframe_due()) flush_pending();
      return;
    }
    // Starts inside the chain: a second odometry source. A factor between the nearest nodes,
    // which are up to a period of either source away from its ends: its motion is rescaled to
    // their time span at constant velocity (and its covariance with it, as a random walk's).
    // Unscaled, 15 Hz vision and 10 Hz wheels pull the same nodes ~30 % apart.
    PoseNode* b = node_for(r.t_to);
    PoseNode* a = poses.nearest(r.t_from);
    if (!a || !b || !(b->t > a->t)) {
      ++dropped;
      return;
    }
    const double k = (b->t - a->t) / period;
    add_factor(FactorType::kRelativePose,
               make_relative_pose_cost(se3, scaled_motion(r.delta, k), r.covariance * k),
               concat(poses.blocks(*a), poses.blocks(*b)), {a, b});
  }

  void add(const PoseFix& f) {
    if (!finite(f.pose) || !f.information.allFinite()) {
      ++dropped;
      return;
    }
    PoseNode* n = node_for(f.t);
    // Without odometry (or with odometry stalled for two periods) the fix makes its own node.
    const double tol = odometry_seen ? odom_period : 1e-9;
    const bool stalled = !odometry_seen || f.t > last_odom_t + 2 * odom_period;
    if (!n || (stalled && std::abs(n->t - f.t) > tol)) {
      const bool first = poses.empty();
      n = &create_node(f.t, f.pose);
      if (first) add_gauge_prior(*n, &f.information);
    }
    add_factor(FactorType::kPoseFix, make_pose_fix_cost(se3, f.pose, f.information),
               poses.blocks(*n), {n});
  }

  void add(const Range& m) {
    add_landmark_reading(beacons, m.landmark_id, false, m.t, m.range_m, m.sigma_m);
  }
  void add(const Rssi& m) { add_landmark_reading(aps, m.ap_id, true, m.t, m.rssi_dbm, m.sigma_db); }

  // A range or RSSI reading of a landmark, on the node nearest its time; a non-finite value,
  // a sigma that is not positive or a time with no node drops it (and makes no landmark).
  template <typename Landmarks>
  void add_landmark_reading(Landmarks& landmarks, const std::string& id, bool rssi, double t,
                            double value, double sigma) {
    PoseNode* n = std::isfinite(value) && sigma > 0 ? node_for(t) : nullptr;
    if (!n) {
      ++dropped;
      return;
    }
    add_reading(landmarks[id], rssi, {n, value, sigma});
  }

  // A plugin's measurement type: on the nodes nearest its times, as Range readings attach.
  void add(const ModelMeasurement& m) {
    if (!m.model || static_cast<int>(m.times.size()) != m.model->pose_count()) {
      ++dropped;
      return;
    }
    std::vector<PoseNode*> nodes;
    for (double t : m.times) {
      PoseNode* n = std::isfinite(t) ? node_for(t) : nullptr;
      if (!n) {
        ++dropped;
        return;
      }
      nodes.push_back(n);
    }
    std::vector<double*> blocks;
    for (PoseNode* n : nodes) {
      const std::vector<double*> b = poses.blocks(*n);
      blocks.insert(blocks.end(), b.begin(), b.end());
    }
    ++model_counts[m.model->type()];
    if (nodes.size() == 1)
      add_factor(FactorType::kModel, make_model_cost(se3, m.model), blocks, {nodes[0]});
    else
      add_factor(FactorType::kModel, make_model_cost(se3, m.model), blocks, {nodes[0], nodes[1]});
  }

  void add(const LoopClosure& m) {
    if (!finite(m.relative) || !m.covariance.allFinite()) {
      ++dropped;
      return;
    }
    PoseNode* b = node_for(m.t_b);
    PoseNode* a = node_for(m.t_a);
    if (!a || !b || a == b) {
      ++dropped;
      return;
    }
    add_factor(FactorType::kLoopClosure, make_relative_pose_cost(se3, m.relative, m.covariance),
               concat(poses.blocks(*a), poses.blocks(*b)), {a, b});
  }

  // --- landmarks -------------------------------------------------------------------------

  void add_reading(Landmark& lm, bool ap, const Reading& r) {
    lm.ap = ap;
    ++lm.observations;
    if (lm.initialised) {
      add_landmark_factor(lm, r);
      return;
    }
    lm.pending.push_back(r);
    if (lm.pending.size() > kMaxPendingReadings) {
      // Keep every other reading rather than dropping the oldest: the spread of positions is
      // what makes the geometry good enough to initialise.
      std::vector<Reading> kept;
      for (size_t i = 0; i < lm.pending.size(); i += 2) kept.push_back(lm.pending[i]);
      lm.pending = std::move(kept);
    }
    try_initialise(lm);
  }

  void try_initialise(Landmark& lm) {
    std::vector<BufferedReading> readings;
    readings.reserve(lm.pending.size());
    for (const Reading& r : lm.pending) {
      const double* p = r.node->position();
      readings.push_back({Eigen::Vector3d(p[0], p[1], se3 ? p[2] : 0.0), r.value, r.sigma});
    }
    const std::optional<LandmarkInit> start = initialise_landmark(readings, lm.ap, init);
    if (!start) return;
    if (start->forced) ++forced_inits;
    lm.position = {start->position.x(), start->position.y(), se3 ? start->position.z() : 0.0};
    problem->AddParameterBlock(lm.position.data(), dim);
    if (lm.ap) {
      lm.path_loss = {opt.path_loss.p0_dbm, opt.path_loss.eta};
      problem->AddParameterBlock(lm.path_loss.data(), 2);
      if (opt.path_loss_estimate) {
        add_factor(FactorType::kPathLossPrior, make_path_loss_prior_cost(opt),
                   {lm.path_loss.data()}, {});
      } else {
        problem->SetParameterBlockConstant(lm.path_loss.data());
      }
    }
    lm.initialised = true;
    for (const Reading& r : lm.pending) add_landmark_factor(lm, r);
    lm.pending.clear();
    lm.pending.shrink_to_fit();
  }

  void add_landmark_factor(Landmark& lm, const Reading& r) {
    landmark_cache.reset();
    if (lm.ap) {
      add_factor(FactorType::kRssi, make_rssi_cost(se3, r.value, r.sigma, opt),
                 {r.node->position(), lm.position.data(), lm.path_loss.data()}, {r.node});
      lm.attached.push_back(r);
    } else {
      add_factor(FactorType::kRange, make_range_cost(se3, r.value, r.sigma),
                 {r.node->position(), lm.position.data()}, {r.node});
    }
  }

  const Landmark* find_landmark(const std::string& id) const {
    for (const auto* m : {&beacons, &aps}) {
      auto it = m->find(id);
      if (it != m->end() && it->second.initialised) return &it->second;
    }
    return nullptr;
  }

  // --- solving ---------------------------------------------------------------------------

  // Sliding window: hold nodes older than window_s before the newest constant, drop factors
  // that no longer touch a variable, and blocks that no longer have a factor.
  void freeze_old_nodes() {
    const PoseNode* newest = poses.newest();
    if (!newest) return;
    const double cutoff = newest->t - opt.window_s;
    auto& nodes = poses.nodes();
    for (auto it = nodes.lower_bound(frozen_before); it != nodes.end() && it->first < cutoff;
         ++it) {
      PoseNode& n = it->second;
      if (n.frozen) continue;
      n.frozen = true;
      const std::vector<double*> b = poses.blocks(n);
      if (!problem->HasParameterBlock(b[0])) continue;
      for (double* p : b) problem->SetParameterBlockConstant(p);
      bool active = false;
      for (size_t fi : n.factors) {
        Factor& f = factors[fi];
        if (!f.id) continue;
        bool all_constant = true;
        for (double* p : f.blocks)
          all_constant = all_constant && problem->IsParameterBlockConstant(p);
        if (all_constant) {
          problem->RemoveResidualBlock(f.id);
          f.id = nullptr;
          ++removed_factors;
        } else {
          active = true;
        }
      }
      if (!active) {
        for (double* p : b) problem->RemoveParameterBlock(p);
      }
    }
    frozen_before = std::max(frozen_before, cutoff);
  }

  // Every variable block with its size, in a fixed order (for undoing a failed solve).
  std::vector<std::pair<double*, int>> variable_blocks() {
    std::vector<std::pair<double*, int>> out;
    auto& nodes = poses.nodes();
    for (auto it = nodes.lower_bound(frozen_before); it != nodes.end(); ++it) {
      if (it->second.frozen) continue;
      out.emplace_back(it->second.x.data(), se3 ? 7 : 3);
    }
    for (auto* m : {&beacons, &aps}) {
      for (auto& [id, lm] : *m) {
        if (!lm.initialised) continue;
        out.emplace_back(lm.position.data(), 3);
        out.emplace_back(lm.path_loss.data(), 2);
      }
    }
    return out;
  }

  ceres::Solver::Options solver_options(int iterations) const {
    ceres::Solver::Options so;
    so.max_num_iterations = iterations;
    so.num_threads = opt.threads;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    } else {
      so.linear_solver_type = ceres::DENSE_QR;
    }
    return so;
  }

  bool solve(int iterations) {
    if (opt.mode == GraphOptions::Mode::kSlidingWindow) freeze_old_nodes();
    nodes_since_solve = 0;
    if (problem->NumResidualBlocks() == 0) return true;

    const std::vector<std::pair<double*, int>> blocks = variable_blocks();
    std::vector<double> saved;
    for (const auto& [p, n] : blocks) saved.insert(saved.end(), p, p + n);

    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(iterations), problem.get(), &summary);
    ++solves;
    solver_iterations +=
        std::max(0, summary.num_successful_steps) + std::max(0, summary.num_unsuccessful_steps);

    bool ok = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
    for (const auto& [p, n] : blocks) {
      for (int i = 0; ok && i < n; ++i) ok = std::isfinite(p[i]);
    }
    if (!ok) {
      size_t k = 0;
      for (const auto& [p, n] : blocks) {
        std::copy(saved.begin() + k, saved.begin() + k + n, p);
        k += n;
      }
      ++failed_solves;
      return false;
    }
    final_cost = summary.final_cost;
    poses.tidy(frozen_before);
    landmark_cache.reset();
    return true;
  }

  void compute_covariances() {
    std::vector<double*> blocks;
    std::vector<Landmark*> owners;
    for (auto* m : {&beacons, &aps}) {
      for (auto& [id, lm] : *m) {
        if (!lm.initialised) continue;
        blocks.push_back(lm.position.data());
        owners.push_back(&lm);
      }
    }
    if (blocks.empty()) return;
    std::vector<Eigen::MatrixXd> covs;
    const CovarianceOutcome outcome = wisp::compute_covariances(
        problem.get(), blocks, {opt.threads, opt.covariance_max_dense_size}, &covs);
    if (outcome == CovarianceOutcome::kDenseSvd) ++cov_fallbacks;
    if (outcome == CovarianceOutcome::kFailed) ++cov_failures;
    for (size_t i = 0; i < owners.size(); ++i) {
      Eigen::Matrix3d c = Eigen::Matrix3d::Constant(kNaN);
      if (covs[i].rows() == dim && covs[i].allFinite()) {
        c.setZero();  // se2: the height is an assumption, not an estimate
        c.topLeftCorner(dim, dim) = covs[i];
      }
      owners[i]->covariance = c;
    }
    landmark_cache.reset();
  }

  std::vector<ceres::ResidualBlockId> active_factors(const PoseNode& n) const {
    std::vector<ceres::ResidualBlockId> ids;
    for (size_t fi : n.factors) {
      if (factors[fi].id) ids.push_back(factors[fi].id);
    }
    return ids;
  }
};

GraphEstimator::GraphEstimator(const Config& config)
    : GraphEstimator(GraphOptions::from_config(config)) {}

GraphEstimator::GraphEstimator(const GraphOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

GraphEstimator::~GraphEstimator() = default;

Schema GraphEstimator::schema() { return GraphOptions::schema(); }

const GraphOptions& GraphEstimator::options() const { return impl_->opt; }

void GraphEstimator::add(const Measurement& measurement) {
  const double t = measurement_time(measurement);
  if (t < impl_->newest_t) ++impl_->late;
  impl_->newest_t = std::max(impl_->newest_t, t);
  std::visit([this](const auto& m) { impl_->add(m); }, measurement);
}

void GraphEstimator::update() {
  if (impl_->opt.solve_every > 0 && impl_->nodes_since_solve >= impl_->opt.solve_every) solve();
}

void GraphEstimator::finish() {
  impl_->flush_pending();
  impl_->solve(std::max(impl_->opt.max_iterations, kMinFinalIterations));
  compute_covariances();
}

bool GraphEstimator::solve() { return impl_->solve(impl_->opt.max_iterations); }

void GraphEstimator::compute_covariances() { impl_->compute_covariances(); }

std::optional<StampedPose> GraphEstimator::latest_pose() const {
  const PoseNode* n = impl_->poses.newest();
  if (!n) return std::nullopt;
  return StampedPose{n->t, impl_->poses.pose(*n)};
}

std::optional<Pose3> GraphEstimator::pose_at(double t) const {
  if (impl_->poses.empty()) return std::nullopt;
  return impl_->poses.interpolate(t);
}

Trajectory GraphEstimator::trajectory() const { return impl_->poses.trajectory(); }

std::vector<LandmarkEstimate> GraphEstimator::landmarks() const {
  const Impl& m = *impl_;
  if (m.landmark_cache) return *m.landmark_cache;
  std::vector<LandmarkEstimate> out;
  for (const auto* map : {&m.beacons, &m.aps}) {
    for (const auto& [id, lm] : *map) {
      if (!lm.initialised) continue;
      LandmarkEstimate e;
      e.id = id;
      e.position = Eigen::Vector3d(lm.position[0], lm.position[1],
                                   m.se3 ? lm.position[2] : (lm.ap ? m.opt.ap_height_m : 0.0));
      e.covariance = lm.covariance;
      e.observations = lm.observations;
      if (lm.ap) {
        e.p0_dbm = lm.path_loss[0];
        e.eta = lm.path_loss[1];
        double sum_sq = 0;
        for (const Reading& r : lm.attached) {
          const double d = rssi_residual_db(m.se3, r.value, r.node->position(), lm.position.data(),
                                            lm.path_loss.data(), m.opt);
          sum_sq += d * d;
        }
        if (!lm.attached.empty()) e.sigma_db = std::sqrt(sum_sq / lm.attached.size());
      }
      out.push_back(std::move(e));
    }
  }
  std::stable_sort(
      out.begin(), out.end(),
      [](const LandmarkEstimate& a, const LandmarkEstimate& b) { return a.id < b.id; });
  m.landmark_cache = out;
  return out;
}

double GraphEstimator::smallest_eigenvalue() const {
  const PoseNode* n = impl_->poses.newest();
  if (!n) return std::numeric_limits<double>::quiet_NaN();
  return smallest_information_eigenvalue(impl_->problem.get(), impl_->poses.blocks(*n),
                                         impl_->active_factors(*n), impl_->opt.threads);
}

double GraphEstimator::smallest_eigenvalue(const std::vector<double*>& blocks) const {
  const std::set<const double*> wanted(blocks.begin(), blocks.end());
  std::vector<ceres::ResidualBlockId> ids;
  for (const Factor& f : impl_->factors) {
    if (!f.id) continue;
    for (const double* b : f.blocks) {
      if (wanted.count(b)) {
        ids.push_back(f.id);
        break;
      }
    }
  }
  return smallest_information_eigenvalue(impl_->problem.get(), blocks, ids, impl_->opt.threads);
}

std::vector<double*> GraphEstimator::pose_blocks(double t) const {
  const PoseNode* n = impl_->poses.nearest(t);
  if (!n) return {};
  return impl_->poses.blocks(*n);
}

double* GraphEstimator::landmark_block(const std::string& id) const {
  const Landmark* lm = impl_->find_landmark(id);
  return lm ? const_cast<double*>(lm->position.data()) : nullptr;
}

Metrics GraphEstimator::metrics() const {
  const Impl& m = *impl_;
  Metrics out;
  out["nodes"] = static_cast<double>(m.poses.size());
  out["factors_active"] = m.problem->NumResidualBlocks();
  for (int i = 0; i < kNumFactorTypes; ++i) {
    out[std::string("factors.") + to_string(static_cast<FactorType>(i))] = m.factor_counts[i];
  }
  for (const auto& [type, n] : m.model_counts) out["factors.model." + type] = static_cast<double>(n);
  out["factors_removed"] = m.removed_factors;
  out["factors_skipped_constant"] = m.skipped_constant;
  int initialised = 0, pending = 0;
  for (const auto* map : {&m.beacons, &m.aps}) {
    for (const auto& [id, lm] : *map) (lm.initialised ? initialised : pending) += 1;
  }
  out["landmarks"] = initialised;
  out["landmarks_pending"] = pending;
  out["landmarks_forced_init"] = m.forced_inits;
  out["solves"] = m.solves;
  out["solves_failed"] = m.failed_solves;
  out["solver_iterations"] = static_cast<double>(m.solver_iterations);
  out["final_cost"] = m.final_cost;
  out["measurements_dropped"] = m.dropped;
  out["late_measurements"] = m.late;
  out["odometry_gaps"] = m.odometry_gaps;
  out["covariance_fallbacks"] = m.cov_fallbacks;
  out["covariance_failures"] = m.cov_failures;
  return out;
}

const PluginDescriptor& graph_estimator_descriptor() {
  static const PluginDescriptor descriptor{
      WISP_API_VERSION,
      EIGEN_MAX_ALIGN_BYTES,
      PluginKind::kEstimator,
      "graph",
      "0.1.0",
      "Ceres factor graph over poses, landmarks and path loss (batch or sliding window)",
      &GraphEstimator::schema,
      [](const Config& config) -> std::unique_ptr<Plugin> {
        return std::make_unique<GraphEstimator>(config);
      }};
  return descriptor;
}

}  // namespace wisp
