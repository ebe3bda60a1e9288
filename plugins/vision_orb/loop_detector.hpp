#pragma once
// Loop detection over keyframes: a keyframe database (an inverted file from each word of the
// ORB vocabulary to the keyframes that contain it) and a detector that, for a query keyframe,
// (1) picks candidates as ORB-SLAM does: keyframes that are neither recent nor covisible with
//     the query, that share at least min_common_words_ratio of the most words any such keyframe
//     shares, whose BoW score is at least min_score_ratio × the score of the query with its
//     best covisible neighbour, ranked by the score accumulated over their covisible group;
// (2) optionally asks the candidate's group to be consistent over consecutive queries;
// (3) verifies each geometrically with depth: descriptor matches within shared vocabulary
//     nodes (ratio test, rotation-consistency check), PnP-RANSAC (AP3P minimal sets, seeded)
//     of the match keyframe's depth-backprojected points against the query's keypoints, a
//     guided projection search for more matches, and motion-only refinement with the query's
//     depth (pose_optimizer.hpp); accepted with at least min_inliers inliers.
// No threads, no global state; the same seed and the same calls give the same loops.
#include <cstdint>
#include <set>
#include <vector>

#include <Eigen/Geometry>

#include "map.hpp"
#include "pose_optimizer.hpp"
#include "vocabulary.hpp"
#include "wisp/geometry.hpp"

namespace wisp::vision {

struct LoopDetectorOptions {
  // --- candidates (place recognition) ---
  /// A candidate's BoW score must reach this share of the query's score with its best
  /// covisible neighbour (the strongest covisibility edge in the database; without one, the
  /// newest earlier keyframe of the database). ORB-SLAM uses the lowest covisible score (≈ 1×).
  double min_score_ratio = 0.5;
  /// Absolute floor of a candidate's BoW score (also used when the query has no reference).
  double min_score = 0.01;
  /// A candidate must share at least this share of the most words any candidate shares (ORB-SLAM: 0.8).
  double min_common_words_ratio = 0.8;
  /// Keyframes whose id is within min_gap_keyframes of the query's are never candidates.
  int min_gap_keyframes = 20;
  /// Nor keyframes within this many seconds of the query (frame.t).
  double min_gap_s = 10.0;
  /// Covisible keyframes of a candidate whose scores add up into its group score (ORB-SLAM: 10).
  int group_neighbours = 10;
  /// Groups scoring below this share of the best group are dropped (ORB-SLAM: 0.75).
  double group_ratio = 0.75;
  /// At most this many candidates are verified, best group score first.
  int max_candidates = 5;
  /// And this many of the best-scoring candidates themselves, whatever their group's score
  /// (a keyframe with few covisible neighbours, the first ones of a run, loses the group vote;
  /// on the simulator's corridor no lap-2 revisit of the first 30 s was verified without them).
  int best_candidates = 2;
  /// A candidate is verified only when its group (itself and its covisible keyframes) shares a
  /// keyframe with a candidate group of each of the last `covisibility_consistency` queries
  /// (ORB-SLAM: 3). 0: off, every candidate is verified at once.
  int covisibility_consistency = 0;

  // --- descriptor matching between the query and a candidate ---
  int max_distance = 64;        ///< largest Hamming distance of a match (of 256 bits)
  double ratio = 0.8;           ///< best < ratio × second best within a vocabulary node
  /// Features are compared only within the same vocabulary node this many levels above the
  /// words (the BoW direct index; depth 3, 2 levels up: the 10 nodes of the first level).
  int node_levels_up = 2;
  bool check_orientation = true;  ///< keep matches in the three dominant rotation bins
  int min_matches = 20;         ///< matches with depth on the candidate's side needed to try PnP

  // --- geometric verification ---
  int iterations = 300;         ///< PnP-RANSAC iterations at most (stops at 99.9 % confidence)
  double threshold_px = 4.0;    ///< RANSAC reprojection threshold at pyramid level 0 (× level scale)
  /// Inliers after refinement needed to accept the loop. Measured on the uniquely textured
  /// simulator corridor (tests/vision_loop): true loops 40-700 inliers (10th percentile 78),
  /// loops between pixel-identical doors 40-73; ORB-SLAM's 40 lets those through.
  int min_inliers = 80;
  double search_window_px = 8;  ///< guided projection search after PnP (× level scale); 0: off
  /// Pyramid scale of each ORB level (OrbExtractor::scales(); default: 8 levels of 1.2).
  std::vector<double> level_scales = {1.0, 1.2, 1.44, 1.728, 2.0736, 2.48832, 2.985984, 3.5831808};
  PoseOptimizerOptions optimiser;  ///< the motion-only refinement (bf: depth residual weight)
};

struct LoopResult {
  int query_kf = -1, match_kf = -1;
  double score = 0;   ///< BoW score of the pair
  int inliers = 0;    ///< inliers of the refined pose
  /// Pose of the query camera in the match camera frame (x_match = T_match_query · x_query).
  Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
  /// Covariance of T_match_query over the right perturbation [t; rotvec] (T · Exp(δ)), as
  /// wisp's RelativePose: (JᵀJ)⁻¹ of the refinement, residuals whitened by 1 px × level scale.
  Matrix6d covariance = Matrix6d::Identity();
};

/// What the last detect() did (for logs and the report).
struct LoopDetectStats {
  int candidates = 0;   ///< after scoring and grouping (and consistency)
  int verified = 0;     ///< accepted loops
  double ms = 0;        ///< wall time of the call
};

class LoopDetector {
 public:
  LoopDetector(const Vocabulary& vocabulary, const LoopDetectorOptions& options, uint64_t seed);

  /// Adds a keyframe to the database (once it is final: its descriptors no longer change).
  /// Adding an id again replaces it.
  void add(const KeyFrame& kf);
  /// Verified loops of `query` with keyframes of the database, best (most inliers) first.
  /// `map` gives the candidates' keypoints, descriptors and depths (map.keyframes[id]) and
  /// the covisibility of the query and the candidates; bad keyframes are skipped. The query
  /// need not be in the database.
  std::vector<LoopResult> detect(const KeyFrame& query, const Map& map);

  /// BoW score of two database keyframes (0 when either is missing).
  double score(int kf_a, int kf_b) const;
  size_t size() const { return count_; }
  const LoopDetectStats& last_stats() const { return stats_; }
  const LoopDetectorOptions& options() const { return o_; }

 private:
  struct Entry {
    bool present = false;
    double t = 0;
    BowVector bow;
    FeatureVector fv;
  };
  /// A candidate and those of its covisible neighbours that scored too.
  struct CandidateGroup {
    int best = -1;  ///< the member that scored best
    double best_score = 0, acc = 0;
    std::set<int> members;
  };
  /// The score a loop must beat: the query's with its best covisible neighbour, else with the
  /// newest earlier keyframe (0 with neither).
  double reference_score(const KeyFrame& query, const BowVector& qbow) const;
  /// Keyframes sharing enough words with the query (inverted file), not too near it, scoring
  /// at least `min_score`, in id order; `scores` (by id, -1 elsewhere) gets their scores.
  std::vector<int> scored_candidates(const KeyFrame& query, const BowVector& qbow, const Map& map,
                                     double min_score, std::vector<double>& scores) const;
  /// The groups whose accumulated score is within group_ratio of the best, best first, one per
  /// best member.
  std::vector<CandidateGroup> strong_groups(const std::vector<int>& scored,
                                            const std::vector<double>& scores,
                                            const Map& map) const;
  /// The groups consistent over consecutive queries (updates that record), at most
  /// max_candidates, plus the best_candidates best-scoring keyframes themselves.
  std::vector<int> candidates_to_verify(const std::vector<CandidateGroup>& groups,
                                        const std::vector<int>& scored,
                                        const std::vector<double>& scores);
  /// Geometric verification of `query` against `match`; fills `out` and returns true on success.
  bool verify(const KeyFrame& query, const FeatureVector& qfv, const KeyFrame& match,
              const FeatureVector& mfv, LoopResult& out) const;

  const Vocabulary& voc_;
  LoopDetectorOptions o_;
  uint64_t seed_;
  std::vector<Entry> db_;                                    ///< by keyframe id
  std::vector<std::vector<std::pair<int, float>>> inverted_; ///< word -> (keyframe, weight)
  size_t count_ = 0;
  std::vector<std::pair<std::set<int>, int>> consistent_;    ///< groups and their run lengths
  LoopDetectStats stats_;
};

}  // namespace wisp::vision
