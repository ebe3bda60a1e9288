#pragma once
// Configuration: a YAML tree that remembers where every value came from (file:line:column, or
// the --set on the command line), per-plugin schemas that validate it before any work starts,
// and a typed, read-only view that plugins receive.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wisp/log.hpp"

namespace wisp {

/// Where a configuration value was written. Lines and columns are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;  ///< path of the YAML file, or "--set" for a command-line override
  int line = 0;
  int column = 0;
  /// "file:line:column", or just "file" when the position is unknown.
  std::string str() const;
};

/// One node of a configuration tree. Maps keep their keys in file order so dumps are stable.
struct ConfigNode {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  Kind kind = Kind::kNull;
  std::string scalar;                                     ///< kScalar: the text as written
  std::vector<ConfigNode> items;                          ///< kSequence
  std::vector<std::pair<std::string, ConfigNode>> entries;  ///< kMap, in order
  SourceLocation location;                                ///< where this value starts

  bool is_map() const { return kind == Kind::kMap; }
  bool is_sequence() const { return kind == Kind::kSequence; }
  bool is_scalar() const { return kind == Kind::kScalar; }
  bool is_null() const { return kind == Kind::kNull; }
  /// The child under `key` of a map (not dotted), or nullptr.
  const ConfigNode* find(const std::string& key) const;
  ConfigNode* find(const std::string& key);
  /// Sets (or replaces, keeping its position) the child under `key`; makes this a map if null.
  ConfigNode& set(const std::string& key, ConfigNode value);
  /// The child under `key`, first added as an empty map starting at `location` when absent.
  ConfigNode& find_or_add_map(const std::string& key, const SourceLocation& location);
  /// Removes the child under `key`; returns whether it was there.
  bool erase(const std::string& key);
};

/// Parses a YAML file. `include:` (a path or a list of paths, relative to the including file)
/// loads other files first; keys of the including file override theirs (maps merge deeply,
/// anything else is replaced). Include cycles and syntax errors are ConfigErrors that name
/// file:line:column.
ConfigNode load_config_file(const std::string& path);

/// Parses YAML text; `name` stands for the file in locations. Includes resolve against the
/// current directory.
ConfigNode parse_config_string(const std::string& text, const std::string& name);

/// Applies one command-line override "a.b.c=value". Dotted keys walk maps, numbers index
/// sequences ("sources.0.rate_hz=10"); missing maps are created; the value is parsed as YAML
/// (so "[1, 2]" is a list). Throws ConfigError on a malformed assignment.
void apply_override(ConfigNode& root, const std::string& assignment);

/// Serialises a tree as YAML, deterministically (same tree, same bytes).
std::string to_yaml(const ConfigNode& node);

/// The type of a configuration value, as a schema declares it.
enum class ValueType {
  kBool,
  kInt,
  kDouble,
  kString,
  kPath,        ///< a string; relative paths resolve against the declaring file's folder
  kEnum,        ///< a string that must be one of KeySpec::choices
  kDoubleList,  ///< a sequence of numbers
  kIntList,
  kStringList,
  kMap,         ///< any map; the plugin checks its contents itself
  kList,        ///< any sequence; the plugin checks its contents itself
  kAny,
};
const char* to_string(ValueType type);

/// One key a plugin accepts, with everything `wisp config explain` prints about it.
struct KeySpec {
  std::string key;            ///< dotted path within the plugin's section, e.g. "noise.sigma_m"
  ValueType type = ValueType::kString;
  std::string default_value;  ///< YAML text of the default; ignored when required
  bool has_default = false;
  bool required = false;
  std::string unit;           ///< e.g. "m", "dBm", "Hz"; empty when unitless
  double min = -std::numeric_limits<double>::infinity();  ///< numbers and list elements
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  ///< kEnum only
  std::string doc;

  /// Inclusive bounds for a number (or for each element of a number list).
  KeySpec& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  KeySpec& one_of(std::vector<std::string> values) {
    type = ValueType::kEnum;
    choices = std::move(values);
    return *this;
  }
};

/// The keys of one plugin (or of a section of the run config).
class Schema {
 public:
  /// An optional key with a default (YAML text, e.g. "0.5", "[1, 2]", "huber").
  KeySpec& add(const std::string& key, ValueType type, const std::string& default_value,
               const std::string& unit, const std::string& doc);
  /// An optional key without a default: absent unless the user sets it.
  KeySpec& optional(const std::string& key, ValueType type, const std::string& unit,
                    const std::string& doc);
  /// A key the user must set.
  KeySpec& require(const std::string& key, ValueType type, const std::string& unit,
                   const std::string& doc);

  const std::vector<KeySpec>& keys() const { return keys_; }
  const KeySpec* find(const std::string& key) const;

  /// Checks `section` (a map, or null for an empty section) against the schema and fills in
  /// defaults. Keys in `reserved` belong to the runtime and are skipped. `path` names the
  /// section in messages ("sources[0] (sim_range)"). Collects every problem (unknown key with
  /// a "did you mean" suggestion, wrong type, out of range, not one of the choices, missing
  /// required key), each with file:line:column, and throws one ConfigError listing them all.
  void validate(ConfigNode& section, const std::string& path,
                const std::vector<std::string>& reserved = {}) const;

  /// Human-readable table of every key: type, unit, default, range or choices, doc.
  std::string explain(const std::string& title) const;

 private:
  std::vector<KeySpec> keys_;
};

/// A read-only view of one validated section of the configuration, handed to a plugin's
/// create(). Getters take dotted keys relative to the section; after validation every key with
/// a default is present. A getter on an absent key or of the wrong type throws ConfigError.
class Config {
 public:
  Config() = default;
  /// `root` keeps the tree alive; `node` is the section within it; `path` its key path.
  Config(std::shared_ptr<const ConfigNode> root, const ConfigNode* node, std::string path,
         uint64_t seed, std::shared_ptr<const Logger> logger = nullptr);

  bool has(const std::string& key) const;
  bool get_bool(const std::string& key) const;
  int64_t get_int(const std::string& key) const;
  double get_double(const std::string& key) const;
  /// A string. `${other.key}` in it stands for the string value of that key, named from the
  /// top of the config (`${sources.0.path}`); `$${` is a literal `${`.
  std::string get_string(const std::string& key) const;
  /// A path made absolute: relative to the folder of the file that declared it (a --set value
  /// is relative to the current directory). A `${other.key}` in it stands for that key's
  /// value as a path (absolute, resolved where that key was written), so
  /// `${sources.0.path}/../geojson_map.json` follows a `--set sources.0.path=...`.
  std::string get_path(const std::string& key) const;
  std::vector<double> get_doubles(const std::string& key) const;
  std::vector<int64_t> get_ints(const std::string& key) const;
  std::vector<std::string> get_strings(const std::string& key) const;
  /// The map under `key` as a section of its own.
  Config child(const std::string& key) const;
  /// The elements of the sequence under `key`, each as a section.
  std::vector<Config> items(const std::string& key) const;

  /// Where `key` was written (or this section, when key is empty).
  SourceLocation where(const std::string& key = "") const;
  /// Key path of this section, e.g. "sources[0]".
  const std::string& path() const { return path_; }
  /// Seed of this plugin instance: derived from run.seed and the instance name, so adding a
  /// plugin does not change the random draws of another.
  uint64_t seed() const { return seed_; }
  /// The plugin instance's logger (the run's sink and `run.log_level`, the instance's name as
  /// its source); outside a run, warnings to standard error.
  const Logger& log() const;
  bool has_logger() const { return logger_ != nullptr; }
  /// This section with another logger.
  Config with_logger(std::shared_ptr<const Logger> logger) const {
    return Config(root_, node_, path_, seed_, std::move(logger));
  }
  const ConfigNode* node() const { return node_; }

  /// Throws ConfigError "<file:line:col>: <path>.<key>: <message>".
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  const ConfigNode* lookup(const std::string& key) const;
  const ConfigNode& require_node(const std::string& key) const;
  // get_string / get_path with the depth of `${...}` references that led here and the count
  // of references the top-level read has expanded so far.
  std::string string_at(const std::string& key, int depth, size_t* expanded) const;
  std::string path_at(const std::string& key, int depth, size_t* expanded) const;
  std::string expand_references(const std::string& key, const std::string& text, bool as_paths,
                                int depth, size_t* expanded) const;

  std::shared_ptr<const ConfigNode> root_;
  const ConfigNode* node_ = nullptr;
  std::string path_;
  uint64_t seed_ = 0;
  std::shared_ptr<const Logger> logger_;
};

/// The seed of an instance: a hash of the run seed and the instance name (splitmix64 of FNV-1a).
uint64_t derive_seed(uint64_t run_seed, const std::string& instance);

/// Levenshtein distance, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b);
/// The closest of `candidates` to `word`, or "" when none is close enough to be a typo (an
/// edit distance of at most max(2, |word| / 3)): the "did you mean" of every message.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace wisp
