// OptionBinding: one line per member gives the schema (with the struct's defaults) and the
// reading of a validated section.
#include <gtest/gtest.h>

#include <cmath>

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

struct Part {
  double gain = 2;
};

struct Other {
  double offset = -40;
  double max_age_s = 1e9;
  std::string stream = "wifi";
  std::optional<std::string> map_file;
  std::optional<std::vector<double>> anchor;
  Part part;
};

const OptionBinding<Other>& other_binding() {
  static const auto part = OptionBinding<Part>().number(
      "part.gain", "", 0, 10, "Gain.", [](Part& p) -> double& { return p.gain; });
  static const auto b = OptionBinding<Other>()
      .number("offset", "dB", "No range.", [](Other& o) -> double& { return o.offset; })
      .number("max_age_s", "s", 0, 1e12, "Large.", [](Other& o) -> double& { return o.max_age_s; })
      .text("stream", "Any name.", [](Other& o) -> std::string& { return o.stream; })
      .structured("items", ValueType::kList, "[]", "m", "Read by the plugin.")
      .optional_path("map.file", "A file.",
                     [](Other& o) -> std::optional<std::string>& { return o.map_file; })
      .optional_numbers("anchor", "m", "[x, y].",
                        [](Other& o) -> std::optional<std::vector<double>>& { return o.anchor; })
      .part(part, [](Other& o) -> Part& { return o.part; });
  return b;
}

TEST(OptionBinding, EveryKindKeepsItsPlaceTypeAndDefault) {
  const Schema s = other_binding().schema();
  ASSERT_EQ(s.keys().size(), 7u);
  EXPECT_EQ(s.keys()[0].default_value, "-40");
  EXPECT_FALSE(std::isfinite(s.keys()[0].min));
  EXPECT_EQ(s.keys()[1].default_value, "1e9");
  EXPECT_EQ(s.keys()[2].type, ValueType::kString);
  EXPECT_EQ(s.keys()[2].default_value, "wifi");
  EXPECT_EQ(s.keys()[3].key, "items");
  EXPECT_EQ(s.keys()[3].default_value, "[]");
  EXPECT_EQ(s.keys()[4].type, ValueType::kPath);
  EXPECT_FALSE(s.keys()[4].has_default);
  EXPECT_EQ(s.keys()[5].type, ValueType::kDoubleList);
  EXPECT_FALSE(s.keys()[5].has_default);
  EXPECT_EQ(s.keys()[6].key, "part.gain");
  EXPECT_EQ(s.keys()[6].default_value, "2");
}

TEST(OptionBinding, OptionalKeysStayEmptyUnlessSet) {
  const Schema s = other_binding().schema();
  const Other unset = other_binding().read(config_of("stream: imu\n", s));
  EXPECT_EQ(unset.stream, "imu");
  EXPECT_FALSE(unset.map_file);
  EXPECT_FALSE(unset.anchor);
  EXPECT_EQ(unset.max_age_s, 1e9);
  const Other set = other_binding().read(
      config_of("map: {file: /data/aps.csv}\nanchor: [9, 0]\npart: {gain: 3}\n", s));
  EXPECT_EQ(set.map_file, std::optional<std::string>("/data/aps.csv"));
  EXPECT_EQ(set.anchor, (std::optional<std::vector<double>>(std::vector<double>{9, 0})));
  EXPECT_EQ(set.part.gain, 3);
}

struct Item {
  std::string name;
  std::string file;
  double speed_mps = 1.0;
  std::vector<double> color = {60, 70, 140};
  std::optional<double> from_s;
  std::optional<int64_t> seed;
};

const OptionBinding<Item>& item_binding() {
  static const auto b = OptionBinding<Item>()
      .text("name", "Required.", [](Item& i) -> std::string& { return i.name; })
      .required()
      .path("file", "A required path.", [](Item& i) -> std::string& { return i.file; })
      .required()
      .number("speed_mps", "m/s", 0.01, 10, "Written 1.0.",
              [](Item& i) -> double& { return i.speed_mps; })
      .written_as_decimal()
      .numbers("color", "RGB", "Colour.", [](Item& i) -> std::vector<double>& { return i.color; })
      .range(0, 255)
      .optional_number("from_s", "s", "Start.",
                       [](Item& i) -> std::optional<double>& { return i.from_s; })
      .optional_integer("seed", "", "Seed.",
                        [](Item& i) -> std::optional<int64_t>& { return i.seed; });
  return b;
}

TEST(OptionBinding, ModifiersMarkTheLastKey) {
  const Schema s = item_binding().schema();
  ASSERT_EQ(s.keys().size(), 6u);
  EXPECT_TRUE(s.keys()[0].required);
  EXPECT_EQ(s.keys()[1].type, ValueType::kPath);
  EXPECT_TRUE(s.keys()[1].required);
  EXPECT_EQ(s.keys()[2].default_value, "1.0");
  EXPECT_EQ(s.keys()[3].default_value, "[60, 70, 140]");
  EXPECT_EQ(s.keys()[3].max, 255);
  EXPECT_FALSE(s.keys()[4].has_default);
  EXPECT_EQ(s.keys()[5].type, ValueType::kInt);
  EXPECT_THROW(config_of("file: a.png\n", s), ConfigError);  // no name
  EXPECT_THROW(config_of("name: x\nfile: a.png\ncolor: [0, 0, 300]\n", s), ConfigError);
  const Item i = item_binding().read(config_of("name: x\nfile: /a.png\nseed: 4\n", s));
  EXPECT_EQ(i.name, "x");
  EXPECT_EQ(i.file, "/a.png");
  EXPECT_EQ(i.speed_mps, 1.0);
  EXPECT_FALSE(i.from_s);
  EXPECT_EQ(i.seed, std::optional<int64_t>(4));
}

struct Antennas {
  std::vector<int64_t> ids = {1, 2, 3};
};

struct Streams {
  std::optional<std::string> truth;
};

TEST(OptionBinding, AnOptionalStringIsReadOnlyWhenSet) {
  const auto b = OptionBinding<Streams>().optional_text(
      "truth_stream", "Scoring only.", [](Streams& s) -> std::optional<std::string>& { return s.truth; });
  const Schema s = b.schema();
  EXPECT_EQ(s.keys()[0].type, ValueType::kString);
  EXPECT_FALSE(s.keys()[0].has_default);
  EXPECT_FALSE(b.read(config_of("{}\n", s)).truth);
  EXPECT_EQ(b.read(config_of("truth_stream: gt\n", s)).truth, std::optional<std::string>("gt"));
}

TEST(OptionBinding, AnIntegerListCarriesItsDefaultAndTheRangeOfEachElement) {
  const auto b = OptionBinding<Antennas>()
      .integers("ids", "", "Antennas.", [](Antennas& a) -> std::vector<int64_t>& { return a.ids; })
      .range(1, 5);
  const Schema s = b.schema();
  EXPECT_EQ(s.keys()[0].type, ValueType::kIntList);
  EXPECT_EQ(s.keys()[0].default_value, "[1, 2, 3]");
  EXPECT_THROW(config_of("ids: [6]\n", s), ConfigError);
  EXPECT_EQ(b.read(config_of("ids: [5, 4]\n", s)).ids, (std::vector<int64_t>{5, 4}));
}

}  // namespace
}  // namespace wisp
