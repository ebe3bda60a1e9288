// OptionBinding: one line per member gives the schema (with the struct's defaults) and the
// reading of a validated section.
#include <gtest/gtest.h>

#include "wisp/error.hpp"
#include "wisp/option_binding.hpp"

namespace wisp {
namespace {

struct Example {
  double sigma_m = 0.25;
  int count = 7;
  bool robust = true;
  std::string kind = "huber";
  std::vector<std::string> streams = {"wifi", "imu"};
};

const OptionBinding<Example>& example_binding() {
  static const auto b = OptionBinding<Example>()
      .number("noise.sigma_m", "m", 0, 10, "Noise.", [](Example& o) -> double& { return o.sigma_m; })
      .integer("count", "", 1, 100, "How many.", [](Example& o) -> int& { return o.count; })
      .flag("robust", "Robust.", [](Example& o) -> bool& { return o.robust; })
      .choice("kind", {"huber", "cauchy"}, "Kind.", [](Example& o) -> std::string& { return o.kind; })
      .strings("streams", "Streams.",
               [](Example& o) -> std::vector<std::string>& { return o.streams; });
  return b;
}

Config config_of(const std::string& yaml, const Schema& schema) {
  ConfigNode n = parse_config_string(yaml, "test.yaml");
  schema.validate(n, "section");
  auto root = std::make_shared<ConfigNode>(n);
  return Config(root, root.get(), "section", 1);
}

TEST(OptionBinding, TheSchemaCarriesTheStructsDefaultsUnitsAndRanges) {
  const Schema s = example_binding().schema();
  ASSERT_EQ(s.keys().size(), 5u);
  EXPECT_EQ(s.keys()[0].key, "noise.sigma_m");
  EXPECT_EQ(s.keys()[0].default_value, "0.25");
  EXPECT_EQ(s.keys()[0].unit, "m");
  EXPECT_EQ(s.keys()[0].max, 10);
  EXPECT_EQ(s.keys()[1].default_value, "7");
  EXPECT_EQ(s.keys()[2].default_value, "true");
  EXPECT_EQ(s.keys()[3].choices, (std::vector<std::string>{"huber", "cauchy"}));
  EXPECT_EQ(s.keys()[4].default_value, "[wifi, imu]");
}

TEST(OptionBinding, ReadsWhatIsSetAndKeepsTheDefaultsOfTheRest) {
  const Schema s = example_binding().schema();
  const Example e = example_binding().read(config_of("noise: {sigma_m: 1.5}\nkind: cauchy\n", s));
  EXPECT_EQ(e.sigma_m, 1.5);
  EXPECT_EQ(e.kind, "cauchy");
  EXPECT_EQ(e.count, 7);
  EXPECT_TRUE(e.robust);
  EXPECT_EQ(e.streams, (std::vector<std::string>{"wifi", "imu"}));
}

TEST(OptionBinding, AValueOutOfItsRangeIsAConfigErrorNamingTheKey) {
  const Schema s = example_binding().schema();
  try {
    config_of("noise: {sigma_m: 11}\n", s);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("noise.sigma_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wisp
