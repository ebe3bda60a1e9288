#pragma once
// Which walks (path files) of a folder a run maps from and which it evaluates on.
#include <string>
#include <vector>

#include "wisp/config.hpp"

namespace wisp::ilc {

/// The keys that choose the walks.
struct WalkKeys {
  std::vector<std::string> map_walks, test_walks, exclude;
  int test_every = 0;  ///< 0: off
  int leave_out = -1;  ///< -1: off
};

struct WalkSelection {
  std::vector<size_t> map;   ///< indices into the sorted file list, in run order
  std::vector<size_t> test;  ///< idem; yielded after every mapping walk
};

/// Resolves the keys map_walks, test_walks, leave_out and exclude against `files`
/// (file names, sorted). A walk is named by its file name (with or without ".txt") or its
/// 0-based index. Defaults: every walk maps, none is tested; test_walks alone maps the rest.
/// Unknown walks, a walk both mapped and tested, and leave_out with map/test_walks are
/// ConfigErrors at the key of `config`.
WalkSelection select_walks(const Config& config, const WalkKeys& keys,
                           const std::vector<std::string>& files);

}  // namespace wisp::ilc
