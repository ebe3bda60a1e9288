// The runtime decodes encoded image streams with the codec configured for their encoding; a
// frame it cannot decode stops a file's run and is dropped (counted) from a live source's.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

std::string config(bool with_codec, bool truncate, const std::string& source_extra = "") {
  std::string y = std::string("plugin_path: [") + WISP_TEST_PLUGIN_DIR + "]\n" +
                  "sources:\n  - type: encoded_frames\n    frames: 12\n    truncate: " +
                  (truncate ? "true" : "false") + "\n" + source_extra;
  if (with_codec) y += "codecs:\n  - type: xor_codec\n";
  y += "sensors:\n  - type: depth_check\n  - type: pose_probe\n"
       "estimator:\n  type: graph\n  pose: se3\nevaluation: {align: none}\n";
  return y;
}

TEST(CodecPathE2E, EncodedDepthArrivesDecodedBitExact) {
  TempDir dir;
  const CliResult r =
      run_wisp("run " + dir.write("c.yaml", config(true, false)) + " --quiet --output " +
               dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(dir.file("out/metrics.json")));
  const std::string dump = m.dump();
  EXPECT_NE(dump.find("\"frames_ok\":12.0"), std::string::npos) << m.dump(2);
  EXPECT_NE(dump.find("\"frames_bad\":0.0"), std::string::npos) << m.dump(2);
  EXPECT_LT(m.at("ate_rmse_m").get<double>(), 0.01);
}

TEST(CodecPathE2E, EncodedStreamWithoutItsCodecIsAConfigError) {
  TempDir dir;
  const CliResult r = run_wisp("run " + dir.write("c.yaml", config(false, false)) +
                               " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no codec for 'xor'"), std::string::npos) << r.output;
}

TEST(CodecPathE2E, CorruptStreamIsAnInputDataErrorWithTheOffset) {
  TempDir dir;
  const CliResult r = run_wisp("run " + dir.write("c.yaml", config(true, true)) +
                               " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("byte offset 63"), std::string::npos) << r.output;
}

TEST(CodecPathE2E, ACorruptFrameOfAFileStopsTheRunNamingStreamAndTime) {
  TempDir dir;
  const CliResult r = run_wisp("run " + dir.write("c.yaml", config(true, false, "    corrupt_every: 4\n")) +
                               " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("source 'encoded_frames', stream 'rgbd' at t=0.3 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("byte offset 63"), std::string::npos) << r.output;
}

TEST(CodecPathE2E, ACorruptFrameOfALiveSourceIsDroppedCountedAndTheRunGoesOn) {
  TempDir dir;
  const CliResult r = run_wisp(
      "run " + dir.write("c.yaml", config(true, false, "    corrupt_every: 4\n    live: true\n")) +
      " --quiet --output " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Frames 3, 7 and 11 of 12 are cut short: dropped with a warning each, the rest decode.
  EXPECT_NE(r.output.find("warning: source 'encoded_frames', stream 'rgbd' at t=0.7 s: dropped "
                          "an undecodable frame"),
            std::string::npos)
      << r.output;
  const auto m = nlohmann::json::parse(read_file(dir.file("out/metrics.json")));
  EXPECT_EQ(m.at("frames_undecodable").get<int>(), 3) << m.dump(2);
  EXPECT_EQ(m["sensors"]["depth_check"]["frames_ok"].get<double>(), 9) << m.dump(2);
  EXPECT_EQ(m["sensors"]["depth_check"]["frames_bad"].get<double>(), 0) << m.dump(2);
  EXPECT_EQ(m["codecs"]["xor_codec"]["decoded"].get<double>(), 9) << m.dump(2);
  EXPECT_LT(m.at("ate_rmse_m").get<double>(), 0.01);
}

// A sensor's after_update() sees the estimate of its own sample; its process() the one before.
// A live source's frame that arrives 0.4 s late is used: the runtime hands it to the sensors
// (late_samples), the graph attaches its pose fix where it belongs (late_measurements), and
// the run's ATE stays that of the frames in order. From a file the same order is an error.
TEST(CodecPathE2E, ALateSampleOfALiveSourceIsUsedAndCounted) {
  TempDir dir;
  const std::string late = "    late_frame: 3\n    late_by: 4\n";  // 12 frames, 0.1 s apart
  const CliResult r =
      run_wisp("run " + dir.write("c.yaml", config(true, false, "    live: true\n" + late)) +
               " --quiet --output " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(dir.file("out/metrics.json")));
  EXPECT_EQ(m.at("late_samples").get<int>(), 1) << m.dump(2);
  EXPECT_EQ(m["sensors"]["depth_check"]["frames_ok"].get<double>(), 12) << m.dump(2);
  EXPECT_EQ(m["estimator"]["late_measurements"].get<double>(), 1) << m.dump(2);
  EXPECT_EQ(m["estimator"]["measurements_dropped"].get<double>(), 0) << m.dump(2);
  EXPECT_LT(m.at("ate_rmse_m").get<double>(), 0.01);
  const CliResult file = run_wisp("run " + dir.write("f.yaml", config(true, false, late)) +
                                  " --quiet --output " + dir.file("out2"));
  EXPECT_EQ(file.exit_code, 3) << file.output;
  EXPECT_NE(file.output.find("samples of a source must be in time order"), std::string::npos)
      << file.output;
}

TEST(CodecPathE2E, AfterUpdateSeesTheEstimateOfItsSample) {
  TempDir dir;
  const CliResult r = run_wisp("run " + dir.write("c.yaml", config(true, false)) +
                               " --quiet --output " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(dir.file("out/metrics.json")));
  const auto& probe = m["sensors"]["pose_probe"];
  EXPECT_EQ(probe["after_update_calls"].get<double>(), 12) << probe.dump();
  EXPECT_EQ(probe["pose_of_sample_after_update"].get<double>(), 12) << probe.dump();
  EXPECT_EQ(probe["pose_of_sample_in_process"].get<double>(), 0) << probe.dump();
}

}  // namespace
}  // namespace wisp::test

namespace wisp::test {
namespace {

TEST(CodecBenchE2E, MeasuresNewAndReusedBuffersUnderBothMallocSettingsInOneRun) {
  namespace fs = std::filesystem;
  const fs::path src = fs::path(WISP_DATA_DIR) / "rgbd" / "7scenes";
  if (!fs::exists(src / "frame-000000.depth.png"))
    GTEST_SKIP() << "no 7-Scenes frames under " << WISP_DATA_DIR;
  TempDir dir;
  for (int i = 0; i < 3; ++i) {
    const std::string name = "frame-00000" + std::to_string(i) + ".depth.png";
    fs::copy_file(src / name, dir.file(name));
  }
  const CliResult r = run_wisp("codec bench " + dir.str() + " --json --codec rvl --codec zstd");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j.size(), 8u) << r.output;  // 2 codecs x {new, reused} x {default, glibc keeps}
  int kept = 0;
  for (const auto& row : j) {
    EXPECT_TRUE(row["bit_exact"].get<bool>()) << row.dump();
    EXPECT_EQ(row["frames"], 3) << row.dump();
    kept += row["allocator"] == "glibc keeps";
  }
  EXPECT_EQ(kept, 4);
  const CliResult table = run_wisp("codec bench " + dir.str() + " --codec rvl");
  ASSERT_EQ(table.exit_code, 0) << table.output;
  EXPECT_NE(table.output.find("glibc keeps"), std::string::npos) << table.output;
  EXPECT_NE(table.output.find("rvl reused/default vs new/glibc keeps: encode "), std::string::npos)
      << table.output;
  EXPECT_NE(table.output.find("note: 3 frames"), std::string::npos) << table.output;
}

}  // namespace
}  // namespace wisp::test
