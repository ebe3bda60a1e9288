#include "walk_selection.hpp"

#include <algorithm>
#include <set>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::ilc {
namespace {

size_t resolve(const Config& config, const std::string& key, const std::string& walk,
               const std::vector<std::string>& files) {
  if (const auto i = parse_int(walk)) {
    if (*i >= 0 && static_cast<size_t>(*i) < files.size()) return static_cast<size_t>(*i);
    config.fail(key, "walk index " + walk + " is out of range: there are " +
                         std::to_string(files.size()) + " walks (0.." +
                         std::to_string(files.size() - 1) + ")");
  }
  for (size_t i = 0; i < files.size(); ++i)
    if (files[i] == walk || files[i] == walk + ".txt") return i;
  config.fail(key, "no walk named '" + walk + "' (expected a file name of the folder, e.g. '" +
                       files.front() + "', or a 0-based index)");
}

std::vector<size_t> resolve_all(const Config& config, const std::string& key,
                                const std::vector<std::string>& walks,
                                const std::vector<std::string>& files) {
  std::vector<size_t> out;
  for (const std::string& w : walks) {
    const size_t i = resolve(config, key, w, files);
    if (std::find(out.begin(), out.end(), i) != out.end())
      config.fail(key, "walk '" + w + "' is listed twice");
    out.push_back(i);
  }
  return out;
}

}  // namespace

WalkSelection select_walks(const Config& config, const WalkKeys& keys,
                           const std::vector<std::string>& files) {
  WalkSelection s;
  const std::vector<size_t> excluded = resolve_all(config, "exclude", keys.exclude, files);
  s.map = resolve_all(config, "map_walks", keys.map_walks, files);
  s.test = resolve_all(config, "test_walks", keys.test_walks, files);
  const int64_t every = keys.test_every;
  if (every > 0) {
    if (!s.test.empty()) config.fail("test_every", "set either test_every or test_walks, not both");
    for (size_t i = 0; i < files.size(); i += static_cast<size_t>(every)) s.test.push_back(i);
  }
  const int64_t leave_out = keys.leave_out;
  if (leave_out >= 0) {
    if (!s.map.empty() || !s.test.empty())
      config.fail("leave_out", "set either leave_out or map_walks/test_walks/test_every, not both");
    s.test = {resolve(config, "leave_out", std::to_string(leave_out), files)};
  }
  for (size_t i : s.map)
    if (std::find(s.test.begin(), s.test.end(), i) != s.test.end())
      config.fail("map_walks", "walk '" + files[i] + "' is both mapped and tested");
  if (s.map.empty())  // default: every walk that is not tested maps
    for (size_t i = 0; i < files.size(); ++i)
      if (std::find(s.test.begin(), s.test.end(), i) == s.test.end()) s.map.push_back(i);
  auto drop_excluded = [&](std::vector<size_t>& v) {
    v.erase(std::remove_if(v.begin(), v.end(),
                           [&](size_t i) {
                             return std::find(excluded.begin(), excluded.end(), i) !=
                                    excluded.end();
                           }),
            v.end());
  };
  drop_excluded(s.map);
  drop_excluded(s.test);
  return s;
}

}  // namespace wisp::ilc
