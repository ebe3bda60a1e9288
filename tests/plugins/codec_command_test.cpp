// `wisp codec` run in-process: encode/decode files through the plugins, bench a folder, and
// the exit codes of bad input (3, with the byte offset), bad usage (2), missing plugin (4).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "codec_command.hpp"
#include "codec_test_support.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

Result run(std::vector<std::string> args) {
  args.push_back("--plugin-path");
  args.push_back(WISP_BUILD_PLUGIN_DIR);
  std::ostringstream out, err;
  const int code = codec_command(args, out, err);
  return {code, out.str(), err.str()};
}

class CodecCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wisp_codec_cmd_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<uint8_t> bytes(const std::string& name) const {
    std::ifstream f(path(name), std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

TEST_F(CodecCommand, EncodesAPngAndDecodesItBackBitExact) {
  const auto frames = real_depth_frames(true);
  if (frames.empty()) GTEST_SKIP() << "no 7-Scenes frames under " << WISP_DATA_DIR;
  for (const char* codec : {"rvl", "zstd", "codec_rvl"}) {
    Result r = run({"encode", "--codec", codec, frames[0], path("f.enc")});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("ratio"), std::string::npos) << r.out;
    r = run({"decode", "--codec", codec, path("f.enc"), path("f.raw")});
    ASSERT_EQ(r.code, 0) << r.err;
    const Image png = make_codec("codec_png")->decode(read_encoded_file(frames[0], "png"));
    EXPECT_EQ(bytes("f.raw"), *png.data) << codec;
    // Back to PNG too, and from a raw buffer with the layout given on the command line.
    ASSERT_EQ(run({"decode", "--codec", codec, path("f.enc"), path("back.png")}).code, 0);
    EXPECT_EQ(*make_codec("codec_png")->decode(read_encoded_file(path("back.png"), "png")).data,
              *png.data);
    r = run({"encode", "--codec", codec, "--set", "invalid_value=0", "--width", "640", "--height",
             "480", "--format", "depth16", path("f.raw"), path("g.enc")});
    ASSERT_EQ(r.code, 0) << r.err;
  }
}

TEST_F(CodecCommand, BenchReportsEveryCodecBitExact) {
  const auto frames = real_depth_frames(true);
  if (frames.size() < 3) GTEST_SKIP() << "no 7-Scenes frames under " << WISP_DATA_DIR;
  for (int i = 0; i < 3; ++i) fs::copy_file(frames[i], path("d" + std::to_string(i) + ".png"));
  Result r = run({"bench", dir_.string(), "--json", "--codec", "rvl", "--codec",
                  "zstd:level=3,predictor=up", "--codec", "png:level=1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // In-process (no wisp program to run again): each codec with new and with reused buffers,
  // under this process's malloc only.
  ASSERT_EQ(j.size(), 6u);
  int reused = 0;
  for (const auto& c : j) {
    EXPECT_EQ(c["frames"], 3);
    EXPECT_TRUE(c["bit_exact"].get<bool>()) << c.dump();
    EXPECT_GT(c["ratio"].get<double>(), 2.0) << c.dump();
    EXPECT_EQ(c["allocator"], "default") << c.dump();
    reused += c["buffers"] == "reused";
  }
  EXPECT_EQ(reused, 3);
  r = run({"bench", dir_.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("bit-exact"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not measured"), std::string::npos) << r.out;
}

TEST_F(CodecCommand, CorruptInputIsExitThreeWithTheOffset) {
  std::ofstream(path("bad.rvl"), std::ios::binary) << "WRVL\x01garbage";
  Result r = run({"decode", "--codec", "rvl", path("bad.rvl"), path("out.raw")});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("byte offset"), std::string::npos) << r.err;
  r = run({"encode", "--codec", "rvl", "--width", "4", "--height", "4", "--format", "depth16",
           path("bad.rvl"), path("x")});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("byte offset"), std::string::npos) << r.err;
  EXPECT_EQ(run({"decode", "--codec", "rvl", path("missing"), path("x")}).code, 3);
}

TEST_F(CodecCommand, UsageErrorsAreExitTwoAndMissingPluginsExitFour) {
  EXPECT_EQ(run({}).code, 2);
  EXPECT_EQ(run({"frobnicate"}).code, 2);
  EXPECT_EQ(run({"encode", "--codec", "rvl", "only_one_path"}).code, 2);
  EXPECT_EQ(run({"encode", "--codec", "rvl", "--set", "framing=tcp", "a.raw", "b"}).code, 2);
  EXPECT_EQ(run({"encode", "--codec", "rvl", "in.raw", "out"}).code, 2);  // no layout
  const Result r = run({"encode", "--codec", "no_such_codec", "a.png", "b"});
  EXPECT_EQ(r.code, 4) << r.err;
}

}  // namespace
}  // namespace wisp::test
