// Config loading refuses hostile input by its limits (wisp/limits.hpp): alias bombs, devices
// and FIFOs named as config files, deep nesting and long include chains.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "wisp/config.hpp"
#include "e2e/wisp_cli.hpp"
#include "wisp/error.hpp"
#include "wisp/limits.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Each test in a fresh folder of its own (removed after it).
class ConfigLimits : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    return dir_.write(name, text);
  }
  test::TempDir dir_;
};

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

// Billion laughs: nine levels of nine aliases each expand to 9^9 values from a few lines.
std::string alias_bomb() {
  std::string text = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 9; ++i) text += (i ? ", " : "") + prev;
    text += "]\n";
  }
  return text;
}

TEST_F(ConfigLimits, AliasBombIsRefusedNamingTheLimitAndTheFile) {
  const std::string path = write("bomb.yaml", alias_bomb());
  const std::string message = config_error([&] { load_config_file(path); });
  EXPECT_THAT(message, HasSubstr(path + ":"));
  EXPECT_THAT(message, HasSubstr("alias expansion"));
  EXPECT_THAT(message, HasSubstr(std::to_string(kMaxConfigNodes)));
}

TEST_F(ConfigLimits, AliasBombInASetValueIsRefused) {
  ConfigNode root;
  std::string flow = alias_bomb();
  // --set takes one value: the same bomb as a flow map on one line.
  for (char& c : flow) c = c == '\n' ? ',' : c;
  const std::string message =
      config_error([&] { apply_override(root, "x={" + flow.substr(0, flow.size() - 1) + "}"); });
  EXPECT_THAT(message, HasSubstr("--set x="));
  EXPECT_THAT(message, HasSubstr("alias expansion"));
}

TEST_F(ConfigLimits, ModestAliasUseStillLoads) {
  const std::string path = write("ok.yaml", "base: &b {sigma: 1}\nx: *b\ny: *b\n");
  const ConfigNode root = load_config_file(path);
  ASSERT_NE(root.find("y"), nullptr);
  EXPECT_EQ(root.find("y")->find("sigma")->scalar, "1");
}

TEST_F(ConfigLimits, DeepNestingIsRefusedNamingTheLimit) {
  const size_t depth = kMaxConfigDepth + 10;
  const std::string path =
      write("deep.yaml", "x: " + std::string(depth, '[') + "1" + std::string(depth, ']') + "\n");
  const std::string message = config_error([&] { load_config_file(path); });
  EXPECT_THAT(message, HasSubstr(path + ":1:"));
  EXPECT_THAT(message, HasSubstr("nested at most " + std::to_string(kMaxConfigDepth)));
}

TEST_F(ConfigLimits, IncludeOfDevZeroIsRefusedAsNotARegularFile) {
  const std::string path = write("top.yaml", "include: /dev/zero\n");
  const std::string message = config_error([&] { load_config_file(path); });
  EXPECT_THAT(message, HasSubstr(path + ":1:"));
  EXPECT_THAT(message, HasSubstr("'/dev/zero': expected a regular file, found a character device"));
}

TEST_F(ConfigLimits, IncludeOfDevUrandomIsRefused) {
  const std::string path = write("top.yaml", "include: [/dev/urandom]\n");
  EXPECT_THAT(config_error([&] { load_config_file(path); }),
              HasSubstr("'/dev/urandom': expected a regular file"));
}

TEST_F(ConfigLimits, FifoAndDirectoryAreRefusedWithoutBlocking) {
  const std::string fifo = dir_.file("pipe.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(config_error([&] { load_config_file(fifo); }),
              HasSubstr("expected a regular file, found a FIFO"));
  EXPECT_THAT(config_error([&] { load_config_file(dir_.str()); }),
              HasSubstr("expected a regular file, found a directory"));
}

TEST_F(ConfigLimits, ConfigFileOverTheSizeLimitIsRefused) {
  const std::string path = dir_.file("big.yaml");
  { std::ofstream(path) << "x: 1\n"; }
  fs::resize_file(path, kMaxInputFileBytes + 1);  // sparse: no disk or time spent
  const std::string message = config_error([&] { load_config_file(path); });
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("more than the limit of 16 MiB"));
}

TEST_F(ConfigLimits, IncludeChainDeeperThanTheLimitIsRefused) {
  for (size_t i = 0; i <= kMaxIncludeDepth; ++i)
    write("f" + std::to_string(i) + ".yaml", "include: f" + std::to_string(i + 1) + ".yaml\n");
  write("f" + std::to_string(kMaxIncludeDepth + 1) + ".yaml", "x: 1\n");
  const std::string message =
      config_error([&] { load_config_file(dir_.file("f0.yaml")); });
  EXPECT_THAT(message, HasSubstr("at most " + std::to_string(kMaxIncludeDepth) + " includes deep"));
  EXPECT_THAT(message, HasSubstr(":1:"));
}

TEST_F(ConfigLimits, IncludeChainWithinTheLimitLoads) {
  for (size_t i = 0; i + 1 < kMaxIncludeDepth; ++i)
    write("f" + std::to_string(i) + ".yaml", "include: f" + std::to_string(i + 1) + ".yaml\n");
  write("f" + std::to_string(kMaxIncludeDepth - 1) + ".yaml", "x: 1\n");
  const ConfigNode root = load_config_file(dir_.file("f0.yaml"));
  ASSERT_NE(root.find("x"), nullptr);
}

}  // namespace
}  // namespace wisp
