// A run whose source yields no samples (a data file holding only its header) fails with exit
// 3 naming the source and its file, instead of writing an empty run that looks like a success.
#include <gtest/gtest.h>

#include <string>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

bool has(const CliResult& r, const std::string& part) {
  return r.output.find(part) != std::string::npos;
}

TEST(EmptySourceE2E, ARunWhoseSourceHasNoSamplesIsAnInputDataError) {
  TempDir dir;
  const std::string header_only = dir.write(
      "header.datalog",
      "temp_step  temp_sec  temp_nsec  robot_pos_x  robot_pos_y  robot_w_x  robot_w_y  "
      "robot_w_z  robot_w_w  theta_p  UL_level  UR_level  LL_level  LR_level C_level "
      "UL_level_a  UR_level_a  LL_level_a  LR_level_a C_level_a Feedback\n");
  const CliResult r = run_wisp("run config/wifi_herolab.yaml --quiet --output " +
                               dir.file("out") + " --set sources.0.file=" + header_only);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "no samples from source")) << r.output;
  EXPECT_TRUE(has(r, "sources[0] (type herolab, file '" + header_only + "')")) << r.output;
  EXPECT_TRUE(has(r, "hold only a header")) << r.output;
}

}  // namespace
}  // namespace wisp::test
