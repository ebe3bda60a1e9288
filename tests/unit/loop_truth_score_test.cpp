// core's loop-closure evaluator (wisp/evaluators/loop_truth_score.hpp): verified loops and
// their fingerprint distances against the truth. Hand-computed answers.
#include "wisp/evaluators/loop_truth_score.hpp"

#include <gtest/gtest.h>

namespace wisp {
namespace {

Pose3 at(double x, double y) { return Pose3(Eigen::Vector3d(x, y, 0), Eigen::Quaterniond::Identity()); }

TEST(LoopTruthScore, CountsDecisionsAndFingerprintMargins) {
  PlanarTruth truth(0.1, TimeTie::kEarlier);
  truth.add(0.0, at(0, 0));
  truth.add(10.0, at(1, 0));
  truth.add(20.0, at(10, 0));
  LoopTruthScore score(2.0);
  EXPECT_EQ(score.true_loop(truth, 0.0, 10.0), std::optional<bool>(true));
  EXPECT_EQ(score.true_loop(truth, 0.0, 20.0), std::optional<bool>(false));
  EXPECT_FALSE(score.true_loop(truth, 0.0, 50.0));
  score.add_decision(0.0, 10.0, true);    // true, accepted
  score.add_decision(0.0, 20.0, true);    // false, accepted
  score.add_decision(10.0, 20.0, false);  // false, rejected
  score.add_decision(0.0, 50.0, false);   // no truth at 50 s: unscored
  Metrics m;
  score.put_metrics(truth, "loop.", m);
  EXPECT_EQ(m, (Metrics{{"loop.accepted_true", 1},
                        {"loop.accepted_false", 1},
                        {"loop.rejected_true", 0},
                        {"loop.rejected_false", 1}}));
  score.add_fingerprint_distance(0.0, 10.0, 5.0);
  score.add_fingerprint_distance(0.0, 20.0, 12.0);
  score.add_fingerprint_distance(10.0, 20.0, 9.0);
  score.add_fingerprint_distance(0.0, 50.0, 1.0);
  score.put_metrics(truth, "loop.", m);
  EXPECT_EQ(m.at("loop.fingerprint_db_true_max"), 5.0);
  EXPECT_EQ(m.at("loop.fingerprint_db_false_min"), 9.0);
}

}  // namespace
}  // namespace wisp
