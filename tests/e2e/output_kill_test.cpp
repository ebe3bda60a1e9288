// A run's output folder under faults: killed with SIGKILL at 20 points spread over a run (the
// work and the writing), the folder is always the previous run or the new one, whole, never a
// mix and never with a half-written file; a run stopped by a file-size limit (what a full disk
// does to a write) fails with a message naming the file and leaves the previous run intact.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

extern char** environ;

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

// The files of a folder that are the same in every run of one config (not the timings).
std::map<std::string, std::string> deterministic_files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name == "metrics.json" || name == "report.md" || name == "report.html" ||
        name == "provenance.json") {
      files[name] = "";  // present; its contents hold wall-clock times or the command line
      continue;
    }
    files[name] = read_file(entry.path().string());
  }
  return files;
}

// The names of the files that differ between two folders (missing on either side included).
std::string differences(const std::map<std::string, std::string>& a,
                        const std::map<std::string, std::string>& b) {
  std::string out;
  for (const auto& [name, content] : a)
    if (!b.count(name) || b.at(name) != content) out += name + " ";
  for (const auto& [name, content] : b)
    if (!a.count(name)) out += name + " (only in the second) ";
  return out;
}

std::vector<std::string> run_args(const std::string& out, int seed) {
  return {WISP_EXE, "run", std::string(WISP_SOURCE_DIR) + "/config/sim_range.yaml", "--quiet",
          "--set", "sources.0.robot.laps=2", "--set", "run.seed=" + std::to_string(seed),
          "--output", out, "--force"};
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(OutputFaultsE2E, ARunKilledAtTwentyPointsLeavesThePreviousRunOrTheNewOneWhole) {
  TempDir dir;
  const std::string out = dir.file("run"), fresh = dir.file("fresh");
  ASSERT_EQ(wait_for(spawn(run_args(out, 1))), 0);
  const auto previous = deterministic_files(out);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(spawn(run_args(fresh, 2))), 0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto next = deterministic_files(fresh);
  ASSERT_NE(previous.at("trajectory.tum"), next.at("trajectory.tum"));

  size_t killed = 0, completed = 0;
  for (int k = 0; k < 20; ++k) {
    // Points spread evenly over the whole run, the last ones into and past its writing.
    const auto delay = std::chrono::duration<double>(run_s * (k + 0.5) / 18.0);
    const pid_t pid = spawn(run_args(out, 2 + (k % 2)));  // alternate what "new" is
    std::this_thread::sleep_for(delay);
    ::kill(pid, SIGKILL);
    const int code = wait_for(pid);
    (code == 128 + SIGKILL ? killed : completed) += 1;
    const auto now = deterministic_files(out);
    for (const auto& [name, content] : now)
      EXPECT_EQ(name.find(".partial"), std::string::npos) << "kill " << k << ": " << name;
    const int seed = nlohmann::json::parse(read_file(out + "/metrics.json")).at("seed").get<int>();
    if (seed == 2) {
      EXPECT_EQ(differences(now, next), "") << "kill " << k << ": not the whole seed-2 run";
    } else if (seed == 1) {
      EXPECT_EQ(differences(now, previous), "") << "kill " << k << ": the first run, changed";
    } else {
      // seed 3: a complete run of its own; every file of it is there and from one run.
      EXPECT_EQ(now.size(), next.size()) << "kill " << k;
      EXPECT_NE(now.at("trajectory.tum"), next.at("trajectory.tum")) << "kill " << k;
    }
  }
  EXPECT_GT(killed, 10u);  // most points fell inside a run
  // The next run removes the staging folders the killed ones left.
  ASSERT_EQ(wait_for(spawn(run_args(out, 1))), 0);
  for (const auto& entry : fs::directory_iterator(dir.str()))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos)
        << entry.path();
}

TEST(OutputFaultsE2E, AFileSizeLimitFailsTheRunWithAMessageAndKeepsThePreviousRun) {
  TempDir dir;
  const std::string out = dir.file("run");
  ASSERT_EQ(run_wisp("run config/sim_range.yaml --quiet --set sources.0.robot.laps=1 --output " +
                     out).exit_code, 0);
  const auto previous = deterministic_files(out);
  // 64 KiB a file: the trajectory fits, the plots do not.
  const CliResult r = run_shell("cd " + shell_quote(WISP_SOURCE_DIR) + " && ulimit -f 64 && " +
                                shell_quote(WISP_EXE) +
                                " run config/sim_range.yaml --quiet --set sources.0.robot.laps=1 "
                                "--set run.seed=5 --output " + shell_quote(out) + " --force");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot write output file"), std::string::npos) << r.output;
  EXPECT_EQ(differences(deterministic_files(out), previous), "");
  for (const auto& entry : fs::directory_iterator(dir.str()))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos)
        << entry.path();
}

}  // namespace
}  // namespace wisp::test
