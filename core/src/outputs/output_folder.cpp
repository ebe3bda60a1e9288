#include "outputs/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

bool holds_something(const fs::path& dir) {
  std::error_code error;
  return fs::directory_iterator(dir, error) != fs::directory_iterator();
}

// A file a run writes (or a writer's temporary): replacing a folder of only these loses
// nothing but a previous run.
bool is_run_output(const fs::directory_entry& entry) {
  if (!entry.is_regular_file()) return false;
  const std::string ext = entry.path().extension().string();
  for (const char* e : {".tum", ".kitti", ".svg", ".csv", ".json", ".md", ".html", ".partial",
                        ".log"})
    if (ext == e) return true;
  return entry.path().filename() == "trajectory_kitti_times.txt";
}

// The first entry of `dir` that no run writes, or "" when there is none.
std::string foreign_entry(const fs::path& dir) {
  std::error_code error;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error))
    if (!is_run_output(*it)) return it->path().filename().string();
  return "";
}

std::string staging_prefix(const fs::path& final_dir) {
  return "." + final_dir.filename().string() + ".partial-";
}

// Staging folders of runs that were killed: their process is gone.
void remove_abandoned_staging(const fs::path& final_dir) {
  const fs::path parent = final_dir.parent_path().empty() ? fs::path(".") : final_dir.parent_path();
  const std::string prefix = staging_prefix(final_dir);
  std::error_code error;
  for (fs::directory_iterator it(parent, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const long pid = std::strtol(rest.c_str(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;  // still running
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

}  // namespace

std::string choose_output_folder(const std::string& dir, bool chosen_by_user, bool replace) {
  if (dir.empty()) throw ConfigError("output folder: expected a path, found ''");
  std::error_code error;
  const fs::file_status status = fs::status(dir, error);
  if (fs::exists(status) && !fs::is_directory(status))
    throw ConfigError("output folder " + dir + ": exists and is not a folder");
  if (!fs::exists(status) || !holds_something(dir)) return dir;
  // Replacing the folder would delete what else it holds.
  const std::string foreign = foreign_entry(dir);
  if (!foreign.empty())
    throw ConfigError("output folder " + dir + " holds '" + foreign +
                      "', which is not a run's output; a run replaces its folder as a whole, so "
                      "choose a new or empty folder");
  if (replace) return dir;
  if (chosen_by_user)
    throw ConfigError("output folder " + dir + " holds a previous run; --force replaces it " +
                      "(as a whole, once the new run is written), or choose another --output");
  for (int n = 2;; ++n) {
    const std::string candidate = dir + "-" + std::to_string(n);
    if (!fs::exists(candidate) || (fs::is_directory(candidate) && !holds_something(candidate)))
      return candidate;
  }
}

OutputFolder::OutputFolder(std::string final_dir) : final_(std::move(final_dir)) {
  const fs::path final_path(final_);
  const fs::path parent =
      final_path.parent_path().empty() ? fs::path(".") : final_path.parent_path();
  std::error_code error;
  fs::create_directories(parent, error);
  if (error || !fs::is_directory(parent))
    throw Error("cannot create output directory " + final_ + ": its parent " + parent.string() +
                    ": " + (error ? error.message() : "a file of that name exists"),
                kExitFailure);
  if (fs::exists(final_path, error)) {
    if (!fs::is_directory(final_path, error))
      throw Error("cannot write output directory " + final_ + ": a file of that name exists",
                  kExitFailure);
    const std::string foreign = foreign_entry(final_path);
    if (!foreign.empty())
      throw Error("cannot replace output directory " + final_ + ": it holds '" + foreign +
                      "', which is not a run's output (" +
                      (final_path / foreign).string() + ")",
                  kExitFailure);
  }
  remove_abandoned_staging(final_path);
  staging_ = (parent / (staging_prefix(final_path) + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, error);
  fs::create_directory(staging_, error);
  if (error)
    throw Error("cannot create output directory " + staging_ + ": " + error.message(),
                kExitFailure);
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void OutputFolder::commit() {
  std::error_code error;
  const bool exists = fs::exists(final_, error);
  if (!exists) {
    fs::rename(staging_, final_, error);
    if (error)
      throw Error("cannot move " + staging_ + " to " + final_ + ": " + error.message(),
                  kExitFailure);
    committed_ = true;
    return;
  }
  // One atomic swap: readers see the old folder or the new, never neither.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0)
    throw Error("cannot replace " + final_ + " with " + staging_ + ": " + std::strerror(errno),
                kExitFailure);
  committed_ = true;
  fs::remove_all(staging_, error);  // now the previous run
}

}  // namespace wisp
