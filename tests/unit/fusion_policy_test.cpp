// The run's fusion policy: which measurements reach the estimator in each mode.
#include "fusion_policy.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "wisp/config.hpp"

namespace wisp {
namespace {

struct Fixture {
  std::shared_ptr<const ConfigNode> root;
  Config config;
  explicit Fixture(const std::string& yaml) {
    Schema s;
    FusionPolicy::add_schema(s);
    auto node = std::make_shared<ConfigNode>(parse_config_string(yaml, "fusion.yaml"));
    s.validate(*node, "");
    root = node;
    config = Config(root, root.get(), "", 0);
  }
};

PoseFix fix_at(double t) {
  PoseFix f;
  f.t = t;
  f.information.topLeftCorner<2, 2>() = Eigen::Matrix2d::Identity();
  return f;
}

bool passes(FusionPolicy& p, const std::string& instance, Measurement m) { return p.pass(instance, m); }

TEST(FusionPolicy, AllModePassesEverything) {
  Fixture f("fusion: {mode: all}\n");
  std::vector<std::string> errors;
  FusionPolicy p(f.config, {"vision", "wifi"}, errors);
  ASSERT_TRUE(errors.empty());
  EXPECT_TRUE(passes(p, "wifi", fix_at(1)));
  EXPECT_FALSE(p.active());
}

TEST(FusionPolicy, FallbackFixesReachTheEstimatorScaledOthersUntouched) {
  Fixture f("fusion: {mode: degeneracy, primary: vision, fallback: [wifi], fix_information_scale: 0.1}\n");
  std::vector<std::string> errors;
  FusionPolicy p(f.config, {"vision", "wifi"}, errors);
  ASSERT_TRUE(errors.empty());
  Measurement wifi = fix_at(0.1), vision = fix_at(0.1);
  ASSERT_TRUE(p.pass("wifi", wifi));
  EXPECT_DOUBLE_EQ(std::get<PoseFix>(wifi).information(0, 0), 0.1);
  ASSERT_TRUE(p.pass("vision", vision));
  EXPECT_DOUBLE_EQ(std::get<PoseFix>(vision).information(0, 0), 1.0);
  Fixture all("fusion: {mode: all, fallback: [wifi], fix_information_scale: 0.01}\n");
  FusionPolicy q(all.config, {"vision", "wifi"}, errors);
  ASSERT_TRUE(errors.empty());
  Measurement w2 = fix_at(1);
  ASSERT_TRUE(q.pass("wifi", w2));
  EXPECT_DOUBLE_EQ(std::get<PoseFix>(w2).information(1, 1), 0.01);
}

TEST(FusionPolicy, DegeneracyModePassesFixesOnlyWhileThePrimaryIsDegenerate) {
  Fixture f("fusion: {mode: degeneracy, primary: vision, fallback: [wifi], threshold: 1000, max_age_s: 0.5}\n");
  std::vector<std::string> errors;
  FusionPolicy p(f.config, {"vision", "wifi"}, errors);
  ASSERT_TRUE(errors.empty());
  // No report from vision yet: degenerate, the fix passes.
  EXPECT_TRUE(passes(p, "wifi", fix_at(0.1)));
  p.on_health("vision", {{1.0, 5e4}});
  EXPECT_FALSE(passes(p, "wifi", fix_at(1.2)));       // vision healthy and recent
  EXPECT_TRUE(passes(p, "wifi", fix_at(1.8)));        // its report is 0.8 s old
  p.on_health("vision", {{2.0, 3.0}});
  EXPECT_TRUE(passes(p, "wifi", fix_at(2.1)));        // vision degenerate
  p.on_health("wifi", {{2.2, 0.0}});               // another sensor's health does not count
  p.on_health("vision", {{2.3, 2e5}});
  EXPECT_FALSE(passes(p, "wifi", fix_at(2.4)));
  EXPECT_TRUE(passes(p, "wifi", Rssi{2.4, "ap", -50, 6}));  // raw readings always pass
  EXPECT_TRUE(passes(p, "vision", fix_at(2.4)));      // only the fallback's fixes are switched
  const Metrics m = p.metrics();
  EXPECT_EQ(m.at("fixes_passed"), 3);
  EXPECT_EQ(m.at("fixes_suppressed"), 2);
}

TEST(FusionPolicy, TightModeKeepsFixesAndPassesRawReadings) {
  Fixture f("fusion: {mode: tight, fallback: [wifi]}\n");
  std::vector<std::string> errors;
  FusionPolicy p(f.config, {"vision", "wifi"}, errors);
  ASSERT_TRUE(errors.empty());
  EXPECT_FALSE(passes(p, "wifi", fix_at(1)));
  EXPECT_TRUE(passes(p, "wifi", Rssi{1, "ap", -50, 6}));
  EXPECT_EQ(p.metrics().at("fixes_suppressed"), 1);
}

TEST(FusionPolicy, UnknownInstancesAreErrorsWithTheirLine) {
  Fixture f("\nfusion:\n  mode: degeneracy\n  primary: camera\n  fallback: [wifi]\n");
  std::vector<std::string> errors;
  FusionPolicy p(f.config, {"vision", "wifi"}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("fusion.yaml:4"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("'camera'"), std::string::npos) << errors[0];
  Fixture g("fusion: {mode: degeneracy, fallback: [wifi]}\n");
  std::vector<std::string> e2;
  FusionPolicy q(g.config, {"wifi"}, e2);
  ASSERT_EQ(e2.size(), 1u);
  EXPECT_NE(e2[0].find("fusion.primary"), std::string::npos) << e2[0];
}

}  // namespace
}  // namespace wisp
