// Schemas: what keys a plugin accepts, checked against the user's YAML before any work starts,
// with every problem reported at once and defaults filled in afterwards.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "wisp/config.hpp"
#include "wisp/error.hpp"

namespace wisp {

// Defined in config.cpp; config.cpp and this file share them so a getter and the schema agree
// on what a number or a boolean is.
namespace config_internal {
bool parse_bool(const std::string& text, bool* value);
bool parse_int(const std::string& text, int64_t* value);
bool parse_double(const std::string& text, double* value);
std::string describe(const ConfigNode& node);
std::string at(const SourceLocation& location);
}  // namespace config_internal

namespace {

using config_internal::at;
using config_internal::describe;

const SourceLocation kDefaultLocation{"<default>", 0, 0};

struct Problem {
  SourceLocation location;
  std::string message;
};

std::string join_key(const std::string& prefix, const std::string& key) {
  if (prefix.empty()) return key;
  if (key.empty()) return prefix;
  return prefix + "." + key;
}

std::string format_number(double value) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

bool has_finite_bound(const KeySpec& spec) {
  return std::isfinite(spec.min) || std::isfinite(spec.max);
}

std::string range_text(const KeySpec& spec) {
  return "[" + format_number(spec.min) + ", " + format_number(spec.max) + "]";
}

std::string quoted_list(const std::vector<std::string>& values) {
  std::string text;
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", '" : "'") + values[i] + "'";
  return text;
}

std::string plain_list(const std::vector<std::string>& values) {
  std::string text;
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + values[i];
  return text;
}

// "(double, m)": the declared type, and the unit when there is one.
std::string type_note(const char* type, const std::string& unit) {
  return std::string(" (") + type + (unit.empty() ? "" : ", " + unit) + ")";
}

// What a value of `spec` looks like, for the "expected ..." half of a message.
std::string expected_text(const KeySpec& spec) {
  switch (spec.type) {
    case ValueType::kBool: return "a boolean (true/false)";
    case ValueType::kInt: return "an integer" + type_note("int", spec.unit);
    case ValueType::kDouble: return "a number" + type_note("double", spec.unit);
    case ValueType::kString: return "a string";
    case ValueType::kPath: return "a path (string)";
    case ValueType::kEnum: return "one of " + quoted_list(spec.choices);
    case ValueType::kDoubleList: return "a list of numbers" + type_note("double", spec.unit);
    case ValueType::kIntList: return "a list of integers" + type_note("int", spec.unit);
    case ValueType::kStringList: return "a list of strings";
    case ValueType::kMap: return "a map";
    case ValueType::kList: return "a list";
    case ValueType::kAny: return "any value";
  }
  return "?";
}

// The nested node under dotted `key`, walking maps only; nullptr when absent.
const ConfigNode* find_nested(const ConfigNode& section, const std::string& key,
                              const ConfigNode** deepest_map) {
  const ConfigNode* node = &section;
  *deepest_map = &section;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    node = node->find(key.substr(start, dot - start));
    if (node == nullptr || dot == std::string::npos) return node;
    if (node->is_map()) *deepest_map = node;
    start = dot + 1;
  }
}

void relocate(ConfigNode& node, const SourceLocation& location) {
  node.location = location;
  for (ConfigNode& item : node.items) relocate(item, location);
  for (auto& entry : node.entries) relocate(entry.second, location);
}

// One run of Schema::validate: walks the section and collects problems.
class Validator {
 public:
  Validator(const std::vector<KeySpec>& keys, const std::string& path,
            const std::vector<std::string>& reserved)
      : keys_(keys), path_(path), reserved_(reserved) {}

  std::vector<Problem>& problems() { return problems_; }

  void check_map(const ConfigNode& map, const std::string& prefix) {
    for (const auto& [key, value] : map.entries) {
      const std::string full = join_key(prefix, key);
      if (prefix.empty() && is_reserved(key)) continue;
      if (key.find('.') != std::string::npos && (find(full) || has_children(full))) {
        add(value.location, full,
            "dotted keys are not expanded inside a file; write nested maps instead (" +
                nested_example(full) + ")");
      } else if (const KeySpec* spec = find(full)) {
        check_value(*spec, value, display(full));
      } else if (has_children(full)) {
        if (value.is_map()) {
          check_map(value, full);
        } else if (!value.is_null()) {
          add(value.location, full,
              "expected a map (with keys " + plain_list(child_names(full)) + "), found " +
                  describe(value));
        }
      } else {
        add(value.location, full, unknown_key_message(key, prefix));
      }
    }
  }

  void check_required(const ConfigNode& section) {
    for (const KeySpec& spec : keys_) {
      if (!spec.required) continue;
      const ConfigNode* deepest = nullptr;
      if (find_nested(section, spec.key, &deepest) != nullptr) continue;
      std::string note = expected_text(spec);
      if (!spec.doc.empty()) note += ": " + spec.doc;
      add(deepest->location, spec.key, "missing required key, expected " + note);
    }
  }

  // Checks one value against its spec; `name` is the full key path for messages.
  void check_value(const KeySpec& spec, const ConfigNode& node, const std::string& name) {
    switch (spec.type) {
      case ValueType::kBool: {
        bool value = false;
        if (!node.is_scalar() || !config_internal::parse_bool(node.scalar, &value)) {
          mismatch(spec, node, name);
        }
        break;
      }
      case ValueType::kInt:
      case ValueType::kDouble:
        check_number(spec, node, name, expected_text(spec));
        break;
      case ValueType::kString:
      case ValueType::kPath:
        if (!node.is_scalar()) mismatch(spec, node, name);
        break;
      case ValueType::kEnum:
        check_choice(spec, node, name);
        break;
      case ValueType::kDoubleList:
      case ValueType::kIntList: {
        if (!node.is_sequence()) {
          mismatch(spec, node, name);
          break;
        }
        const bool integer = spec.type == ValueType::kIntList;
        const std::string element =
            integer ? "an integer" + type_note("int", spec.unit)
                    : "a number" + type_note("double", spec.unit);
        for (size_t i = 0; i < node.items.size(); ++i) {
          check_number(spec, node.items[i], name + "[" + std::to_string(i) + "]", element,
                       integer);
        }
        break;
      }
      case ValueType::kStringList:
        if (!node.is_sequence()) {
          mismatch(spec, node, name);
          break;
        }
        for (size_t i = 0; i < node.items.size(); ++i) {
          const ConfigNode& item = node.items[i];
          if (!item.is_scalar()) {
            push(item.location, name + "[" + std::to_string(i) + "]",
                 "expected a string, found " + describe(item));
          }
        }
        break;
      case ValueType::kMap:
        if (!node.is_map() && !node.is_null()) mismatch(spec, node, name);
        break;
      case ValueType::kList:
        if (!node.is_sequence()) mismatch(spec, node, name);
        break;
      case ValueType::kAny:
        break;
    }
  }

 private:
  // A number of spec's type (or of a list's element type), then within [min, max].
  void check_number(const KeySpec& spec, const ConfigNode& node, const std::string& name,
                    const std::string& expected) {
    check_number(spec, node, name, expected,
                 spec.type == ValueType::kInt || spec.type == ValueType::kIntList);
  }

  void check_number(const KeySpec& spec, const ConfigNode& node, const std::string& name,
                    const std::string& expected, bool integer) {
    double value = 0.0;
    bool ok = node.is_scalar();
    if (ok && integer) {
      int64_t i = 0;
      ok = config_internal::parse_int(node.scalar, &i);
      value = static_cast<double>(i);
    } else if (ok) {
      ok = config_internal::parse_double(node.scalar, &value);
    }
    if (!ok) {
      push(node.location, name, "expected " + expected + ", found " + describe(node));
      return;
    }
    // NaN is outside every declared range, but is fine where no range was declared.
    const bool in_range = std::isnan(value) ? !has_finite_bound(spec)
                                            : value >= spec.min && value <= spec.max;
    if (!in_range) {
      push(node.location, name,
           "expected a value in " + range_text(spec) + (spec.unit.empty() ? "" : " " + spec.unit) +
               ", found " + node.scalar);
    }
  }

  void check_choice(const KeySpec& spec, const ConfigNode& node, const std::string& name) {
    if (node.is_scalar() &&
        std::find(spec.choices.begin(), spec.choices.end(), node.scalar) != spec.choices.end()) {
      return;
    }
    std::string message = "expected " + expected_text(spec) + ", found " + describe(node);
    if (node.is_scalar()) {
      const std::string best = closest(node.scalar, spec.choices);
      if (!best.empty()) message += "; did you mean '" + best + "'?";
    }
    push(node.location, name, message);
  }

  void mismatch(const KeySpec& spec, const ConfigNode& node, const std::string& name) {
    push(node.location, name, "expected " + expected_text(spec) + ", found " + describe(node));
  }

  std::string unknown_key_message(const std::string& key, const std::string& prefix) const {
    std::vector<std::string> candidates = child_names(prefix);
    if (prefix.empty()) candidates.insert(candidates.end(), reserved_.begin(), reserved_.end());
    std::string best = closest(key, candidates);
    if (best.empty()) {
      // A key written at the wrong depth: "sigma_m" where the schema has "noise.sigma_m".
      const std::string lead = prefix.empty() ? "" : prefix + ".";
      const std::string tail = "." + key;
      for (const KeySpec& spec : keys_) {
        if (spec.key.size() > lead.size() + tail.size() &&
            spec.key.compare(0, lead.size(), lead) == 0 &&
            spec.key.compare(spec.key.size() - tail.size(), tail.size(), tail) == 0) {
          best = spec.key.substr(lead.size());
          break;
        }
      }
    }
    if (!best.empty()) return "unknown key; did you mean '" + best + "'?";
    if (candidates.empty()) return "unknown key; this section takes no keys";
    return "unknown key; valid keys are: " + plain_list(candidates);
  }

  // The distinct next components of the keys below `prefix`, in declaration order.
  std::vector<std::string> child_names(const std::string& prefix) const {
    std::vector<std::string> names;
    const std::string lead = prefix.empty() ? "" : prefix + ".";
    for (const KeySpec& spec : keys_) {
      if (spec.key.compare(0, lead.size(), lead) != 0 || spec.key.size() == lead.size()) continue;
      const std::string rest = spec.key.substr(lead.size());
      const std::string name = rest.substr(0, rest.find('.'));
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    return names;
  }

  bool has_children(const std::string& prefix) const {
    const std::string lead = prefix + ".";
    return std::any_of(keys_.begin(), keys_.end(), [&](const KeySpec& spec) {
      return spec.key.compare(0, lead.size(), lead) == 0;
    });
  }

  const KeySpec* find(const std::string& key) const {
    for (const KeySpec& spec : keys_) {
      if (spec.key == key) return &spec;
    }
    return nullptr;
  }

  bool is_reserved(const std::string& key) const {
    return std::find(reserved_.begin(), reserved_.end(), key) != reserved_.end();
  }

  static std::string nested_example(const std::string& dotted) {
    std::string text;
    std::string closing;
    size_t start = 0;
    while (true) {
      const size_t dot = dotted.find('.', start);
      if (dot == std::string::npos) {
        return text + dotted.substr(start) + ": ..." + closing;
      }
      text += dotted.substr(start, dot - start) + ": {";
      closing += "}";
      start = dot + 1;
    }
  }

  std::string display(const std::string& key) const { return join_key(path_, key); }

  void add(const SourceLocation& location, const std::string& key, const std::string& message) {
    push(location, display(key), message);
  }

  void push(const SourceLocation& location, const std::string& name, const std::string& message) {
    problems_.push_back({location, at(location) + name + ": " + message});
  }

  const std::vector<KeySpec>& keys_;
  const std::string& path_;
  const std::vector<std::string>& reserved_;
  std::vector<Problem> problems_;
};

// The default of `spec` as a tree, located at "<default>". A default that does not parse or does
// not satisfy its own spec is a bug in the plugin, not in the user's file.
ConfigNode default_node(const KeySpec& spec) {
  ConfigNode node;
  const bool textual = spec.type == ValueType::kString || spec.type == ValueType::kPath ||
                       spec.type == ValueType::kEnum;
  if (textual && spec.default_value.empty()) {
    node.kind = ConfigNode::Kind::kScalar;  // "" means the empty string, not null
  } else {
    try {
      node = parse_config_string(spec.default_value, kDefaultLocation.file);
    } catch (const ConfigError& e) {
      throw std::logic_error("schema default of '" + spec.key + "' is not valid YAML: " +
                             e.what());
    }
  }
  relocate(node, kDefaultLocation);
  if (!node.is_null()) {
    const std::string no_path;
    const std::vector<std::string> no_reserved;
    const std::vector<KeySpec> just_this{spec};
    Validator check(just_this, no_path, no_reserved);
    check.check_value(spec, node, spec.key);
    if (!check.problems().empty()) {
      throw std::logic_error("schema default of '" + spec.key +
                             "' does not match its own declaration: " +
                             check.problems().front().message);
    }
  }
  return node;
}

void insert_default(ConfigNode& section, const KeySpec& spec) {
  ConfigNode* node = &section;
  size_t start = 0;
  while (true) {
    const size_t dot = spec.key.find('.', start);
    const std::string part = spec.key.substr(start, dot - start);
    if (dot == std::string::npos) {
      if (node->find(part) == nullptr) node->set(part, default_node(spec));
      return;
    }
    ConfigNode* child = &node->find_or_add_map(part, kDefaultLocation);
    if (child->is_null()) {
      child->kind = ConfigNode::Kind::kMap;  // "noise:" with nothing under it
    } else if (!child->is_map()) {
      return;  // already reported; validation threw before we got here
    }
    node = child;
    start = dot + 1;
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Declaring keys

namespace {

// References returned by add() & co. stay valid only until the next declaration.
KeySpec& declare(std::vector<KeySpec>& keys, const std::string& key, ValueType type,
                 const std::string& unit, const std::string& doc) {
  if (key.empty() || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string::npos) {
    throw std::logic_error("schema key '" + key + "' is not a dotted name like 'noise.sigma_m'");
  }
  for (const KeySpec& spec : keys) {
    if (spec.key == key) throw std::logic_error("schema key '" + key + "' is declared twice");
  }
  KeySpec spec;
  spec.key = key;
  spec.type = type;
  spec.unit = unit;
  spec.doc = doc;
  keys.push_back(std::move(spec));
  return keys.back();
}

}  // namespace

KeySpec& Schema::add(const std::string& key, ValueType type, const std::string& default_value,
                     const std::string& unit, const std::string& doc) {
  KeySpec& spec = declare(keys_, key, type, unit, doc);
  spec.default_value = default_value;
  spec.has_default = true;
  return spec;
}

KeySpec& Schema::optional(const std::string& key, ValueType type, const std::string& unit,
                          const std::string& doc) {
  return declare(keys_, key, type, unit, doc);
}

KeySpec& Schema::require(const std::string& key, ValueType type, const std::string& unit,
                         const std::string& doc) {
  KeySpec& spec = declare(keys_, key, type, unit, doc);
  spec.required = true;
  return spec;
}

const KeySpec* Schema::find(const std::string& key) const {
  for (const KeySpec& spec : keys_) {
    if (spec.key == key) return &spec;
  }
  return nullptr;
}

// ------------------------------------------------------------------------------------------------
// Validation

void Schema::validate(ConfigNode& section, const std::string& path,
                      const std::vector<std::string>& reserved) const {
  if (!section.is_map() && !section.is_null()) {
    throw ConfigError(at(section.location) + (path.empty() ? "" : path + ": ") +
                      "expected a map of settings, found " + describe(section));
  }
  Validator validator(keys_, path, reserved);
  if (section.is_map()) validator.check_map(section, "");
  validator.check_required(section);

  std::vector<Problem>& problems = validator.problems();
  if (!problems.empty()) {
    std::stable_sort(problems.begin(), problems.end(), [](const Problem& a, const Problem& b) {
      return std::tie(a.location.file, a.location.line, a.location.column) <
             std::tie(b.location.file, b.location.line, b.location.column);
    });
    std::string message;
    for (size_t i = 0; i < problems.size(); ++i) message += (i ? "\n" : "") + problems[i].message;
    throw ConfigError(message);
  }

  for (const KeySpec& spec : keys_) {
    if (spec.has_default && !spec.required) insert_default(section, spec);
  }
}

// ------------------------------------------------------------------------------------------------
// Explaining

namespace {

std::string default_column(const KeySpec& spec) {
  if (spec.required) return "required";
  if (!spec.has_default) return "-";
  return spec.default_value.empty() ? "\"\"" : spec.default_value;
}

std::string limits_column(const KeySpec& spec) {
  if (spec.type == ValueType::kEnum) {
    std::string text;
    for (size_t i = 0; i < spec.choices.size(); ++i) text += (i ? "|" : "") + spec.choices[i];
    return text;
  }
  return has_finite_bound(spec) ? range_text(spec) : "-";
}

}  // namespace

namespace {

// `text` in lines of at most `width` characters (words longer than that on their own line),
// each starting with `indent`.
std::string wrapped(const std::string& text, size_t width, const std::string& indent) {
  std::istringstream words(text);
  std::string word, line, out;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += indent + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += indent + line + "\n";
  return out;
}

}  // namespace

std::string Schema::explain(const std::string& title) const {
  // The key's facts in aligned columns; its doc below it, wrapped to an 80-column terminal.
  constexpr size_t kDocWidth = 72;
  const std::string kDocIndent = "      ";
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"key", "type", "unit", "default", "range/choices"});
  for (const KeySpec& spec : keys_) {
    rows.push_back({spec.key, to_string(spec.type), spec.unit.empty() ? "-" : spec.unit,
                    default_column(spec), limits_column(spec)});
  }
  std::vector<size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }

  std::string text = title + "\n";
  if (keys_.empty()) return text + "  (no keys)\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto& row = rows[r];
    std::string line = " ";
    for (size_t c = 0; c < row.size(); ++c) {
      line += " " + row[c];
      if (c + 1 < row.size()) line += std::string(widths[c] - row[c].size() + 1, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    text += line + "\n";
    if (r > 0) text += wrapped(keys_[r - 1].doc, kDocWidth, kDocIndent);
  }
  return text;
}

}  // namespace wisp
