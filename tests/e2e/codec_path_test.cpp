// The runtime decodes encoded image streams with the codec configured for their encoding.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

std::string config(bool with_codec, bool truncate) {
  std::string y = std::string("plugin_path: [") + WISP_TEST_PLUGIN_DIR + "]\n" +
                  "sources:\n  - type: encoded_frames\n    frames: 12\n    truncate: " +
                  (truncate ? "true" : "false") + "\n";
  if (with_codec) y += "codecs:\n  - type: xor_codec\n";
  y += "sensors:\n  - type: depth_check\nestimator:\n  type: graph\n  pose: se3\n"
       "evaluation: {align: none}\n";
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

}  // namespace
}  // namespace wisp::test
