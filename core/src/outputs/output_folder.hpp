#pragma once
// A run's output folder appears whole or not at all. The files are written into a staging
// folder beside it (".<name>.partial-<pid>"); commit() then renames it into place, or, when a
// previous run is to be replaced, swaps the two in one atomic rename (Linux renameat2
// RENAME_EXCHANGE) and removes the old one. A reader of the folder sees the previous run or
// the new one, never a mix; a run killed midway leaves only its staging folder, which the
// next run writing beside it removes.
#include <string>

namespace wisp {

/// Decides, before a run starts, which folder it will write: `dir` when it does not exist or
/// is empty, or when `replace` is set. Otherwise, when the folder was chosen by the user
/// (`--output`), a ConfigError says it holds a previous run and how to replace it; when it is
/// a default (out/<run.name>, run.output), the first free "<dir>-2", "<dir>-3", ... is taken.
/// A path that exists but is not a folder, a folder holding anything a run does not write (a
/// config, a sub-folder: replacing the folder would delete it), or an empty path, is a
/// ConfigError.
std::string choose_output_folder(const std::string& dir, bool chosen_by_user, bool replace);

class OutputFolder {
 public:
  /// Creates the staging folder for `final_dir` (and `final_dir`'s parents). Throws
  /// wisp::Error (kExitFailure) naming the folder that could not be created.
  explicit OutputFolder(std::string final_dir);
  /// Removes the staging folder unless commit() succeeded.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where to write the files now.
  const std::string& staging() const { return staging_; }
  const std::string& final_dir() const { return final_; }
  /// Moves the staging folder into place, replacing a folder already there (the caller chose
  /// to, see choose_output_folder). Throws wisp::Error naming both paths when it cannot.
  void commit();

 private:
  std::string final_, staging_;
  bool committed_ = false;
};

}  // namespace wisp
