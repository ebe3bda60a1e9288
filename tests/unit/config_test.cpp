// Configuration: parsing with locations, includes, --set overrides, dumps, schemas, getters.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "wisp/config.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// A fresh directory per test, removed afterwards, so tests can run in parallel.
class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wisp_config_test_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter++) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }

  fs::path dir_;
};

// The message of the ConfigError `f` throws, or a failure when it throws none.
template <typename F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.exit_code(), kExitUsage);
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

// Same shape and text, locations ignored.
bool same_tree(const ConfigNode& a, const ConfigNode& b) {
  if (a.kind != b.kind || a.scalar != b.scalar || a.items.size() != b.items.size() ||
      a.entries.size() != b.entries.size()) {
    return false;
  }
  for (size_t i = 0; i < a.items.size(); ++i) {
    if (!same_tree(a.items[i], b.items[i])) return false;
  }
  for (size_t i = 0; i < a.entries.size(); ++i) {
    if (a.entries[i].first != b.entries[i].first ||
        !same_tree(a.entries[i].second, b.entries[i].second)) {
      return false;
    }
  }
  return true;
}

ConfigNode parse(const std::string& text) { return parse_config_string(text, "test.yaml"); }

const ConfigNode& at_path(const ConfigNode& root, const std::string& dotted) {
  const ConfigNode* node = &root;
  size_t start = 0;
  while (true) {
    const size_t dot = dotted.find('.', start);
    node = node->find(dotted.substr(start, dot - start));
    if (node == nullptr) throw std::runtime_error("no node at " + dotted);
    if (dot == std::string::npos) return *node;
    start = dot + 1;
  }
}

Config view(const ConfigNode& root, const std::string& path = "") {
  auto shared = std::make_shared<const ConfigNode>(root);
  return Config(shared, shared.get(), path, 1);
}

// ------------------------------------------------------------------------------------------------
// Parsing

TEST(ConfigLocation, PrintsFileLineColumnOrJustFile) {
  EXPECT_EQ((SourceLocation{"a.yaml", 3, 7}).str(), "a.yaml:3:7");
  EXPECT_EQ((SourceLocation{"--set x=1", 0, 0}).str(), "--set x=1");
}

TEST(ConfigParse, RecordsOneBasedLocationsAndKeepsKeyOrder) {
  const ConfigNode root = parse("zeta: 1\nalpha:\n  beta: [1, 2]\n  gamma: x\nlist:\n  - 3\n");
  ASSERT_TRUE(root.is_map());
  ASSERT_EQ(root.entries.size(), 3u);
  EXPECT_EQ(root.entries[0].first, "zeta");
  EXPECT_EQ(root.entries[1].first, "alpha");
  EXPECT_EQ(at_path(root, "zeta").location.str(), "test.yaml:1:1");
  EXPECT_EQ(at_path(root, "alpha.gamma").location.str(), "test.yaml:4:3");
  EXPECT_EQ(at_path(root, "alpha.beta").items[1].location.str(), "test.yaml:3:13");
  EXPECT_EQ(at_path(root, "list").items[0].location.str(), "test.yaml:6:5");
  EXPECT_EQ(at_path(root, "alpha.gamma").scalar, "x");
}

TEST(ConfigParse, NullAndQuotedNullDiffer) {
  const ConfigNode root = parse("a:\nb: ~\nc: 'null'\n");
  EXPECT_TRUE(at_path(root, "a").is_null());
  EXPECT_TRUE(at_path(root, "b").is_null());
  EXPECT_TRUE(at_path(root, "c").is_scalar());
}

TEST_F(ConfigFiles, MalformedYamlNamesFileLineAndColumn) {
  const std::string path = write("bad.yaml", "run:\n  seed: 1\nsources: [1, 2\nother: 3\n");
  const std::string message = config_error([&] { load_config_file(path); });
  EXPECT_THAT(message, HasSubstr(path + ":4:"));
  EXPECT_THAT(message, HasSubstr("YAML syntax error"));
}

TEST_F(ConfigFiles, BadIndentationReportsItsLine) {
  const std::string path = write("indent.yaml", "a: 1\n  b: 2\n");
  EXPECT_THAT(config_error([&] { load_config_file(path); }),
              HasSubstr(path + ":2:4: YAML syntax error"));
}

TEST_F(ConfigFiles, MissingFileNamesThePath) {
  const std::string path = (dir_ / "nope.yaml").string();
  EXPECT_THAT(config_error([&] { load_config_file(path); }),
              HasSubstr("cannot open config file '" + path + "'"));
}

TEST(ConfigParse, DuplicateKeyIsAnError) {
  EXPECT_THAT(config_error([] { parse("a: 1\nb: 2\na: 3\n"); }),
              HasSubstr("test.yaml:3:1: duplicate key 'a' (first written at test.yaml:1:1)"));
}

// ------------------------------------------------------------------------------------------------
// Includes

TEST_F(ConfigFiles, IncludeDeepMergesAndTheIncludingFileWins) {
  write("common/base.yaml",
        "run: {seed: 1, name: base}\n"
        "wifi:\n  noise: {sigma: 4, bias: 0}\n  aps: [1, 2, 3]\n");
  const std::string top = write("top.yaml",
                                "include: common/base.yaml\n"
                                "wifi:\n  noise:\n    sigma: 6\n  aps: [9]\n"
                                "extra: true\n");
  const ConfigNode root = load_config_file(top);
  EXPECT_EQ(root.find("include"), nullptr);
  EXPECT_EQ(at_path(root, "run.seed").scalar, "1");
  EXPECT_EQ(at_path(root, "wifi.noise.sigma").scalar, "6");
  EXPECT_EQ(at_path(root, "wifi.noise.bias").scalar, "0");  // kept by the deep merge
  ASSERT_EQ(at_path(root, "wifi.aps").items.size(), 1u);   // lists are replaced, not merged
  EXPECT_EQ(at_path(root, "wifi.aps").items[0].scalar, "9");
  EXPECT_EQ(at_path(root, "extra").scalar, "true");
  // Each value remembers the file that wrote it.
  EXPECT_THAT(at_path(root, "wifi.noise.bias").location.str(), HasSubstr("base.yaml:3:"));
  EXPECT_EQ(at_path(root, "wifi.noise.sigma").location.str(), top + ":4:5");
}

TEST_F(ConfigFiles, IncludeListLoadsInOrderAndRecursively) {
  write("a.yaml", "x: a\ny: a\nz: a\n");
  write("sub/b.yaml", "include: ../a.yaml\ny: b\n");
  write("c.yaml", "z: c\n");
  const std::string top = write("top.yaml", "include: [sub/b.yaml, c.yaml]\n");
  const ConfigNode root = load_config_file(top);
  EXPECT_EQ(at_path(root, "x").scalar, "a");
  EXPECT_EQ(at_path(root, "y").scalar, "b");
  EXPECT_EQ(at_path(root, "z").scalar, "c");
}

TEST_F(ConfigFiles, IncludeCycleIsDetectedAndNamesTheChain) {
  const std::string a = write("a.yaml", "include: b.yaml\nx: 1\n");
  write("b.yaml", "y: 2\ninclude: a.yaml\n");
  const std::string message = config_error([&] { load_config_file(a); });
  EXPECT_THAT(message, HasSubstr("b.yaml:2:1: include cycle: "));
  EXPECT_THAT(message, HasSubstr("a.yaml -> "));
  EXPECT_THAT(message, HasSubstr("b.yaml -> "));
}

TEST_F(ConfigFiles, SelfIncludeIsACycle) {
  const std::string a = write("self.yaml", "include: ./self.yaml\n");
  EXPECT_THAT(config_error([&] { load_config_file(a); }), HasSubstr("include cycle"));
}

TEST_F(ConfigFiles, MissingIncludeNamesTheIncludingFileAndLine) {
  const std::string top = write("top.yaml", "x: 1\ninclude:\n  - missing.yaml\n");
  const std::string message = config_error([&] { load_config_file(top); });
  EXPECT_THAT(message, HasSubstr(top + ":3:5: include: cannot open config file '"));
  EXPECT_THAT(message, HasSubstr("missing.yaml'"));
}

TEST_F(ConfigFiles, IncludeOfSomethingOtherThanPathsIsAnError) {
  const std::string top = write("top.yaml", "include: {a: 1}\n");
  EXPECT_THAT(config_error([&] { load_config_file(top); }),
              HasSubstr(":1:1: include: expected a path or a list of paths, found a map"));
}

// ------------------------------------------------------------------------------------------------
// --set overrides

TEST(ConfigOverride, SetsNestedKeysCreatingMaps) {
  ConfigNode root = parse("run: {seed: 1}\n");
  apply_override(root, "run.seed=42");
  apply_override(root, "wifi.noise.sigma=5.5");
  EXPECT_EQ(at_path(root, "run.seed").scalar, "42");
  EXPECT_EQ(at_path(root, "wifi.noise.sigma").scalar, "5.5");
  EXPECT_EQ(at_path(root, "run.seed").location.str(), "--set run.seed=42");
  EXPECT_EQ(at_path(root, "run.seed").location.line, 0);
}

TEST(ConfigOverride, IndexesSequences) {
  ConfigNode root = parse("sources:\n  - {rate_hz: 1}\n  - {rate_hz: 2}\n");
  apply_override(root, "sources.1.rate_hz=10");
  EXPECT_EQ(at_path(root, "sources").items[1].find("rate_hz")->scalar, "10");
  EXPECT_EQ(at_path(root, "sources").items[0].find("rate_hz")->scalar, "1");
  const std::string message = config_error([&] { apply_override(root, "sources.5.rate_hz=1"); });
  EXPECT_THAT(message, HasSubstr("'sources' has 2 items"));
  EXPECT_THAT(message, HasSubstr("out of range"));
}

TEST(ConfigOverride, ValuesAreYaml) {
  ConfigNode root;
  apply_override(root, "a.list=[1, 2, 3]");
  apply_override(root, "a.map={x: 1, y: two}");
  apply_override(root, "a.text=hello world");
  ASSERT_TRUE(at_path(root, "a.list").is_sequence());
  EXPECT_EQ(at_path(root, "a.list").items.size(), 3u);
  EXPECT_EQ(at_path(root, "a.map.y").scalar, "two");
  EXPECT_EQ(at_path(root, "a.map.y").location.file, "--set a.map={x: 1, y: two}");
  EXPECT_EQ(at_path(root, "a.text").scalar, "hello world");
  // Everything after the first '=' is the value.
  apply_override(root, "a.expr=x=y");
  EXPECT_EQ(at_path(root, "a.expr").scalar, "x=y");
}

TEST(ConfigOverride, MalformedAssignmentsAreErrors) {
  ConfigNode root = parse("a: 1\n");
  EXPECT_THAT(config_error([&] { apply_override(root, "novalue"); }), HasSubstr("no '='"));
  EXPECT_THAT(config_error([&] { apply_override(root, "=3"); }), HasSubstr("empty key"));
  EXPECT_THAT(config_error([&] { apply_override(root, "a..b=3"); }),
              HasSubstr("empty component"));
  EXPECT_THAT(config_error([&] { apply_override(root, "b=[1, 2"); }),
              HasSubstr("--set b=[1, 2: YAML syntax error"));
  // "a" is a scalar, so it cannot hold "a.b".
  EXPECT_THAT(config_error([&] { apply_override(root, "a.b=3"); }),
              HasSubstr("expected 'a' to be a map"));
}

// ------------------------------------------------------------------------------------------------
// Dumps

TEST(ConfigYaml, RoundTripsStructureAndAwkwardScalars) {
  ConfigNode root = parse(
      "run: {seed: 7, name: \"a: b\"}\n"
      "strings: ['', ' lead', 'null', '~', '#x', 'yes', \"multi\\nline\", '- dash']\n"
      "empty_map: {}\n"
      "empty_list: []\n"
      "nothing:\n"
      "nested:\n  - {a: 1, b: [x, y]}\n  - [1, [2, 3]]\n");
  const std::string text = to_yaml(root);
  const ConfigNode back = parse_config_string(text, "dump.yaml");
  EXPECT_TRUE(same_tree(root, back)) << text;
  EXPECT_EQ(to_yaml(back), text);  // deterministic
  EXPECT_TRUE(at_path(back, "nothing").is_null());
  EXPECT_TRUE(at_path(back, "strings").items[2].is_scalar());  // 'null' stays a string
}

TEST(ConfigYaml, KeepsKeyOrder) {
  const std::string text = to_yaml(parse("b: 1\na: 2\nc: 3\n"));
  EXPECT_LT(text.find("b:"), text.find("a:"));
  EXPECT_LT(text.find("a:"), text.find("c:"));
}

// ------------------------------------------------------------------------------------------------
// Schemas

Schema sensor_schema() {
  Schema schema;
  schema.add("rate_hz", ValueType::kDouble, "10", "Hz", "Scan rate.").range(0.1, 100);
  schema.add("count", ValueType::kInt, "3", "", "How many.").range(1, 10);
  schema.add("enabled", ValueType::kBool, "true", "", "On or off.");
  schema.add("noise.sigma_m", ValueType::kDouble, "0.1", "m", "Range noise.").range(0, 5);
  schema.add("noise.model.kind", ValueType::kString, "gauss", "", "Noise model.");
  schema.add("loss", ValueType::kEnum, "huber", "", "Robust loss.")
      .one_of({"huber", "cauchy", "none"});
  schema.add("weights", ValueType::kDoubleList, "[1, 2]", "", "Weights.").range(0, 10);
  schema.add("ids", ValueType::kIntList, "[]", "", "AP ids.");
  schema.add("names", ValueType::kStringList, "[a]", "", "Names.");
  schema.add("file", ValueType::kPath, "", "", "A file.");
  schema.optional("label", ValueType::kString, "", "Free text.");
  schema.require("model", ValueType::kString, "", "Model name.");
  return schema;
}

TEST(SchemaValidate, AcceptsAGoodSectionAndFillsDefaults) {
  ConfigNode section = parse("model: x\nrate_hz: 20\nnoise:\n  sigma_m: 0.5\n");
  sensor_schema().validate(section, "wifi");
  EXPECT_EQ(at_path(section, "rate_hz").scalar, "20");
  EXPECT_EQ(at_path(section, "count").scalar, "3");
  EXPECT_EQ(at_path(section, "count").location.file, "<default>");
  EXPECT_EQ(at_path(section, "noise.sigma_m").scalar, "0.5");         // user's value kept
  EXPECT_EQ(at_path(section, "noise.model.kind").scalar, "gauss");     // nested default
  EXPECT_EQ(at_path(section, "weights").items.size(), 2u);
  EXPECT_TRUE(at_path(section, "file").is_scalar());
  EXPECT_EQ(at_path(section, "file").scalar, "");
  EXPECT_EQ(section.find("label"), nullptr);  // optional, no default: stays absent
}

TEST(SchemaValidate, NullSectionBecomesAMapOfDefaults) {
  Schema schema;
  schema.add("a.b", ValueType::kInt, "5", "", "");
  ConfigNode section;
  schema.validate(section, "s");
  ASSERT_TRUE(section.is_map());
  EXPECT_EQ(at_path(section, "a.b").scalar, "5");
}

TEST(SchemaValidate, UnknownKeySuggestsTheClosestKnownOne) {
  ConfigNode section = parse("model: x\nrate_hx: 5\nnoise:\n  sigam_m: 1\n");
  const std::string message =
      config_error([&] { sensor_schema().validate(section, "sensors[0] (wifi)"); });
  EXPECT_THAT(message, HasSubstr("test.yaml:2:1: sensors[0] (wifi).rate_hx: unknown key; did "
                                 "you mean 'rate_hz'?"));
  EXPECT_THAT(message,
              HasSubstr("test.yaml:4:3: sensors[0] (wifi).noise.sigam_m: unknown key; did you "
                        "mean 'sigma_m'?"));
}

TEST(SchemaValidate, FarOffUnknownKeyListsTheValidKeys) {
  Schema schema;
  schema.add("alpha", ValueType::kInt, "1", "", "");
  schema.add("beta", ValueType::kInt, "1", "", "");
  ConfigNode section = parse("completely_different: 1\n");
  EXPECT_THAT(config_error([&] { schema.validate(section, "s"); }),
              HasSubstr("s.completely_different: unknown key; valid keys are: alpha, beta"));
}

TEST(SchemaValidate, ReservedKeysAreSkippedAndSuggested) {
  Schema schema;
  schema.add("alpha", ValueType::kInt, "1", "", "");
  ConfigNode ok = parse("type: wifi\nalpha: 2\n");
  EXPECT_NO_THROW(schema.validate(ok, "s", {"type", "name"}));
  ConfigNode typo = parse("typ: wifi\n");
  EXPECT_THAT(config_error([&] { schema.validate(typo, "s", {"type"}); }),
              HasSubstr("did you mean 'type'?"));
}

TEST(SchemaValidate, KeyAtTheWrongDepthIsPointedToItsPlace) {
  ConfigNode section = parse("model: x\nsigma_m: 1\n");
  EXPECT_THAT(config_error([&] { sensor_schema().validate(section, "w"); }),
              HasSubstr("w.sigma_m: unknown key; did you mean 'noise.sigma_m'?"));
}

TEST(SchemaValidate, WrongTypesSayWhatWasExpectedAndFound) {
  ConfigNode section = parse(
      "model: x\nrate_hz: abc\ncount: 2.5\nenabled: maybe\nweights: 3\nnames: [a, [b]]\n"
      "noise: 4\n");
  const std::string message = config_error([&] { sensor_schema().validate(section, "w"); });
  EXPECT_THAT(message,
              HasSubstr("test.yaml:2:1: w.rate_hz: expected a number (double, Hz), found 'abc'"));
  EXPECT_THAT(message, HasSubstr("test.yaml:3:1: w.count: expected an integer (int), found '2.5'"));
  EXPECT_THAT(message,
              HasSubstr("test.yaml:4:1: w.enabled: expected a boolean (true/false), found 'maybe'"));
  EXPECT_THAT(message, HasSubstr("w.weights: expected a list of numbers (double), found '3'"));
  EXPECT_THAT(message, HasSubstr("test.yaml:6:12: w.names[1]: expected a string, found a list"));
  EXPECT_THAT(message, HasSubstr("w.noise: expected a map (with keys sigma_m, model), found '4'"));
}

TEST(SchemaValidate, ProblemsAreAllReportedSortedByPosition) {
  ConfigNode section = parse("enabled: maybe\nmodel: x\ncount: 99\nrate_hx: 1\n");
  const std::string message = config_error([&] { sensor_schema().validate(section, "w"); });
  const size_t first = message.find("w.enabled");
  const size_t second = message.find("w.count");
  const size_t third = message.find("w.rate_hx");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(second, std::string::npos);
  ASSERT_NE(third, std::string::npos);
  EXPECT_LT(first, second);
  EXPECT_LT(second, third);
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 2);
}

TEST(SchemaValidate, OutOfRangeNamesTheRangeAndUnit) {
  ConfigNode section = parse("model: x\nrate_hz: 500\ncount: 0\nweights: [1, 11]\n");
  const std::string message = config_error([&] { sensor_schema().validate(section, "w"); });
  EXPECT_THAT(message,
              HasSubstr("test.yaml:2:1: w.rate_hz: expected a value in [0.1, 100] Hz, found 500"));
  EXPECT_THAT(message, HasSubstr("w.count: expected a value in [1, 10], found 0"));
  EXPECT_THAT(message, HasSubstr("test.yaml:4:14: w.weights[1]: expected a value in [0, 10], "
                                 "found 11"));
}

TEST(SchemaValidate, NumbersFollowYaml) {
  Schema schema;
  schema.add("x", ValueType::kDouble, "0", "", "");
  schema.add("n", ValueType::kInt, "0", "", "");
  for (const char* text : {"1", "-2.5", "+3e2", ".5", ".inf", "-.inf", ".nan", "1.", "1E-3"}) {
    ConfigNode section = parse(std::string("x: ") + text + "\n");
    EXPECT_NO_THROW(schema.validate(section, "s")) << text;
  }
  for (const char* text : {"abc", "1,5", "inf", "nan", "1e", "0x10", "--1", "1.2.3"}) {
    ConfigNode section = parse(std::string("x: '") + text + "'\n");
    EXPECT_THROW(schema.validate(section, "s"), ConfigError) << text;
  }
  for (const char* text : {"1.0", "1e3", "12abc", "99999999999999999999"}) {
    ConfigNode section = parse(std::string("n: ") + text + "\n");
    EXPECT_THROW(schema.validate(section, "s"), ConfigError) << text;
  }
}

TEST(SchemaValidate, NanIsOutsideADeclaredRange) {
  Schema schema;
  schema.add("x", ValueType::kDouble, "0", "", "").range(0, 1);
  ConfigNode section = parse("x: .nan\n");
  EXPECT_THAT(config_error([&] { schema.validate(section, "s"); }),
              HasSubstr("expected a value in [0, 1], found .nan"));
}

TEST(SchemaValidate, MissingRequiredNamesTheSectionAndKey) {
  ConfigNode section = parse("rate_hz: 1\n");
  EXPECT_THAT(config_error([&] { sensor_schema().validate(section, "sources[0]"); }),
              HasSubstr("test.yaml:1:1: sources[0].model: missing required key, expected a "
                        "string: Model name."));
}

TEST(SchemaValidate, EnumListsTheChoicesAndSuggests) {
  ConfigNode section = parse("model: x\nloss: hubr\n");
  EXPECT_THAT(config_error([&] { sensor_schema().validate(section, "w"); }),
              HasSubstr("test.yaml:2:1: w.loss: expected one of 'huber', 'cauchy', 'none', "
                        "found 'hubr'; did you mean 'huber'?"));
}

TEST(SchemaValidate, DottedKeyWrittenLiterallyIsRejectedWithAHint) {
  ConfigNode section = parse("model: x\nnoise.sigma_m: 1\n");
  EXPECT_THAT(config_error([&] { sensor_schema().validate(section, "w"); }),
              HasSubstr("write nested maps instead (noise: {sigma_m: ...})"));
}

TEST(SchemaValidate, SectionThatIsNotAMapIsRejected) {
  ConfigNode section = parse("[1, 2]\n");
  EXPECT_THAT(config_error([&] { sensor_schema().validate(section, "w"); }),
              HasSubstr("w: expected a map of settings, found a list of 2 items"));
}

TEST(SchemaDeclare, DuplicateKeysAndBadDefaultsAreProgrammingErrors) {
  Schema schema;
  schema.add("a", ValueType::kInt, "1", "", "");
  EXPECT_THROW(schema.optional("a", ValueType::kInt, "", ""), std::logic_error);
  EXPECT_THROW(schema.require("b..c", ValueType::kInt, "", ""), std::logic_error);

  Schema bad;
  bad.add("n", ValueType::kInt, "not a number", "", "");
  ConfigNode section;
  EXPECT_THROW(bad.validate(section, "s"), std::logic_error);
}

TEST(SchemaDeclare, FlagsFollowTheDeclaringFunction) {
  Schema schema = sensor_schema();
  ASSERT_NE(schema.find("rate_hz"), nullptr);
  EXPECT_TRUE(schema.find("rate_hz")->has_default);
  EXPECT_FALSE(schema.find("label")->has_default);
  EXPECT_FALSE(schema.find("label")->required);
  EXPECT_TRUE(schema.find("model")->required);
  EXPECT_EQ(schema.find("nope"), nullptr);
}

TEST(SchemaExplain, ListsEveryKeyDeterministically) {
  const Schema schema = sensor_schema();
  const std::string text = schema.explain("wifi sensor");
  EXPECT_EQ(text.rfind("wifi sensor\n", 0), 0u);
  for (const KeySpec& spec : schema.keys()) EXPECT_THAT(text, HasSubstr(spec.key));
  EXPECT_THAT(text, HasSubstr("huber|cauchy|none"));
  EXPECT_THAT(text, HasSubstr("[0.1, 100]"));
  EXPECT_THAT(text, HasSubstr("required"));
  EXPECT_THAT(text, HasSubstr("Range noise."));
  EXPECT_EQ(text, sensor_schema().explain("wifi sensor"));
  // Aligned: the type column starts at the same offset on every row.
  std::istringstream lines(text);
  std::string line, rate, count;
  while (std::getline(lines, line)) {
    if (line.find("rate_hz") != std::string::npos) rate = line;
    if (line.find("  count") != std::string::npos) count = line;
  }
  EXPECT_EQ(rate.find("double"), count.find("int"));
}

// ------------------------------------------------------------------------------------------------
// Getters

TEST(ConfigGet, TypedGettersAndDottedKeys) {
  const ConfigNode root = parse(
      "flag: yes\nn: -4\nx: 2\ns: text\nlist: [1, 2.5]\nints: [3, 4]\nnames: [a, b]\n"
      "noise: {sigma_m: 0.25}\nsources:\n  - {rate: 3}\n  - {rate: 4}\nempty:\n");
  const Config config = view(root, "sensor");
  EXPECT_TRUE(config.get_bool("flag"));
  EXPECT_EQ(config.get_int("n"), -4);
  EXPECT_DOUBLE_EQ(config.get_double("x"), 2.0);  // an int is a number too
  EXPECT_EQ(config.get_string("s"), "text");
  EXPECT_EQ(config.get_doubles("list"), (std::vector<double>{1, 2.5}));
  EXPECT_EQ(config.get_ints("ints"), (std::vector<int64_t>{3, 4}));
  EXPECT_EQ(config.get_strings("names"), (std::vector<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(config.get_double("noise.sigma_m"), 0.25);
  EXPECT_EQ(config.get_int("sources.1.rate"), 4);
  EXPECT_TRUE(config.has("noise.sigma_m"));
  EXPECT_FALSE(config.has("noise.bias"));
  EXPECT_FALSE(config.has("empty"));
  EXPECT_EQ(config.where("noise.sigma_m").str(), "test.yaml:8:9");
}

TEST(ConfigGet, MissingAndWrongTypeSayWhere) {
  const ConfigNode root = parse("n: abc\nsub: {a: 1}\n");
  const Config config = view(root, "wifi");
  EXPECT_EQ(config_error([&] { config.get_int("nope"); }), "test.yaml:1:1: wifi.nope: missing key");
  EXPECT_EQ(config_error([&] { config.get_int("n"); }),
            "test.yaml:1:1: wifi.n: expected an integer, found 'abc'");
  EXPECT_THAT(config_error([&] { config.get_doubles("sub"); }),
              HasSubstr("wifi.sub: expected a list of numbers, found a map"));
  EXPECT_THAT(config_error([&] { config.fail("sub.a", "must be odd"); }),
              HasSubstr("test.yaml:2:7: wifi.sub.a: must be odd"));
}

TEST(ConfigGet, RootViewPrintsKeysWithoutALeadingDot) {
  const Config config = view(parse("a: 1\n"));
  EXPECT_EQ(config_error([&] { config.get_string("b"); }), "test.yaml:1:1: b: missing key");
}

TEST(ConfigGet, ChildAndItemsAreSectionsOfTheirOwn) {
  const ConfigNode root = parse("noise: {sigma: 2}\nsources:\n  - {rate: 1}\n  - {rate: 2}\n");
  const Config config = view(root, "run");
  const Config noise = config.child("noise");
  EXPECT_EQ(noise.path(), "run.noise");
  EXPECT_DOUBLE_EQ(noise.get_double("sigma"), 2.0);
  EXPECT_EQ(noise.seed(), config.seed());
  const std::vector<Config> sources = config.items("sources");
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_EQ(sources[1].path(), "run.sources[1]");
  EXPECT_EQ(sources[1].get_int("rate"), 2);
  EXPECT_THAT(config_error([&] { sources[0].get_int("missing"); }),
              HasSubstr("run.sources[0].missing: missing key"));
  EXPECT_THAT(config_error([&] { config.child("sources"); }),
              HasSubstr("run.sources: expected a map, found a list of 2 items"));
}

TEST_F(ConfigFiles, GetPathResolvesAgainstTheDeclaringFile) {
  write("conf/base.yaml", "data: ../data/run1\n");
  const std::string top = write("top.yaml",
                                "include: conf/base.yaml\nout: results/./x\nabs: /tmp/abs\n");
  ConfigNode root = load_config_file(top);
  apply_override(root, "cli=here/file.txt");
  const Config config = view(root);
  EXPECT_EQ(config.get_path("data"), fs::absolute(dir_ / "data/run1").lexically_normal().string());
  EXPECT_EQ(config.get_path("out"), fs::absolute(dir_ / "results/x").lexically_normal().string());
  EXPECT_EQ(config.get_path("abs"), "/tmp/abs");
  EXPECT_EQ(config.get_path("cli"),
            (fs::current_path() / "here/file.txt").lexically_normal().string());
}

TEST_F(ConfigFiles, APathThatRefersToAnotherFollowsItWhereverItWasSet) {
  write("conf/base.yaml",
        "sources:\n  - {type: ilc, path: ../data/F4/path_data_files}\n"
        "plan: ${sources.0.path}/../geojson_map.json\n"
        "label: run on ${sources.0.type} at $${literal}\n");
  const std::string top = write("top.yaml", "include: conf/base.yaml\n");
  {
    const Config config = view(load_config_file(top));
    EXPECT_EQ(config.get_path("plan"),
              fs::absolute(dir_ / "data/F4/geojson_map.json").lexically_normal().string());
    EXPECT_EQ(config.get_string("label"), "run on ilc at ${literal}");
  }
  // --set of the referenced path (relative to the current directory) carries the plan along.
  ConfigNode root = load_config_file(top);
  apply_override(root, "sources.0.path=other/F2/path_data_files");
  const Config moved = view(root);
  EXPECT_EQ(moved.get_path("plan"),
            (fs::current_path() / "other/F2/geojson_map.json").lexically_normal().string());
  // A plugin's section sees the same document.
  EXPECT_EQ(moved.items("sources")[0].get_path("path"),
            (fs::current_path() / "other/F2/path_data_files").lexically_normal().string());
}

TEST_F(ConfigFiles, ABrokenReferenceNamesTheKeyTheFileAndWhatWasExpected) {
  const std::string top = write("refs.yaml",
                                "missing: ${nowhere.key}\n"
                                "open: ${sources\n"
                                "self: ${self}\n"
                                "list: ${items}\n"
                                "items: [1, 2]\n"
                                "b0: xxxxxxxxxxxxxxxx\n"
                                "b1: ${b0}${b0}${b0}${b0}${b0}${b0}${b0}${b0}\n"
                                "b2: ${b1}${b1}${b1}${b1}${b1}${b1}${b1}${b1}\n"
                                "b3: ${b2}${b2}${b2}${b2}${b2}${b2}${b2}${b2}\n"
                                "b4: ${b3}${b3}${b3}${b3}${b3}${b3}${b3}${b3}\n"
                                "b5: ${b4}${b4}${b4}${b4}${b4}${b4}${b4}${b4}\n"
                                "e0: ''\n" + [] {
                                  std::string lines;
                                  for (int level = 1; level <= 4; ++level) {
                                    lines += "e" + std::to_string(level) + ": ";
                                    for (int k = 0; k < 100; ++k)
                                      lines += "${e" + std::to_string(level - 1) + "}";
                                    lines += "\n";
                                  }
                                  return lines;
                                }());
  const Config config = view(load_config_file(top));
  EXPECT_THAT(config_error([&] { config.get_path("missing"); }),
              AllOf(HasSubstr("refs.yaml:1"), HasSubstr("${nowhere.key}: no such key")));
  EXPECT_THAT(config_error([&] { config.get_string("open"); }),
              AllOf(HasSubstr("refs.yaml:2"), HasSubstr("unterminated reference")));
  EXPECT_THAT(config_error([&] { config.get_string("self"); }),
              HasSubstr("references nest deeper than 8"));
  EXPECT_THAT(config_error([&] { config.get_string("list"); }),
              HasSubstr("${items}: expected a string or number there, found a list of 2 items"));
  // 16 bytes copied 8 times a level, five levels: half a megabyte, refused at the limit.
  EXPECT_EQ(config.get_string("b4").size(), 16u * 8 * 8 * 8 * 8);
  EXPECT_THAT(config_error([&] { config.get_string("b5"); }),
              AllOf(HasSubstr("refs.yaml:11"), HasSubstr("expand to more than 65536 bytes")));
  // 100 empty references a line, four lines deep: 10^8 expansions, stopped at 10^4.
  EXPECT_EQ(config.get_string("e1"), "");
  EXPECT_THAT(config_error([&] { config.get_string("e4"); }),
              HasSubstr("expands more than 10000 ${...} references"));
}

// ------------------------------------------------------------------------------------------------
// Seeds and suggestions

TEST(ConfigSeed, StableAndDistinct) {
  EXPECT_EQ(derive_seed(42, "wifi"), derive_seed(42, "wifi"));
  std::set<uint64_t> seen;
  for (uint64_t run = 0; run < 4; ++run) {
    for (const char* name : {"wifi", "wifi2", "vision", "odometry", ""}) {
      seen.insert(derive_seed(run, name));
    }
  }
  EXPECT_EQ(seen.size(), 20u);
  // Pinned (checked against an independent splitmix64(fnv1a64(name) ^ splitmix64(seed))):
  // a change here would change the random draws of every recorded run.
  EXPECT_EQ(derive_seed(1, "sim"), 0xb0c89e2f70f3d66full);
  EXPECT_EQ(derive_seed(0, ""), 0x5b21f68ffa77f14cull);
}

TEST(ConfigEditDistance, IsLevenshtein) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("rate_hz", "rate_hx"), 1u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
}

TEST(ConfigValueType, NamesEveryType) {
  EXPECT_STREQ(to_string(ValueType::kDouble), "double");
  EXPECT_STREQ(to_string(ValueType::kEnum), "enum");
  EXPECT_STREQ(to_string(ValueType::kStringList), "string list");
}

}  // namespace
}  // namespace wisp
