// ATE and RPE as evo computes them (evo/core/sync.py, filters.py, geometry.py, metrics.py),
// so that numbers from `wisp eval` and `evo_ape` / `evo_rpe` can be compared directly.
//
// Association (evo's associate_trajectories): the SHORTER trajectory is iterated (the
// estimate when both have the same length); each of its stamps takes the nearest stamp of
// the other, the first one on a tie, and the pair is kept when the difference is at most
// max_diff. A stamp of the longer trajectory may therefore be used by several pairs; evo does
// not de-duplicate and neither do we. Pairs come out in the order of the iterated trajectory.
// The offset is added to the estimate's stamps, or subtracted from the reference's when the
// reference is the longer one, exactly as evo applies it.
//
// RPE pair selection (evo's consecutive pairs, computed on the aligned estimate):
//  - frames: indices 0, d, 2d, ...; pairs join successive indices.
//  - metres: the distance between successive estimate positions is summed; each time the
//    sum reaches delta that index is recorded and the sum restarts at 0. Pairs join
//    successive recorded indices. As in evo's filter_pairs_by_path, index 0 is not recorded
//    (the first pair starts where the first delta is reached).
//  - seconds: the same rule with the time elapsed between successive matched poses (evo has
//    no time unit for RPE; this is its path rule with time in place of distance).
//  - degrees, radians (evo's filter_pairs_by_angle): the rotation angle between successive
//    poses is summed (in radians, delta converted); when the sum reaches delta the pair
//    (start, here) is taken and the next pair starts here. The first pair starts at index 0.
// All pairs (evo's --all_pairs): frames, (i, i + delta) for every i; metres, for every i the
// later pose whose travelled distance from i is nearest delta (first on a tie), kept when
// within delta_tol·delta; seconds the same with time; angles, every j > i whose rotation
// angle from i is within delta_tol·delta of delta.
#include "wisp/evaluation.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "wisp/error.hpp"

namespace wisp {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The angle of a unit quaternion, in [0, pi]: atan2 keeps small angles exact.
double rotation_angle(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

// The pose relations of an error pose E (see evaluation.hpp).
double error_of(const Pose3& E, PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTransPart:
    case PoseRelation::kPointDistance:
      return E.t.norm();
    case PoseRelation::kRotPart:
      return (E.q.toRotationMatrix() - Eigen::Matrix3d::Identity()).norm();
    case PoseRelation::kFull:
      return std::sqrt((E.q.toRotationMatrix() - Eigen::Matrix3d::Identity()).squaredNorm() +
                       E.t.squaredNorm());
    case PoseRelation::kAngleDeg:
      return rotation_angle(E.q) * (180.0 / kPi);
    case PoseRelation::kAngleRad:
      return rotation_angle(E.q);
  }
  return 0.0;
}

// Rotation angle from pose a to pose b, radians.
double angle_between(const Pose3& a, const Pose3& b) {
  return error_of(a.between(b), PoseRelation::kAngleRad);
}

// --- association ----------------------------------------------------------------------------

// Index of the first element of `stamps` nearest to `x`, as numpy's argmin(|stamps - x|).
size_t nearest_brute_force(const std::vector<double>& stamps, double x) {
  size_t best = 0;
  for (size_t j = 1; j < stamps.size(); ++j) {
    if (std::abs(stamps[j] - x) < std::abs(stamps[best] - x)) best = j;
  }
  return best;
}

// The same answer in O(log n) for non-decreasing stamps (kFirstIndex is argmin's tie rule).
size_t nearest_sorted(const std::vector<double>& stamps, double x) {
  return *nearest_index_in_time(stamps, x, [](double s) { return s; }, TimeTie::kFirstIndex);
}

std::vector<double> stamps_of(const Trajectory& trajectory, double offset) {
  std::vector<double> stamps;
  stamps.reserve(trajectory.size());
  for (const StampedPose& s : trajectory) stamps.push_back(s.t + offset);
  return stamps;
}

// --- matching and alignment -------------------------------------------------------------------

struct Matched {
  Trajectory reference, estimate;
};

Matched match_poses(const Trajectory& reference, const Trajectory& estimate, double max_time_diff_s,
                    bool match_by_index, double time_offset_s) {
  Matched m;
  if (match_by_index) {
    if (reference.size() != estimate.size()) {
      throw DataError("matching by index needs trajectories of equal length, found " +
                      std::to_string(reference.size()) + " reference and " +
                      std::to_string(estimate.size()) + " estimate poses");
    }
    m.reference = reference;
    m.estimate = estimate;
    return m;
  }
  for (const auto& [r, e] : associate(reference, estimate, max_time_diff_s, time_offset_s)) {
    m.reference.push_back(reference[r]);
    m.estimate.push_back(estimate[e]);
  }
  return m;
}

bool is_umeyama(Alignment a) {
  return a == Alignment::kSE3 || a == Alignment::kSim3 || a == Alignment::kScale;
}

void require_matches(size_t matched, Alignment alignment, double max_time_diff_s,
                     bool match_by_index) {
  const size_t needed = is_umeyama(alignment) ? 3 : 2;
  // (se2 and sim2 are determined by two distinct points.)
  if (matched >= needed) return;
  std::string how = match_by_index ? "by index" : "within " + number(max_time_diff_s) + " s";
  throw DataError("expected at least " + std::to_string(needed) + " poses matched " + how +
                  " for alignment '" + to_string(alignment) + "', found " +
                  std::to_string(matched));
}

Eigen::Matrix3Xd positions(const Trajectory& trajectory) {
  Eigen::Matrix3Xd p(3, trajectory.size());
  for (size_t i = 0; i < trajectory.size(); ++i)
    p.col(static_cast<Eigen::Index>(i)) = trajectory[i].pose.t;
  return p;
}

// evo refuses Umeyama when the cross-covariance has rank < 2 (all points on a line or in
// one spot): the rotation is then not determined. Same test, same threshold.
void require_non_degenerate(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst) {
  const Eigen::Matrix3Xd src_c = src.colwise() - src.rowwise().mean();
  const Eigen::Matrix3Xd dst_c = dst.colwise() - dst.rowwise().mean();
  const Eigen::Matrix3d sigma = dst_c * src_c.transpose() / static_cast<double>(src.cols());
  const Eigen::Vector3d d = Eigen::JacobiSVD<Eigen::Matrix3d>(sigma).singularValues();
  const auto rank = (d.array() > std::numeric_limits<double>::epsilon()).count();
  if (rank < 2) {
    throw DataError(
        "expected matched positions that are not all on one line for Umeyama "
        "alignment, found a position cross-covariance of rank " +
        std::to_string(rank));
  }
}

Similarity3 umeyama_alignment(const Trajectory& reference, const Trajectory& estimate,
                              bool with_scale) {
  const Eigen::Matrix3Xd src = positions(estimate), dst = positions(reference);
  require_non_degenerate(src, dst);
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, with_scale);
  Similarity3 s;
  s.scale = with_scale ? T.block<3, 1>(0, 0).norm() : 1.0;
  s.rotation = T.topLeftCorner<3, 3>() / s.scale;
  s.translation = T.topRightCorner<3, 1>();
  return s;
}

// The same fit in the xy plane: a rotation about z, a translation in x and y (z untouched).
Similarity3 planar_alignment(const Trajectory& reference, const Trajectory& estimate,
                             bool with_scale) {
  const Eigen::Matrix2Xd src = positions(estimate).topRows<2>();
  const Eigen::Matrix2Xd dst = positions(reference).topRows<2>();
  const Eigen::Vector2d spread = (src.colwise() - src.rowwise().mean()).rowwise().norm();
  if (!(spread.maxCoeff() > 0))
    throw DataError("expected matched positions that are not all in one spot for a planar "
                    "alignment, found them all at one point");
  const Eigen::Matrix3d T = Eigen::umeyama(src, dst, with_scale);
  Similarity3 s;
  s.scale = with_scale ? T.block<2, 1>(0, 0).norm() : 1.0;
  s.rotation.topLeftCorner<2, 2>() = T.topLeftCorner<2, 2>() / s.scale;
  s.translation.head<2>() = T.topRightCorner<2, 1>();
  return s;
}

// T = Q_0 · P_0⁻¹: the rigid motion that puts the estimate's first pose on the reference's.
Similarity3 origin_alignment(const Trajectory& reference, const Trajectory& estimate) {
  const Pose3 T = reference.front().pose.compose(estimate.front().pose.inverse());
  Similarity3 s;
  s.rotation = T.q.toRotationMatrix();
  s.translation = T.t;
  return s;
}

// evo's -s without -a: the Sim(3) fit's scale alone, applied to the positions.
Similarity3 scale_alignment(const Trajectory& reference, const Trajectory& estimate) {
  Similarity3 s;
  s.scale = umeyama_alignment(reference, estimate, true).scale;
  return s;
}

// The first n poses (all when n is -1 or more than there are), as evo's n_to_align.
Trajectory first(const Trajectory& t, long n) {
  if (n < 0 || static_cast<size_t>(n) >= t.size()) return t;
  return Trajectory(t.begin(), t.begin() + n);
}

Similarity3 estimate_alignment(const Matched& all, Alignment alignment, long n_to_align) {
  if (n_to_align == 0 || n_to_align < -1)
    throw ConfigError("expected a positive number of poses to align (or -1 for all), found " +
                      std::to_string(n_to_align));
  Matched m{first(all.reference, n_to_align), first(all.estimate, n_to_align)};
  if (is_umeyama(alignment) && m.estimate.size() < 3)
    throw DataError("expected at least 3 poses to align, found " +
                    std::to_string(m.estimate.size()) + " (n_to_align)");
  switch (alignment) {
    case Alignment::kNone:
      return Similarity3{};
    case Alignment::kSE3:
      return umeyama_alignment(m.reference, m.estimate, false);
    case Alignment::kSim3:
      return umeyama_alignment(m.reference, m.estimate, true);
    case Alignment::kScale:
      return scale_alignment(m.reference, m.estimate);
    case Alignment::kOrigin:
      return origin_alignment(m.reference, m.estimate);
    case Alignment::kSE2:
      return planar_alignment(m.reference, m.estimate, false);
    case Alignment::kSim2:
      return planar_alignment(m.reference, m.estimate, true);
  }
  return Similarity3{};
}

Trajectory aligned(const Similarity3& s, const Trajectory& trajectory) {
  Trajectory out = trajectory;
  for (StampedPose& p : out) p.pose = s.apply(p.pose);
  return out;
}

// --- RPE pair selection -----------------------------------------------------------------------

std::vector<std::pair<size_t, size_t>> consecutive(const std::vector<size_t>& ids) {
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

std::vector<size_t> ids_by_frames(size_t n, size_t delta) {
  std::vector<size_t> ids;
  for (size_t i = 0; i < n; i += delta) ids.push_back(i);
  return ids;
}

// steps[i]: the increment from pose i-1 to pose i (steps[0] = 0), see the file comment.
std::vector<size_t> ids_by_accumulation(const std::vector<double>& steps, double delta) {
  std::vector<size_t> ids;
  double sum = 0.0;
  for (size_t i = 0; i < steps.size(); ++i) {
    sum += steps[i];
    if (sum >= delta) {
      ids.push_back(i);
      sum = 0.0;
    }
  }
  return ids;
}

// Rotation angle between successive poses, in the unit of delta.
std::vector<double> angle_steps(const Trajectory& t) {
  std::vector<double> steps(t.size(), 0.0);
  for (size_t i = 1; i < t.size(); ++i)
    steps[i] = angle_between(t[i - 1].pose, t[i].pose);
  return steps;
}

// evo's angle rule: pairs (start, end) join where the summed angle reaches delta.
std::vector<std::pair<size_t, size_t>> pairs_by_accumulated_angle(const std::vector<double>& steps,
                                                                  double delta) {
  std::vector<std::pair<size_t, size_t>> pairs;
  double sum = 0.0;
  size_t start = 0;
  for (size_t i = 1; i < steps.size(); ++i) {
    sum += steps[i];
    if (sum >= delta) {
      pairs.emplace_back(start, i);
      sum = 0.0;
      start = i;
    }
  }
  return pairs;
}

// For every i, the later index whose cumulative value from i is nearest delta (first on a
// tie), kept within tol: evo's all-pairs path rule, brute force as its argmin is.
std::vector<std::pair<size_t, size_t>> all_pairs_nearest(const std::vector<double>& steps,
                                                         double delta, double tol) {
  std::vector<double> cumulative(steps.size(), 0.0);
  for (size_t i = 1; i < steps.size(); ++i) cumulative[i] = cumulative[i - 1] + steps[i];
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; i + 1 < cumulative.size(); ++i) {
    size_t best = i + 1;
    double best_gap = std::abs(cumulative[best] - cumulative[i] - delta);
    for (size_t j = i + 2; j < cumulative.size(); ++j) {
      const double gap = std::abs(cumulative[j] - cumulative[i] - delta);
      if (gap < best_gap) {
        best = j;
        best_gap = gap;
      }
    }
    if (best_gap <= tol) pairs.emplace_back(i, best);
  }
  return pairs;
}

std::vector<std::pair<size_t, size_t>> all_pairs_by_angle(const Trajectory& t, double delta,
                                                          double tol) {
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    for (size_t j = i + 1; j < t.size(); ++j) {
      const double a = angle_between(t[i].pose, t[j].pose);
      if (delta - tol <= a && a <= delta + tol) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

std::vector<double> path_steps(const Trajectory& t) {
  std::vector<double> steps(t.size(), 0.0);
  for (size_t i = 1; i < t.size(); ++i) steps[i] = (t[i].pose.t - t[i - 1].pose.t).norm();
  return steps;
}

std::vector<double> time_steps(const Trajectory& t) {
  std::vector<double> steps(t.size(), 0.0);
  for (size_t i = 1; i < t.size(); ++i) steps[i] = t[i].t - t[i - 1].t;
  return steps;
}

const char* unit_name(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "frames";
    case DeltaUnit::kMetres:
      return "m";
    case DeltaUnit::kSeconds:
      return "s";
    case DeltaUnit::kDegrees:
      return "deg";
    case DeltaUnit::kRadians:
      return "rad";
  }
  return "?";
}

void validate(const RpeOptions& o) {
  if (!std::isfinite(o.delta) || o.delta <= 0) {
    throw ConfigError("expected a positive RPE delta, found " + number(o.delta));
  }
  // A rotation angle is at most pi (180 degrees), as evo checks.
  const double max_angle = o.unit == DeltaUnit::kDegrees ? 180.0 : kPi;
  if ((o.unit == DeltaUnit::kDegrees || o.unit == DeltaUnit::kRadians) && o.delta > max_angle) {
    throw ConfigError("expected an RPE delta angle of at most " + number(max_angle) + " " +
                      unit_name(o.unit) + ", found " + number(o.delta));
  }
  if (!std::isfinite(o.delta_tol) || o.delta_tol < 0) {
    throw ConfigError("expected a non-negative relative RPE delta tolerance, found " +
                      number(o.delta_tol));
  }
  if (o.unit == DeltaUnit::kFrames && o.delta != std::floor(o.delta)) {
    throw ConfigError("expected a whole number of frames for the RPE delta, found " +
                      number(o.delta));
  }
}

void validate_max_diff(double max_time_diff_s) {
  if (!std::isfinite(max_time_diff_s) || max_time_diff_s < 0) {
    throw ConfigError("expected a non-negative association tolerance in seconds, found " +
                      number(max_time_diff_s));
  }
}

// Angle deltas are compared in radians, as evo converts a degree delta first.
double radians(double angle, DeltaUnit unit) {
  return unit == DeltaUnit::kDegrees ? angle * (kPi / 180.0) : angle;
}

std::vector<std::pair<size_t, size_t>> select_all_pairs(const Trajectory& estimate,
                                                        const RpeOptions& o) {
  const double tol = o.delta * o.delta_tol;
  switch (o.unit) {
    case DeltaUnit::kFrames: {
      std::vector<std::pair<size_t, size_t>> pairs;
      const size_t d = static_cast<size_t>(o.delta);
      for (size_t i = 0; i + d < estimate.size(); ++i) pairs.emplace_back(i, i + d);
      return pairs;
    }
    case DeltaUnit::kMetres:
      return all_pairs_nearest(path_steps(estimate), o.delta, tol);
    case DeltaUnit::kSeconds:
      return all_pairs_nearest(time_steps(estimate), o.delta, tol);
    case DeltaUnit::kDegrees:
    case DeltaUnit::kRadians:
      return all_pairs_by_angle(estimate, radians(o.delta, o.unit), radians(tol, o.unit));
  }
  return {};
}

std::vector<std::pair<size_t, size_t>> select_pairs(const Trajectory& estimate,
                                                    const RpeOptions& o) {
  if (o.all_pairs) return select_all_pairs(estimate, o);
  switch (o.unit) {
    case DeltaUnit::kFrames:
      return consecutive(ids_by_frames(estimate.size(), static_cast<size_t>(o.delta)));
    case DeltaUnit::kMetres:
      return consecutive(ids_by_accumulation(path_steps(estimate), o.delta));
    case DeltaUnit::kSeconds:
      return consecutive(ids_by_accumulation(time_steps(estimate), o.delta));
    case DeltaUnit::kDegrees:
    case DeltaUnit::kRadians:
      return pairs_by_accumulated_angle(angle_steps(estimate), radians(o.delta, o.unit));
  }
  return {};
}

// The poses of both trajectories matched as `options` (ATE's or RPE's) say, enough of them
// for its alignment, else a typed error saying why.
template <typename Options>
Matched checked_matches(const Trajectory& reference, const Trajectory& estimate,
                        const Options& options) {
  if (!options.match_by_index) validate_max_diff(options.max_time_diff_s);
  Matched m = match_poses(reference, estimate, options.max_time_diff_s, options.match_by_index,
                          options.time_offset_s);
  require_matches(m.estimate.size(), options.alignment, options.max_time_diff_s,
                  options.match_by_index);
  return m;
}

// The names of the options' values, as the CLI and configs spell them (evo's).
template <typename E>
using NameTable = std::initializer_list<std::pair<E, const char*>>;

const NameTable<PoseRelation> kPoseRelationNames = {
    {PoseRelation::kTransPart, "trans_part"}, {PoseRelation::kRotPart, "rot_part"},
    {PoseRelation::kFull, "full"},            {PoseRelation::kAngleDeg, "angle_deg"},
    {PoseRelation::kAngleRad, "angle_rad"},   {PoseRelation::kPointDistance, "point_distance"}};
const NameTable<Alignment> kAlignmentNames = {
    {Alignment::kNone, "none"},     {Alignment::kSE3, "se3"},   {Alignment::kSim3, "sim3"},
    {Alignment::kScale, "scale"},   {Alignment::kOrigin, "origin"}, {Alignment::kSE2, "se2"},
    {Alignment::kSim2, "sim2"}};

template <typename E>
const char* name_in(const NameTable<E>& names, E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "?";
}

// The value named `text`, else a ConfigError listing the names ("expected <what> of a, b or
// c, found 'x'").
template <typename E>
E value_named(const NameTable<E>& names, const std::string& text, const std::string& what) {
  std::string list;
  size_t i = 0;
  for (const auto& [v, name] : names) {
    if (text == name) return v;
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(name);
    ++i;
  }
  throw ConfigError("expected " + what + " of " + list + ", found '" + text + "'");
}

}  // namespace

PoseRelation parse_pose_relation(const std::string& text) {
  return value_named(kPoseRelationNames, text, "a pose relation");
}

const char* to_string(PoseRelation relation) { return name_in(kPoseRelationNames, relation); }

const char* unit_of(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTransPart:
    case PoseRelation::kPointDistance:
      return "m";
    case PoseRelation::kAngleDeg:
      return "deg";
    case PoseRelation::kAngleRad:
      return "rad";
    case PoseRelation::kRotPart:
    case PoseRelation::kFull:
      return "";
  }
  return "";
}

double absolute_error(const Pose3& p, const Pose3& q, PoseRelation relation) {
  // Positions are compared directly, as evo does (the norm equals that of t(P⁻¹Q)).
  if (relation == PoseRelation::kTransPart || relation == PoseRelation::kPointDistance)
    return (p.t - q.t).norm();
  return error_of(p.between(q), relation);
}

double relative_error(const Pose3& qi, const Pose3& qj, const Pose3& pi, const Pose3& pj,
                      PoseRelation relation) {
  if (relation == PoseRelation::kPointDistance)
    return std::abs((qj.t - qi.t).norm() - (pj.t - pi.t).norm());
  return error_of(qi.between(qj).between(pi.between(pj)), relation);
}

Alignment parse_alignment(const std::string& text) {
  return value_named(kAlignmentNames, text, "an alignment");
}

const char* to_string(Alignment alignment) { return name_in(kAlignmentNames, alignment); }

DeltaUnit parse_delta_unit(const std::string& text) {
  if (text == "f") return DeltaUnit::kFrames;
  if (text == "m") return DeltaUnit::kMetres;
  if (text == "s") return DeltaUnit::kSeconds;
  if (text == "d") return DeltaUnit::kDegrees;
  if (text == "r") return DeltaUnit::kRadians;
  throw ConfigError(
      "expected an RPE delta unit of f (frames), m (metres), d (degrees), r (radians) or "
      "s (seconds), found '" +
      text + "'");
}

std::vector<std::pair<size_t, size_t>> associate(const Trajectory& reference,
                                                 const Trajectory& estimate, double max_diff_s,
                                                 double offset_s) {
  validate_max_diff(max_diff_s);
  std::vector<std::pair<size_t, size_t>> pairs;
  if (reference.empty() || estimate.empty()) return pairs;
  // evo iterates the shorter trajectory and shifts the longer one's stamps (see the top).
  const bool estimate_longer = estimate.size() > reference.size();
  const std::vector<double> shorter =
      estimate_longer ? stamps_of(reference, 0.0) : stamps_of(estimate, 0.0);
  const std::vector<double> longer =
      estimate_longer ? stamps_of(estimate, offset_s) : stamps_of(reference, -offset_s);
  const bool sorted = std::is_sorted(longer.begin(), longer.end());
  for (size_t i = 0; i < shorter.size(); ++i) {
    const size_t j =
        sorted ? nearest_sorted(longer, shorter[i]) : nearest_brute_force(longer, shorter[i]);
    if (std::abs(longer[j] - shorter[i]) <= max_diff_s) {
      pairs.emplace_back(estimate_longer ? i : j, estimate_longer ? j : i);
    }
  }
  return pairs;
}

ErrorStats error_stats(const std::vector<double>& errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  const double n = static_cast<double>(errors.size());
  double sum = 0, sum_sq = 0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  s.sse = sum_sq;
  double var = 0;
  for (double e : errors) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);  // population, as numpy.std
  const auto [lo, hi] = std::minmax_element(errors.begin(), errors.end());
  s.min = *lo;
  s.max = *hi;
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t mid = sorted.size() / 2;
  s.median = sorted.size() % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
  return s;
}

Pose3 Similarity3::apply(const Pose3& p) const {
  const Eigen::Quaterniond q(rotation);
  return Pose3(scale * (rotation * p.t) + translation, q * p.q);
}

AteResult compute_ate(const Trajectory& reference, const Trajectory& estimate,
                      const AteOptions& options) {
  const Matched m = checked_matches(reference, estimate, options);
  AteResult r;
  r.alignment = estimate_alignment(m, options.alignment, options.n_to_align);
  r.reference = m.reference;
  r.aligned_estimate = aligned(r.alignment, m.estimate);
  for (size_t i = 0; i < r.reference.size(); ++i) {
    r.times.push_back(m.estimate[i].t);
    r.errors.push_back(
        absolute_error(r.aligned_estimate[i].pose, r.reference[i].pose, options.relation));
  }
  r.stats = error_stats(r.errors);
  return r;
}

RpeResult compute_rpe(const Trajectory& reference, const Trajectory& estimate,
                      const RpeOptions& options) {
  validate(options);
  const Matched m = checked_matches(reference, estimate, options);
  const Trajectory& Q = m.reference;
  const Trajectory P =
      aligned(estimate_alignment(m, options.alignment, options.n_to_align), m.estimate);
  RpeResult r;
  r.pairs = select_pairs(P, options);
  if (r.pairs.empty()) {
    throw DataError("RPE delta " + number(options.delta) + " " + unit_name(options.unit) +
                    " selected no pose pairs among " + std::to_string(P.size()) +
                    " matched poses; expected a smaller delta");
  }
  for (const auto& [i, j] : r.pairs) {
    r.errors.push_back(relative_error(Q[i].pose, Q[j].pose, P[i].pose, P[j].pose, options.relation));
    r.times.push_back(P[j].t);
  }
  r.stats = error_stats(r.errors);
  return r;
}

}  // namespace wisp
