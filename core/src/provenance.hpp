#pragma once
// provenance.json: what produced a run's outputs — the exact config (and its SHA-256), the
// command line, seed, plugins with versions and files, and the wisp build that ran it.
#include <string>

#include "run_record.hpp"

namespace wisp {

/// The git commit wisp was built from (CMake's WISP_GIT_COMMIT), or "unknown".
std::string wisp_git_commit();

/// Lower-case hex SHA-256 of `bytes`. Throws wisp::Error if OpenSSL fails.
std::string sha256_hex(const std::string& bytes);

/// The provenance document (pretty JSON, sorted keys, trailing newline). Deterministic: no
/// time stamps, so two runs of the same config by the same build give the same bytes.
std::string provenance_json(const RunRecord& record);

}  // namespace wisp
