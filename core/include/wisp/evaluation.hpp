#pragma once
// Trajectory evaluation as evo and the TUM RGB-D benchmark scripts do it: absolute trajectory
// error (ATE) after alignment and relative pose error (RPE), plus TUM and KITTI file I/O.
#include <string>
#include <utility>
#include <vector>

#include "wisp/estimate.hpp"

namespace wisp {

/// Reads a TUM trajectory ("t tx ty tz qx qy qz qw" a line; '#' comments and blank lines
/// skipped). Malformed lines are a DataError naming file:line and what was found.
Trajectory read_tum(const std::string& path);
/// Writes TUM format with full precision (%.9f time, %.9g values), one pose a line.
void write_tum(const Trajectory& trajectory, const std::string& path);
/// KITTI: 12 numbers a line, the 3x4 [R | t] row-major, no time stamps.
void write_kitti(const Trajectory& trajectory, const std::string& path);
/// EuRoC's state CSV: "#timestamp [ns], p_RS_R_x [m], ..., q_RS_w [], q_RS_x [], ..." rows.
void write_euroc(const Trajectory& trajectory, const std::string& path);
/// Reads EuRoC CSV ("#timestamp [ns], p_RS_R_x [m], ..., q_RS_w [], q_RS_x [], ...": time in
/// nanoseconds, position, quaternion w x y z; further columns ignored), as evo does.
Trajectory read_euroc(const std::string& path);
/// Reads KITTI poses (12 numbers a line: 3×4 row-major); times are the line indices 0, 1, 2…
Trajectory read_kitti(const std::string& path);

enum class Alignment {
  kNone,
  kSE3,     ///< rotation + translation (Umeyama without scale)
  kSim3,    ///< with scale
  kOrigin,  ///< moves the estimate so its first pose equals the reference's first pose
  kSE2,     ///< rotation about z + translation in x, y: planar runs (a walker, a ground robot)
  kSim2,    ///< kSE2 with scale: how far a planar estimate's scale is off (e.g. PDR stride)
  kScale,   ///< scale only, from the Sim(3) fit (evo's -s without -a)
};
/// Parses "none|se3|sim3|scale|origin|se2|sim2"; throws ConfigError otherwise.
Alignment parse_alignment(const std::string& text);
const char* to_string(Alignment alignment);

/// Index pairs (reference, estimate) matched by timestamp as evo does: for each estimate
/// stamp (shifted by `offset_s`) the nearest reference stamp, kept when within `max_diff_s`.
std::vector<std::pair<size_t, size_t>> associate(const Trajectory& reference,
                                                 const Trajectory& estimate, double max_diff_s,
                                                 double offset_s = 0.0);

/// What an error measures, as evo's pose relations (-r). E is the error pose: P⁻¹Q for the
/// ATE (P estimate, Q reference), (Qᵢ⁻¹Qⱼ)⁻¹(Pᵢ⁻¹Pⱼ) for the RPE.
enum class PoseRelation {
  kTransPart,      ///< ‖t(E)‖, metres (ATE: ‖p − q‖)
  kRotPart,        ///< ‖R(E) − I‖_F, unit-less
  kFull,           ///< ‖E − I‖_F of the 4×4 matrix, unit-less
  kAngleDeg,       ///< rotation angle of R(E), degrees
  kAngleRad,       ///< rotation angle of R(E), radians
  kPointDistance,  ///< ATE: ‖p − q‖; RPE: |‖qⱼ − qᵢ‖ − ‖pⱼ − pᵢ‖|, metres
};
/// Parses evo's names "trans_part|rot_part|full|angle_deg|angle_rad|point_distance".
PoseRelation parse_pose_relation(const std::string& text);
const char* to_string(PoseRelation relation);
/// "m", "deg", "rad" or "" (unit-less).
const char* unit_of(PoseRelation relation);
/// The error of one pose pair: the ATE error of estimate `p` against reference `q`.
double absolute_error(const Pose3& p, const Pose3& q, PoseRelation relation);
/// The RPE error of the pair (i, j): reference qi, qj and estimate pi, pj.
double relative_error(const Pose3& qi, const Pose3& qj, const Pose3& pi, const Pose3& pj,
                      PoseRelation relation);

/// rmse, mean, median, std (population), min, max and sum of squares of a set of errors.
struct ErrorStats {
  size_t count = 0;
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
  double sse = 0;
};
ErrorStats error_stats(const std::vector<double>& errors);

/// A similarity transform x ↦ s·R·x + t.
struct Similarity3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Pose3 apply(const Pose3& p) const;
};

struct AteOptions {
  Alignment alignment = Alignment::kSE3;
  double max_time_diff_s = 0.02;  ///< association tolerance (TUM format only)
  bool match_by_index = false;    ///< KITTI: pose i pairs with pose i
  PoseRelation relation = PoseRelation::kTransPart;
  long n_to_align = -1;  ///< fit the alignment on the first n matched poses only; -1: all
  double time_offset_s = 0.0;  ///< added to the estimate's stamps before association (evo's t_offset)
};

struct AteResult {
  ErrorStats stats;
  Similarity3 alignment;             ///< applied to the estimate
  std::vector<double> times;         ///< estimate time of each matched pair
  std::vector<double> errors;        ///< error of each pair (options.relation, its unit)
  Trajectory reference;              ///< matched reference poses
  Trajectory aligned_estimate;       ///< matched estimate poses after alignment
};
/// Aligns and computes the translation ATE. Throws DataError when fewer than 2 poses match
/// (3 for se3/sim3).
AteResult compute_ate(const Trajectory& reference, const Trajectory& estimate,
                      const AteOptions& options);

enum class DeltaUnit { kFrames, kMetres, kSeconds, kDegrees, kRadians };
/// Parses "f|m|s|d|r" (frames, metres, seconds, degrees, radians); throws ConfigError otherwise.
DeltaUnit parse_delta_unit(const std::string& text);

struct RpeOptions {
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::kFrames;
  Alignment alignment = Alignment::kNone;  ///< applied to the matched estimate first
  double max_time_diff_s = 0.02;
  bool match_by_index = false;
  PoseRelation relation = PoseRelation::kTransPart;
  bool all_pairs = false;   ///< every pair delta apart instead of consecutive ones
  double delta_tol = 0.1;   ///< all pairs in m, s, d, r: |distance − delta| ≤ delta_tol·delta
  long n_to_align = -1;
  double time_offset_s = 0.0;
};
struct RpeResult {
  ErrorStats stats;                               ///< options.relation, its unit
  std::vector<std::pair<size_t, size_t>> pairs;   ///< indices into the matched poses
  std::vector<double> errors;
  std::vector<double> times;                      ///< estimate time of each pair's second pose
};
/// RPE with evo's pair selection (see evaluation.cpp): consecutive pairs by default, or all
/// pairs delta apart. Frames: every delta-th matched pose; metres (seconds, angle), each time
/// the distance travelled (time elapsed, rotation accumulated) along the aligned estimate
/// reaches delta. Error of pair (i, j): relative_error(Q_i, Q_j, P_i, P_j, relation).
RpeResult compute_rpe(const Trajectory& reference, const Trajectory& estimate,
                      const RpeOptions& options);

}  // namespace wisp
