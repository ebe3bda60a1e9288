#pragma once
// Output files appear complete or not at all: each is written under a temporary sibling name
// and renamed into place, so a run that fails midway never leaves a half-written file.
#include <functional>
#include <string>

namespace wisp {

/// Writes `content` to `path` atomically. Throws wisp::Error (kExitFailure) naming the file.
void write_file_atomically(const std::string& path, const std::string& content);

/// Calls `write(temporary_path)`, then renames the temporary file to `path`. Any exception of
/// `write` becomes a wisp::Error (kExitFailure) naming `path`; the temporary file is removed.
void write_atomically_with(const std::string& path,
                           const std::function<void(const std::string&)>& write);

}  // namespace wisp
