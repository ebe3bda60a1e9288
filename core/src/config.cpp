// Configuration trees: YAML parsing with source locations, includes, --set overrides, dumps,
// and the typed read-only view (Config) that plugins receive.
#include "wisp/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "wisp/error.hpp"
#include "wisp/limits.hpp"
#include "wisp/splitmix.hpp"

namespace fs = std::filesystem;

namespace wisp {

// Scalar parsing and node descriptions shared with schema.cpp, which declares them again:
// the two files are the whole config subsystem and have no private header of their own.
namespace config_internal {

// YAML 1.1 booleans, in the three spellings YAML allows (lower, Capitalised, UPPER).
bool parse_bool(const std::string& text, bool* value) {
  static const char* const kTrue[] = {"true", "True", "TRUE", "yes", "Yes", "YES",
                                      "on",   "On",   "ON",   "y",   "Y"};
  static const char* const kFalse[] = {"false", "False", "FALSE", "no", "No", "NO",
                                       "off",   "Off",   "OFF",   "n",  "N"};
  for (const char* t : kTrue) {
    if (text == t) {
      *value = true;
      return true;
    }
  }
  for (const char* f : kFalse) {
    if (text == f) {
      *value = false;
      return true;
    }
  }
  return false;
}

// Decimal integer text with an optional sign; no fraction, no exponent.
bool parse_int(const std::string& text, int64_t* value) {
  size_t start = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  if (start == text.size()) return false;
  for (size_t i = start; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
  }
  // from_chars does not take a leading '+'.
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  auto result = std::from_chars(first, last, *value);
  return result.ec == std::errc() && result.ptr == last;
}

// YAML 1.2 core-schema floats: [-+]?(.digits|digits[.digits])([eE][-+]?digits)?, .inf, .nan.
// Parsed with from_chars, so the result does not depend on the global locale.
bool parse_double(const std::string& text, double* value) {
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  const std::string rest = text.substr(i);
  if (rest == ".inf" || rest == ".Inf" || rest == ".INF") {
    *value = negative ? -std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::infinity();
    return true;
  }
  if (i == 0 && (rest == ".nan" || rest == ".NaN" || rest == ".NAN")) {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  size_t digits = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    size_t exponent_digits = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i, ++exponent_digits;
    }
    if (exponent_digits == 0) return false;
  }
  if (i != text.size()) return false;
  const char* first = text.data() + (text[0] == '+' ? 1 : 0);
  const char* last = text.data() + text.size();
  auto result = std::from_chars(first, last, *value);
  return result.ec == std::errc() && result.ptr == last;
}

// What a node is, for the "found ..." half of a message.
std::string describe(const ConfigNode& node) {
  switch (node.kind) {
    case ConfigNode::Kind::kNull:
      return "no value (null)";
    case ConfigNode::Kind::kScalar:
      return "'" + node.scalar + "'";
    case ConfigNode::Kind::kSequence:
      return "a list of " + std::to_string(node.items.size()) + " item" +
             (node.items.size() == 1 ? "" : "s");
    case ConfigNode::Kind::kMap:
      return "a map";
  }
  return "?";
}

// "loc: " or nothing when the location is unknown, so messages never start with ": ".
std::string at(const SourceLocation& location) {
  const std::string s = location.str();
  return s.empty() ? std::string() : s + ": ";
}

}  // namespace config_internal

namespace {

using config_internal::at;
using config_internal::describe;

constexpr const char* kSetPrefix = "--set";

// ----------------------------------------------------------------------------------------------
// YAML -> ConfigNode

SourceLocation location_of(const YAML::Mark& mark, const std::string& file) {
  SourceLocation location;
  location.file = file;
  if (!mark.is_null()) {  // yaml-cpp counts from 0, we count from 1
    location.line = mark.line + 1;
    location.column = mark.column + 1;
  }
  return location;
}

// Map values are located at their key: that is where the entry is written, and a block map or
// an empty value would otherwise point at the line below (or nowhere).
ConfigNode convert(const YAML::Node& yaml, const SourceLocation& location,
                   const std::string& file) {
  ConfigNode node;
  node.location = location;
  switch (yaml.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      node.kind = ConfigNode::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      node.kind = ConfigNode::Kind::kScalar;
      node.scalar = yaml.Scalar();
      break;
    case YAML::NodeType::Sequence:
      node.kind = ConfigNode::Kind::kSequence;
      for (const YAML::Node& item : yaml) {
        node.items.push_back(convert(item, location_of(item.Mark(), file), file));
      }
      break;
    case YAML::NodeType::Map:
      node.kind = ConfigNode::Kind::kMap;
      for (auto it = yaml.begin(); it != yaml.end(); ++it) {
        const SourceLocation key_location = location_of(it->first.Mark(), file);
        if (!it->first.IsScalar()) {
          throw ConfigError(at(key_location) + "expected a plain key, found a " +
                            (it->first.IsMap() ? "map" : "list") + " used as a key");
        }
        const std::string key = it->first.Scalar();
        if (const ConfigNode* first = node.find(key)) {
          throw ConfigError(at(key_location) + "duplicate key '" + key + "' (first written at " +
                            first->location.str() + ")");
        }
        node.entries.emplace_back(key, convert(it->second, key_location, file));
      }
      break;
  }
  return node;
}

// Walks the YAML graph as convert() will expand it, before anything is built: an alias is a
// pointer into the graph, so a few hundred bytes of nested aliases expand to billions of nodes.
void check_size(const YAML::Node& yaml, const std::string& file, size_t depth, size_t& nodes) {
  if (++nodes > kMaxConfigNodes) {
    throw ConfigError(at(location_of(yaml.Mark(), file)) + "expected at most " +
                      std::to_string(kMaxConfigNodes) +
                      " values once YAML aliases (*name) are expanded, found more (the limit on "
                      "alias expansion; an alias bomb?)");
  }
  if (depth > kMaxConfigDepth) {
    throw ConfigError(at(location_of(yaml.Mark(), file)) + "expected lists and maps nested at most " +
                      std::to_string(kMaxConfigDepth) + " levels deep, found deeper nesting (the "
                      "limit on config depth)");
  }
  if (yaml.IsSequence()) {
    for (const YAML::Node& item : yaml) check_size(item, file, depth + 1, nodes);
  } else if (yaml.IsMap()) {
    for (auto it = yaml.begin(); it != yaml.end(); ++it) {
      check_size(it->first, file, depth + 1, nodes);
      check_size(it->second, file, depth + 1, nodes);
    }
  }
}

YAML::Node load_yaml(const std::string& text, const std::string& file) {
  YAML::Node yaml;
  try {
    yaml = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(at(location_of(e.mark, file)) + "YAML syntax error: " + e.msg);
  }
  size_t nodes = 0;
  check_size(yaml, file, 0, nodes);
  return yaml;
}

ConfigNode parse_yaml(const std::string& text, const std::string& file) {
  const YAML::Node yaml = load_yaml(text, file);
  SourceLocation root_location = location_of(yaml.Mark(), file);
  if (root_location.line == 0) root_location = SourceLocation{file, 1, 1};
  return convert(yaml, root_location, file);
}

// ----------------------------------------------------------------------------------------------
// Includes

// Maps merge key by key; anything else in `over` replaces what `base` had.
void deep_merge(ConfigNode& base, const ConfigNode& over) {
  if (!base.is_map() || !over.is_map()) {
    base = over;
    return;
  }
  for (const auto& [key, value] : over.entries) {
    ConfigNode* existing = base.find(key);
    if (existing != nullptr && existing->is_map() && value.is_map()) {
      deep_merge(*existing, value);
    } else {
      base.set(key, value);
    }
  }
  // The including file is the one the user edits: report its position for the merged map.
  base.location = over.location;
}

// The files currently being loaded, outermost first, to detect include cycles.
struct IncludeChain {
  std::vector<std::string> keys;   // weakly canonical paths, for comparison
  std::vector<std::string> names;  // paths as written, for messages
};

std::string chain_text(const IncludeChain& chain, const std::string& last) {
  std::string text;
  for (const std::string& name : chain.names) text += name + " -> ";
  return text + last;
}

std::string identity_of(const fs::path& path) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? fs::absolute(path).lexically_normal().string() : canonical.string();
}

// "cannot open config file 'x': No such file or directory", "config file '/dev/zero': expected
// a regular file, found a character device".
std::string file_problem(const std::string& path, const std::string& problem) {
  const std::string kOpen = "cannot open";
  if (problem.rfind(kOpen, 0) == 0)
    return "cannot open config file '" + path + "'" + problem.substr(kOpen.size());
  return "config file '" + path + "': " + problem;
}

ConfigNode load_with_includes(const std::string& text, const std::string& name,
                              const fs::path& base_dir, IncludeChain& chain);

ConfigNode load_included(const ConfigNode& entry, const fs::path& base_dir, IncludeChain& chain) {
  if (!entry.is_scalar() || entry.scalar.empty()) {
    throw ConfigError(at(entry.location) + "include: expected a path, found " + describe(entry));
  }
  fs::path path(entry.scalar);
  if (path.is_relative()) path = base_dir / path;
  const std::string name = path.lexically_normal().string();
  const std::string key = identity_of(path);
  if (std::find(chain.keys.begin(), chain.keys.end(), key) != chain.keys.end()) {
    throw ConfigError(at(entry.location) + "include cycle: " + chain_text(chain, name));
  }
  if (chain.names.size() >= kMaxIncludeDepth) {
    throw ConfigError(at(entry.location) + "include: expected config files nested at most " +
                      std::to_string(kMaxIncludeDepth) + " includes deep, found a deeper chain " +
                      "(the limit on include depth): " + chain_text(chain, name));
  }
  std::string text;
  const std::string problem = read_input_file(name, &text);
  if (!problem.empty()) {
    throw ConfigError(at(entry.location) + "include: " + file_problem(name, problem));
  }
  chain.keys.push_back(key);
  chain.names.push_back(name);
  ConfigNode included = load_with_includes(text, name, path.parent_path(), chain);
  chain.keys.pop_back();
  chain.names.pop_back();
  if (!included.is_map() && !included.is_null()) {
    throw ConfigError(at(entry.location) + "include: expected '" + name +
                      "' to hold a map of settings, found " + describe(included));
  }
  return included;
}

ConfigNode load_with_includes(const std::string& text, const std::string& name,
                              const fs::path& base_dir, IncludeChain& chain) {
  ConfigNode root = parse_yaml(text, name);
  const ConfigNode* include = root.find("include");
  if (include == nullptr) return root;

  std::vector<ConfigNode> entries;
  if (include->is_sequence()) {
    entries = include->items;
  } else if (include->is_scalar()) {
    entries.push_back(*include);
  } else {
    throw ConfigError(at(include->location) +
                      "include: expected a path or a list of paths, found " + describe(*include));
  }
  ConfigNode merged;
  merged.kind = ConfigNode::Kind::kMap;
  for (const ConfigNode& entry : entries) {
    ConfigNode included = load_included(entry, base_dir, chain);
    if (included.is_map()) deep_merge(merged, included);
  }
  root.erase("include");
  deep_merge(merged, root);
  return merged;
}

// ----------------------------------------------------------------------------------------------
// Emitting

void emit(YAML::Emitter& out, const ConfigNode& node) {
  switch (node.kind) {
    case ConfigNode::Kind::kNull:
      out << YAML::Null;
      break;
    case ConfigNode::Kind::kScalar:
      out << node.scalar;  // the emitter quotes whatever would not read back as the same text
      break;
    case ConfigNode::Kind::kSequence:
      out << YAML::BeginSeq;
      for (const ConfigNode& item : node.items) emit(out, item);
      out << YAML::EndSeq;
      break;
    case ConfigNode::Kind::kMap:
      out << YAML::BeginMap;
      for (const auto& [key, value] : node.entries) {
        out << YAML::Key << key << YAML::Value;
        emit(out, value);
      }
      out << YAML::EndMap;
      break;
  }
}

// ----------------------------------------------------------------------------------------------
// Dotted keys

std::vector<std::string> split_dotted(const std::string& key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// A sequence index: plain decimal digits only, so "-1" or "+2" are never indices.
bool parse_index(const std::string& text, size_t* index) {
  if (text.empty() || text.size() > 18) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  *index = static_cast<size_t>(std::stoull(text));
  return true;
}

std::string join_prefix(const std::vector<std::string>& parts, size_t count) {
  std::string text;
  for (size_t i = 0; i < count; ++i) text += (i ? "." : "") + parts[i];
  return text;
}

void relocate(ConfigNode& node, const SourceLocation& location) {
  node.location = location;
  for (ConfigNode& item : node.items) relocate(item, location);
  for (auto& entry : node.entries) relocate(entry.second, location);
}

std::string trim(const std::string& text) {
  const char* kSpace = " \t\r\n";
  size_t first = text.find_first_not_of(kSpace);
  if (first == std::string::npos) return "";
  size_t last = text.find_last_not_of(kSpace);
  return text.substr(first, last - first + 1);
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// SourceLocation, ConfigNode

std::string SourceLocation::str() const {
  if (line <= 0) return file;
  std::string text = file + ":" + std::to_string(line);
  if (column > 0) text += ":" + std::to_string(column);
  return text;
}

const ConfigNode* ConfigNode::find(const std::string& key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& entry : entries) {
    if (entry.first == key) return &entry.second;
  }
  return nullptr;
}

ConfigNode* ConfigNode::find(const std::string& key) {
  return const_cast<ConfigNode*>(static_cast<const ConfigNode*>(this)->find(key));
}

ConfigNode& ConfigNode::set(const std::string& key, ConfigNode value) {
  if (kind == Kind::kNull) {
    kind = Kind::kMap;
  } else if (kind != Kind::kMap) {
    throw std::logic_error("ConfigNode::set('" + key + "') on a node that is not a map");
  }
  if (ConfigNode* existing = find(key)) {
    *existing = std::move(value);
    return *existing;
  }
  entries.emplace_back(key, std::move(value));
  return entries.back().second;
}

ConfigNode& ConfigNode::find_or_add_map(const std::string& key, const SourceLocation& location) {
  if (ConfigNode* existing = find(key)) return *existing;
  ConfigNode map;
  map.kind = Kind::kMap;
  map.location = location;
  return set(key, std::move(map));
}

bool ConfigNode::erase(const std::string& key) {
  if (kind != Kind::kMap) return false;
  auto it = std::find_if(entries.begin(), entries.end(),
                         [&](const auto& entry) { return entry.first == key; });
  if (it == entries.end()) return false;
  entries.erase(it);
  return true;
}

// ------------------------------------------------------------------------------------------------
// Loading, overrides, dumps

ConfigNode load_config_file(const std::string& path) {
  std::string text;
  const std::string problem = read_input_file(path, &text);
  if (!problem.empty()) throw ConfigError(file_problem(path, problem));
  IncludeChain chain{{identity_of(path)}, {path}};
  return load_with_includes(text, path, fs::path(path).parent_path(), chain);
}

ConfigNode parse_config_string(const std::string& text, const std::string& name) {
  IncludeChain chain{{name}, {name}};
  return load_with_includes(text, name, fs::path(), chain);
}

void apply_override(ConfigNode& root, const std::string& assignment) {
  const std::string where = std::string(kSetPrefix) + " " + assignment;
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw ConfigError(where + ": expected key=value (e.g. run.seed=7), found no '='");
  }
  const std::string key = trim(assignment.substr(0, equals));
  if (key.empty()) throw ConfigError(where + ": expected key=value, found an empty key");
  const std::vector<std::string> parts = split_dotted(key);
  for (const std::string& part : parts) {
    if (part.empty()) {
      throw ConfigError(where + ": expected a dotted key like a.b.c, found an empty component in '" +
                        key + "'");
    }
  }

  const SourceLocation location{where, 0, 0};
  YAML::Node yaml;
  try {
    yaml = YAML::Load(assignment.substr(equals + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError(where + ": YAML syntax error in the value: " + e.msg);
  }
  size_t nodes = 0;
  check_size(yaml, where, 0, nodes);
  ConfigNode value = convert(yaml, location, where);
  relocate(value, location);

  ConfigNode* node = &root;
  for (size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    const std::string& part = parts[i];
    size_t index = 0;
    if (node->is_sequence() && parse_index(part, &index)) {
      if (index >= node->items.size()) {
        throw ConfigError(where + ": '" + join_prefix(parts, i) + "' has " +
                          std::to_string(node->items.size()) + " items, so index " + part +
                          " in '" + key + "' is out of range");
      }
      ConfigNode& item = node->items[index];
      if (last) {
        item = std::move(value);
        return;
      }
      node = &item;
      continue;
    }
    if (!node->is_map() && !node->is_null()) {
      throw ConfigError(where + ": expected '" + (i ? join_prefix(parts, i) : "the root") +
                        "' to be a map to hold '" + part + "', found " + describe(*node));
    }
    if (last) {
      node->set(part, std::move(value));
      return;
    }
    node = &node->find_or_add_map(part, location);
  }
}

std::string to_yaml(const ConfigNode& node) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, node);
  std::string text = out.c_str();
  if (text.empty() || text.back() != '\n') text += '\n';
  return text;
}

// ------------------------------------------------------------------------------------------------
// Config

Config::Config(std::shared_ptr<const ConfigNode> root, const ConfigNode* node, std::string path,
               uint64_t seed, std::shared_ptr<const Logger> logger)
    : root_(std::move(root)), node_(node), path_(std::move(path)), seed_(seed),
      logger_(std::move(logger)) {}

const Logger& Config::log() const {
  static const Logger fallback;
  return logger_ ? *logger_ : fallback;
}

namespace {

std::string key_path(const std::string& section, const std::string& key) {
  if (section.empty()) return key;
  if (key.empty()) return section;
  return section + "." + key;
}

}  // namespace

const ConfigNode* Config::lookup(const std::string& key) const {
  if (key.empty()) return node_;
  const ConfigNode* node = node_;
  for (const std::string& part : split_dotted(key)) {
    if (node == nullptr) return nullptr;
    size_t index = 0;
    if (node->is_sequence() && parse_index(part, &index)) {
      node = index < node->items.size() ? &node->items[index] : nullptr;
    } else {
      node = node->find(part);
    }
  }
  return node;
}

const ConfigNode& Config::require_node(const std::string& key) const {
  const ConfigNode* node = lookup(key);
  if (node == nullptr) {
    throw ConfigError(at(where()) + key_path(path_, key) + ": missing key");
  }
  return *node;
}

// A key written with no value (null) counts as absent: there is nothing a getter could return.
bool Config::has(const std::string& key) const {
  const ConfigNode* node = lookup(key);
  return node != nullptr && !node->is_null();
}

bool Config::get_bool(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  bool value = false;
  if (!node.is_scalar() || !config_internal::parse_bool(node.scalar, &value)) {
    fail(key, "expected a boolean (true/false), found " + describe(node));
  }
  return value;
}

int64_t Config::get_int(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  int64_t value = 0;
  if (!node.is_scalar() || !config_internal::parse_int(node.scalar, &value)) {
    fail(key, "expected an integer, found " + describe(node));
  }
  return value;
}

double Config::get_double(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  double value = 0.0;
  if (!node.is_scalar() || !config_internal::parse_double(node.scalar, &value)) {
    fail(key, "expected a number, found " + describe(node));
  }
  return value;
}

std::string Config::get_string(const std::string& key) const {
  size_t expanded = 0;
  return string_at(key, 0, &expanded);
}

std::string Config::get_path(const std::string& key) const {
  size_t expanded = 0;
  return path_at(key, 0, &expanded);
}

std::string Config::string_at(const std::string& key, int depth, size_t* expanded) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_scalar()) fail(key, "expected a string, found " + describe(node));
  return expand_references(key, node.scalar, false, depth, expanded);
}

std::string Config::path_at(const std::string& key, int depth, size_t* expanded) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_scalar()) fail(key, "expected a string, found " + describe(node));
  const std::string text = expand_references(key, node.scalar, true, depth, expanded);
  if (text.empty()) return text;  // an unset path stays unset
  fs::path path(text);
  if (path.is_relative()) {
    // Values from --set, defaults ("<default>") and unnamed text resolve against the current
    // directory; values from a file against that file's folder.
    const std::string& file = node.location.file;
    const bool from_file = !file.empty() && file.rfind(kSetPrefix, 0) != 0 && file[0] != '<';
    if (from_file) path = fs::path(file).parent_path() / path;
  }
  return fs::absolute(path).lexically_normal().string();
}

// `${a.b}` is replaced by key a.b of the whole config (as a path when `as_paths`: absolute,
// resolved where a.b was written); references may nest a few deep, never in a cycle.
std::string Config::expand_references(const std::string& key, const std::string& text,
                                      bool as_paths, int depth, size_t* expanded) const {
  constexpr int kMaxDepth = 8;
  // References to empty values grow nothing, so the length limit alone would not stop
  // 1,000 of them a line, 8 lines deep.
  constexpr size_t kMaxExpansions = 10000;
  if (text.find('$') == std::string::npos) return text;
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 3, "$${") == 0) {
      out += "${";
      i += 2;
      continue;
    }
    if (text.compare(i, 2, "${") != 0) {
      out += text[i];
      continue;
    }
    const size_t close = text.find('}', i + 2);
    if (close == std::string::npos)
      fail(key, "unterminated reference in '" + text + "': expected ${key} (a literal: $${)");
    const std::string ref = text.substr(i + 2, close - i - 2);
    if (ref.empty()) fail(key, "empty reference ${} in '" + text + "'");
    if (depth >= kMaxDepth)
      fail(key, "${" + ref + "}: references nest deeper than " + std::to_string(kMaxDepth) +
                    " (a key that refers to itself?)");
    if (++*expanded > kMaxExpansions)
      fail(key, "expands more than " + std::to_string(kMaxExpansions) + " ${...} references");
    const Config top(root_, root_.get(), "", seed_);
    const ConfigNode* target = top.lookup(ref);
    if (target == nullptr || target->is_null())
      fail(key, "${" + ref + "}: no such key (a reference names a key from the top of the "
                "config, e.g. ${sources.0.path})");
    if (!target->is_scalar())
      fail(key, "${" + ref + "}: expected a string or number there, found " + describe(*target));
    out += as_paths ? top.path_at(ref, depth + 1, expanded) : top.string_at(ref, depth + 1, expanded);
    if (out.size() > kMaxExpandedValueBytes)
      fail(key, "its references expand to more than " + std::to_string(kMaxExpandedValueBytes) +
                    " bytes");
    i = close;
  }
  return out;
}

std::vector<double> Config::get_doubles(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_sequence()) fail(key, "expected a list of numbers, found " + describe(node));
  std::vector<double> values;
  for (size_t i = 0; i < node.items.size(); ++i) {
    const ConfigNode& item = node.items[i];
    double value = 0.0;
    if (!item.is_scalar() || !config_internal::parse_double(item.scalar, &value)) {
      throw ConfigError(at(item.location) + key_path(path_, key) + "[" + std::to_string(i) +
                        "]: expected a number, found " + describe(item));
    }
    values.push_back(value);
  }
  return values;
}

std::vector<int64_t> Config::get_ints(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_sequence()) fail(key, "expected a list of integers, found " + describe(node));
  std::vector<int64_t> values;
  for (size_t i = 0; i < node.items.size(); ++i) {
    const ConfigNode& item = node.items[i];
    int64_t value = 0;
    if (!item.is_scalar() || !config_internal::parse_int(item.scalar, &value)) {
      throw ConfigError(at(item.location) + key_path(path_, key) + "[" + std::to_string(i) +
                        "]: expected an integer, found " + describe(item));
    }
    values.push_back(value);
  }
  return values;
}

std::vector<std::string> Config::get_strings(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_sequence()) fail(key, "expected a list of strings, found " + describe(node));
  std::vector<std::string> values;
  for (size_t i = 0; i < node.items.size(); ++i) {
    const ConfigNode& item = node.items[i];
    if (!item.is_scalar()) {
      throw ConfigError(at(item.location) + key_path(path_, key) + "[" + std::to_string(i) +
                        "]: expected a string, found " + describe(item));
    }
    values.push_back(item.scalar);
  }
  return values;
}

Config Config::child(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_map() && !node.is_null()) fail(key, "expected a map, found " + describe(node));
  return Config(root_, &node, key_path(path_, key), seed_, logger_);
}

std::vector<Config> Config::items(const std::string& key) const {
  const ConfigNode& node = require_node(key);
  if (!node.is_sequence() && !node.is_null()) fail(key, "expected a list, found " + describe(node));
  std::vector<Config> result;
  const std::string base = key_path(path_, key);
  for (size_t i = 0; i < node.items.size(); ++i) {
    result.emplace_back(root_, &node.items[i], base + "[" + std::to_string(i) + "]", seed_, logger_);
  }
  return result;
}

SourceLocation Config::where(const std::string& key) const {
  const ConfigNode* node = lookup(key);
  if (node == nullptr) node = node_;
  return node != nullptr ? node->location : SourceLocation{};
}

void Config::fail(const std::string& key, const std::string& message) const {
  const std::string name = key_path(path_, key);
  throw ConfigError(at(where(key)) + (name.empty() ? "" : name + ": ") + message);
}

// ------------------------------------------------------------------------------------------------
// Seeds, suggestions, names

namespace {

uint64_t fnv1a64(const std::string& text) {
  uint64_t hash = 0xCBF29CE484222325ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001B3ull;
  }
  return hash;
}

}  // namespace

uint64_t derive_seed(uint64_t run_seed, const std::string& instance) {
  // Mixing run_seed first keeps nearby run seeds (0, 1, 2) far apart before the name joins.
  return splitmix64(fnv1a64(instance) ^ splitmix64(run_seed));
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  std::string best;
  size_t best_distance = limit + 1;
  for (const std::string& candidate : candidates) {
    const size_t distance = edit_distance(word, candidate);
    if (distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> previous(b.size() + 1), current(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

const char* to_string(ValueType type) {
  switch (type) {
    case ValueType::kBool: return "bool";
    case ValueType::kInt: return "int";
    case ValueType::kDouble: return "double";
    case ValueType::kString: return "string";
    case ValueType::kPath: return "path";
    case ValueType::kEnum: return "enum";
    case ValueType::kDoubleList: return "double list";
    case ValueType::kIntList: return "int list";
    case ValueType::kStringList: return "string list";
    case ValueType::kMap: return "map";
    case ValueType::kList: return "list";
    case ValueType::kAny: return "any";
  }
  return "?";
}

}  // namespace wisp
