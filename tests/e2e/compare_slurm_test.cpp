// `wisp compare --executor print|slurm` and `--collect`: the batch scripts run the same runs as
// the local executor and the collected report equals the local one; a task that did not finish
// is named, and rerunning it alone completes the report. On a one-node Slurm cluster started by
// tests/slurm/cluster.sh where the machine allows (skipped, with the reason, where it does not).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

std::string compare_file(const TempDir& dir, const std::string& name, const std::string& seeds,
                         const std::string& second_variant_laps) {
  return dir.write(name, std::string("base: ") + WISP_SOURCE_DIR +
                             "/config/sim_range.yaml\n"
                             "seeds: " + seeds + "\n"
                             "variants:\n"
                             "  - {name: graph, set: [\"sources.0.robot.laps=1\"]}\n"
                             "  - {name: ekf, set: [\"sources.0.robot.laps=" +
                             second_variant_laps + "\", \"estimator={type: ekf}\"]}\n");
}

// The wall-clock fields are the only ones two runs of one grid may differ in.
nlohmann::json without_timing(nlohmann::json j) {
  for (auto& v : j["variants"])
    for (const char* k : {"step_ms_median", "runtime_s"}) {
      v["mean"].erase(k);
      v["std"].erase(k);
      for (auto& r : v["runs"]) r.erase(k);
    }
  return j;
}

nlohmann::json compare_json(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/compare.json"));
}

CliResult run_task_by_hand(const std::string& out, int task) {
  return run_shell("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash " +
               shell_quote(out + "/slurm/array.sh"));
}

TEST(CompareBatchE2E, PrintedArrayScriptRunByHandCollectsToTheLocalCompare) {
  TempDir dir;
  const std::string cfg = compare_file(dir, "cmp.yaml", "[1, 2]", "1");
  ASSERT_EQ(run_wisp("compare " + cfg + " --quiet --output " + dir.file("local")).exit_code, 0);
  const CliResult printed = run_wisp("compare " + cfg + " --executor print --time 5 --partition "
                                     "wisp --sbatch-arg=--mem=1G --output " + dir.file("batch"));
  ASSERT_EQ(printed.exit_code, 0) << printed.output;
  EXPECT_NE(printed.output.find("4 array tasks"), std::string::npos) << printed.output;
  const std::string array = read_file(dir.file("batch/slurm/array.sh"));
  for (const char* line : {"#SBATCH --array=0-3\n", "#SBATCH --time=5\n", "#SBATCH --partition=wisp\n",
                           "#SBATCH --mem=1G\n"})
    EXPECT_NE(array.find(line), std::string::npos) << line << "\n" << array;
  EXPECT_NE(read_file(dir.file("batch/slurm/collect.sh")).find("compare --collect"),
            std::string::npos);
  for (int task = 0; task < 4; ++task) {
    const CliResult r = run_task_by_hand(dir.file("batch"), task);
    ASSERT_EQ(r.exit_code, 0) << "task " << task << ": " << r.output;
  }
  const CliResult collected = run_wisp("compare --collect " + dir.file("batch"));
  ASSERT_EQ(collected.exit_code, 0) << collected.output;
  EXPECT_EQ(without_timing(compare_json(dir.file("batch"))),
            without_timing(compare_json(dir.file("local"))));
  EXPECT_TRUE(compare_json(dir.file("batch")).at("complete").get<bool>());
}

TEST(CompareBatchE2E, CollectNamesAMissingTaskThenCompletesOnceItIsRerunAlone) {
  TempDir dir;
  const std::string cfg = compare_file(dir, "cmp.yaml", "[1, 2]", "1");
  const std::string out = dir.file("batch");
  ASSERT_EQ(run_wisp("compare " + cfg + " --executor print --output " + out).exit_code, 0);
  for (int task : {0, 1, 3}) ASSERT_EQ(run_task_by_hand(out, task).exit_code, 0);
  const CliResult partial = run_wisp("compare --collect " + out);
  EXPECT_EQ(partial.exit_code, 5) << partial.output;
  const auto j = compare_json(out);
  EXPECT_FALSE(j.at("complete").get<bool>());
  ASSERT_EQ(j.at("missing_runs").size(), 1u);
  EXPECT_EQ(j["missing_runs"][0]["variant"], "ekf");
  EXPECT_EQ(j["missing_runs"][0]["seed"], 1);
  EXPECT_EQ(j["missing_runs"][0]["task"], 2);
  EXPECT_EQ(j["variants"][1]["runs"].size(), 1u);
  const std::string md = read_file(out + "/compare.md");
  EXPECT_NE(md.find("INCOMPLETE: 1 of 4 runs missing"), std::string::npos) << md;
  EXPECT_NE(md.find("| ekf | 1 | 2 |"), std::string::npos) << md;

  ASSERT_EQ(run_task_by_hand(out, 2).exit_code, 0);
  const CliResult complete = run_wisp("compare --collect " + out);
  EXPECT_EQ(complete.exit_code, 0) << complete.output;
  EXPECT_TRUE(compare_json(out).at("complete").get<bool>());
  EXPECT_EQ(compare_json(out)["variants"][1]["runs"].size(), 2u);
}

TEST(CompareBatchE2E, CollectOfAFolderThatIsNoCompareSaysWhatItNeeds) {
  TempDir dir;
  const CliResult r = run_wisp("compare --collect " + dir.str());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("compare_spec.json"), std::string::npos) << r.output;
  const CliResult flags = run_wisp("compare x.yaml --partition p");
  EXPECT_EQ(flags.exit_code, 2) << flags.output;
  EXPECT_NE(flags.output.find("--executor slurm"), std::string::npos) << flags.output;
}

// A one-node cluster for the duration of a test; `reason` says why it did not start.
class OneNodeCluster {
 public:
  OneNodeCluster() : script_(std::string(WISP_SOURCE_DIR) + "/tests/slurm/cluster.sh") {
    const CliResult r = run_shell(shell_quote(script_) + " start " + shell_quote(state_.str()));
    if (r.exit_code == 0) {
      conf_ = r.output.substr(0, r.output.find('\n'));
    } else {
      reason_ = r.output;
    }
  }
  ~OneNodeCluster() {
    if (!conf_.empty()) run_shell(shell_quote(script_) + " stop " + shell_quote(state_.str()));
  }
  bool up() const { return !conf_.empty(); }
  const std::string& reason() const { return reason_; }
  // `command` with this cluster's SLURM_CONF.
  CliResult run(const std::string& command) const {
    return run_shell("SLURM_CONF=" + shell_quote(conf_) + " " + command);
  }
  CliResult wisp(const std::string& args) const { return run(shell_quote(WISP_EXE) + " " + args); }
  // Waits until no job is queued or running; false after `seconds`.
  bool wait_idle(int seconds) const {
    for (int i = 0; i < seconds * 5; ++i) {
      if (run("squeue -h").output.empty()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return false;
  }

 private:
  std::string script_;
  TempDir state_;
  std::string conf_;
  std::string reason_;
};

TEST(CompareSlurmE2E, JobArrayOnAOneNodeClusterGivesTheLocalCompare) {
  OneNodeCluster cluster;
  if (!cluster.up()) GTEST_SKIP() << "no one-node Slurm cluster here: " << cluster.reason();
  TempDir dir;
  const std::string cfg = compare_file(dir, "cmp.yaml", "[1, 2]", "1");
  ASSERT_EQ(run_wisp("compare " + cfg + " --quiet --output " + dir.file("local")).exit_code, 0);
  const CliResult submitted =
      cluster.wisp("compare " + cfg + " --executor slurm --output " + dir.file("slurm"));
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  EXPECT_NE(submitted.output.find("submitted job array"), std::string::npos) << submitted.output;
  ASSERT_TRUE(cluster.wait_idle(120)) << cluster.run("squeue").output;
  ASSERT_TRUE(std::filesystem::exists(dir.file("slurm/compare.json")))
      << read_file(dir.file("slurm/logs/collect.log"));
  EXPECT_EQ(without_timing(compare_json(dir.file("slurm"))),
            without_timing(compare_json(dir.file("local"))));
  EXPECT_NE(read_file(dir.file("slurm/logs/task_3.log")).find("ATE"), std::string::npos);
}

TEST(CompareSlurmE2E, ATaskCancelledMidRunIsNamedAndRerunningItAloneCompletesTheTable) {
  OneNodeCluster cluster;
  if (!cluster.up()) GTEST_SKIP() << "no one-node Slurm cluster here: " << cluster.reason();
  TempDir dir;
  // Task 1 (ekf, 10 laps) runs for seconds: long enough to be cancelled while it runs.
  const std::string cfg = compare_file(dir, "cmp.yaml", "[1]", "10");
  const std::string out = dir.file("slurm");
  const CliResult submitted = cluster.wisp("compare " + cfg + " --executor slurm --output " + out);
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  const std::string job = submitted.output.substr(std::string("submitted job array ").size(),
                                                  submitted.output.find(" (") -
                                                      std::string("submitted job array ").size());
  bool running = false;
  for (int i = 0; i < 300 && !running; ++i) {
    running = cluster.run("squeue -h -j " + job + "_1 -o %T").output.find("RUNNING") !=
              std::string::npos;
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(running) << cluster.run("squeue").output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(cluster.run("scancel " + job + "_1").exit_code, 0);
  ASSERT_TRUE(cluster.wait_idle(120)) << cluster.run("squeue").output;
  const auto partial = compare_json(out);
  EXPECT_FALSE(partial.at("complete").get<bool>());
  ASSERT_EQ(partial.at("missing_runs").size(), 1u) << partial.dump(2);
  EXPECT_EQ(partial["missing_runs"][0]["variant"], "ekf");
  EXPECT_EQ(partial["missing_runs"][0]["log"], out + "/logs/task_1.log");
  EXPECT_NE(read_file(out + "/compare.md").find("INCOMPLETE"), std::string::npos);
  EXPECT_NE(read_file(out + "/logs/collect.log").find("incomplete"), std::string::npos);

  const CliResult rerun = cluster.run("sbatch --wait --array=1 " + shell_quote(out + "/slurm/array.sh"));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  const CliResult collected = cluster.wisp("compare --collect " + shell_quote(out));
  EXPECT_EQ(collected.exit_code, 0) << collected.output;
  EXPECT_TRUE(compare_json(out).at("complete").get<bool>());
}

}  // namespace
}  // namespace wisp::test
