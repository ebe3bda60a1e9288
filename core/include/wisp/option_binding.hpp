#pragma once
// Options declared once: a plugin keeps its options in a struct with in-class defaults, and one
// line per member binds it to its key, unit, range and doc. The schema (with the struct's
// defaults) and the reading of a validated section both come from these lines, so a default
// cannot be written twice and a declared key cannot go unread.
//
//   struct MyOptions { double sigma_m = 0.5; bool robust = true; };
//   const OptionBinding<MyOptions>& binding() {
//     static const auto b = OptionBinding<MyOptions>()
//         .number("sigma_m", "m", 0, 10, "Noise of one reading.",
//                 [](MyOptions& o) -> double& { return o.sigma_m; })
//         .flag("robust", "Cauchy loss on the readings.",
//               [](MyOptions& o) -> bool& { return o.robust; });
//     return b;
//   }
//   static Schema schema() { return binding().schema(); }
//   explicit MyPlugin(const Config& c) : options_(binding().read(c)) {}
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wisp/config.hpp"

namespace wisp {

template <typename Options>
class OptionBinding {
 public:
  /// The struct this binds (part() takes it from the binding, not from the lambda).
  using Bound = Options;

  /// A double member with its unit and inclusive range.
  OptionBinding& number(std::string key, std::string unit, double lo, double hi, std::string doc,
                        double& (*field)(Options&)) {
    Options d;
    KeySpec spec = with_default(key, ValueType::kDouble, format(field(d)), unit, doc);
    spec.range(lo, hi);
    return bind_value(std::move(spec), field, &Config::get_double);
  }
  /// A double member with its unit and no range.
  OptionBinding& number(std::string key, std::string unit, std::string doc,
                        double& (*field)(Options&)) {
    return number(std::move(key), std::move(unit), -kUnbounded, kUnbounded, std::move(doc), field);
  }
  /// A double the user may leave out (then the member stays empty, e.g. for a default the
  /// plugin derives from other keys).
  OptionBinding& optional_number(std::string key, std::string unit, double lo, double hi,
                                 std::string doc, std::optional<double>& (*field)(Options&)) {
    KeySpec spec = without_default(key, ValueType::kDouble, unit, doc);
    spec.range(lo, hi);
    return bind_optional(std::move(spec), field, &Config::get_double);
  }
  OptionBinding& optional_number(std::string key, std::string unit, std::string doc,
                                 std::optional<double>& (*field)(Options&)) {
    return optional_number(std::move(key), std::move(unit), -kUnbounded, kUnbounded,
                           std::move(doc), field);
  }
  /// An integer member.
  OptionBinding& integer(std::string key, std::string unit, double lo, double hi, std::string doc,
                         int& (*field)(Options&)) {
    return bind_integer(key, unit, lo, hi, doc, field);
  }
  /// A 64-bit integer member (a seed, a count of samples).
  OptionBinding& integer(std::string key, std::string unit, double lo, double hi, std::string doc,
                         int64_t& (*field)(Options&)) {
    return bind_integer(key, unit, lo, hi, doc, field);
  }
  /// An integer the user may leave out (then the member stays empty).
  OptionBinding& optional_integer(std::string key, std::string unit, std::string doc,
                                  std::optional<int64_t>& (*field)(Options&)) {
    return bind_optional(without_default(key, ValueType::kInt, unit, doc), field,
                         &Config::get_int);
  }
  /// A bool member.
  OptionBinding& flag(std::string key, std::string doc, bool& (*field)(Options&)) {
    Options d;
    return bind_value(with_default(key, ValueType::kBool, field(d) ? "true" : "false", "", doc),
                      field, &Config::get_bool);
  }
  /// A string member that must be one of `choices`.
  OptionBinding& choice(std::string key, std::vector<std::string> choices, std::string doc,
                        std::string& (*field)(Options&)) {
    Options d;
    KeySpec spec = with_default(key, ValueType::kEnum, field(d), "", doc);
    spec.one_of(std::move(choices));
    return bind_value(std::move(spec), field, &Config::get_string);
  }
  /// A string member with any value (e.g. a stream's name).
  OptionBinding& text(std::string key, std::string doc, std::string& (*field)(Options&)) {
    Options d;
    return bind_value(with_default(key, ValueType::kString, field(d), "", doc), field,
                      &Config::get_string);
  }
  /// A string the user may leave out (then the member stays empty, e.g. a stream to read
  /// only when named).
  OptionBinding& optional_text(std::string key, std::string doc,
                               std::optional<std::string>& (*field)(Options&)) {
    return bind_optional(without_default(key, ValueType::kString, "", doc), field,
                         &Config::get_string);
  }
  /// A path member; a relative one is resolved against the folder of the file that set it.
  /// Bound as required (the user must set it) or with the struct's default.
  OptionBinding& path(std::string key, std::string doc, std::string& (*field)(Options&)) {
    Options d;
    return bind_value(with_default(key, ValueType::kPath, field(d), "", doc), field,
                      &Config::get_path);
  }
  /// A path the user may leave out (then the member stays empty).
  OptionBinding& optional_path(std::string key, std::string doc,
                               std::optional<std::string>& (*field)(Options&)) {
    return bind_optional(without_default(key, ValueType::kPath, "", doc), field,
                         &Config::get_path);
  }
  /// A list-of-strings member (default: the struct's list).
  OptionBinding& strings(std::string key, std::string doc,
                         std::vector<std::string>& (*field)(Options&)) {
    Options d;
    const std::string def = list_text(field(d), [](const std::string& v) { return v; });
    return bind_value(with_default(key, ValueType::kStringList, def, "", doc), field,
                      &Config::get_strings);
  }

  /// A list-of-integers member (its elements' range: range()).
  OptionBinding& integers(std::string key, std::string unit, std::string doc,
                          std::vector<int64_t>& (*field)(Options&)) {
    Options d;
    const std::string def = list_text(field(d), [](int64_t v) { return std::to_string(v); });
    return bind_value(with_default(key, ValueType::kIntList, def, unit, doc), field,
                      &Config::get_ints);
  }

  /// A list-of-numbers member with its unit and the inclusive range of each number (checked
  /// when read).
  OptionBinding& numbers(std::string key, std::string unit, double lo, double hi, std::string doc,
                         std::vector<double>& (*field)(Options&)) {
    Options d;
    return bind(with_default(key, ValueType::kDoubleList, list_text(field(d), format), unit, doc),
                [=](const Config& c, Options& o) {
                  std::vector<double> v = c.get_doubles(key);
                  for (double x : v)
                    if (!(x >= lo && x <= hi))
                      c.fail(key, "expected numbers in [" + format(lo) + ", " + format(hi) +
                                      "], found " + format(x));
                  field(o) = std::move(v);
                });
  }
  /// A list-of-numbers member; its length and values are the plugin's to check.
  OptionBinding& numbers(std::string key, std::string unit, std::string doc,
                         std::vector<double>& (*field)(Options&)) {
    Options d;
    return bind_value(
        with_default(key, ValueType::kDoubleList, list_text(field(d), format), unit, doc), field,
        &Config::get_doubles);
  }
  /// A list of numbers the user may leave out (then the member stays empty); its length and
  /// values are the plugin's to check.
  OptionBinding& optional_numbers(std::string key, std::string unit, std::string doc,
                                  std::optional<std::vector<double>>& (*field)(Options&)) {
    return bind_optional(without_default(key, ValueType::kDoubleList, unit, doc), field,
                         &Config::get_doubles);
  }

  /// Every key of another binding, read into the member it binds (options a plugin shares
  /// with a part of itself, e.g. a model's own struct).
  template <typename Part>
  OptionBinding& part(const OptionBinding<Part>& binding,
                      typename OptionBinding<Part>::Bound& (*field)(Options&)) {
    for (const auto& e : binding.entries_)
      bind(e.spec, [read = e.read, field](const Config& c, Options& o) { read(c, field(o)); });
    return *this;
  }

  /// A key whose contents the plugin reads itself (e.g. a list of maps through
  /// Config::items): declared here so it keeps its place among the bound keys.
  OptionBinding& structured(std::string key, ValueType type, std::string default_yaml,
                            std::string unit, std::string doc) {
    return bind(with_default(key, type, default_yaml, unit, doc), [](const Config&, Options&) {});
  }

  /// A key with no default that the plugin reads itself when the user set it (a default that
  /// depends on other keys, said in its doc).
  OptionBinding& read_by_plugin(std::string key, ValueType type, std::string unit, std::string doc) {
    return bind(without_default(key, type, unit, doc), [](const Config&, Options&) {});
  }

  /// An enum member named by one of `names`: the key's choices are the names, its default the
  /// name of the struct's value. E is given: `.enumeration<Mode>("mode", {{"a", Mode::kA}}, ...)`.
  template <typename E>
  OptionBinding& enumeration(std::string key, std::vector<std::pair<std::string, E>> names,
                             std::string doc, E& (*field)(Options&)) {
    Options d;
    std::string default_name;
    std::vector<std::string> choices;
    for (const auto& [name, value] : names) {
      choices.push_back(name);
      if (value == field(d)) default_name = name;
    }
    if (default_name.empty())
      throw std::logic_error("OptionBinding: " + key + ": the struct's default has no name");
    KeySpec spec = with_default(key, ValueType::kEnum, default_name, "", doc);
    spec.one_of(std::move(choices));
    return bind(std::move(spec), [key, names, field](const Config& c, Options& o) {
      const std::string name = c.get_string(key);
      for (const auto& [n, value] : names)
        if (n == name) field(o) = value;
    });
  }

  /// The last bound key must be set by the user (it has no default).
  OptionBinding& required() {
    KeySpec& spec = entries_.back().spec;
    spec.required = true;
    spec.has_default = false;
    spec.default_value.clear();
    return *this;
  }
  /// The last bound key's number (each number of its list) must lie in [lo, hi]; the schema
  /// checks it with the others.
  OptionBinding& range(double lo, double hi) {
    entries_.back().spec.range(lo, hi);
    return *this;
  }
  /// The last bound number's default is written with a decimal point (1.0, not 1), as that
  /// key's documentation and the files written from a validated config have always shown it.
  OptionBinding& written_as_decimal() {
    std::string& text = entries_.back().spec.default_value;
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return *this;
  }

  /// Every bound key, in the order bound, with the struct's defaults.
  Schema schema() const {
    Schema s;
    add_to(s);
    return s;
  }
  /// Adds the bound keys to a schema that declares others too (e.g. required paths).
  void add_to(Schema& s) const {
    for (const auto& e : entries_) {
      const KeySpec& k = e.spec;
      KeySpec& added = k.required      ? s.require(k.key, k.type, k.unit, k.doc)
                       : k.has_default ? s.add(k.key, k.type, k.default_value, k.unit, k.doc)
                                       : s.optional(k.key, k.type, k.unit, k.doc);
      added.min = k.min;
      added.max = k.max;
      added.choices = k.choices;
    }
  }
  /// The options of a validated section.
  Options read(const Config& c) const {
    Options o;
    for (const auto& e : entries_) e.read(c, o);
    return o;
  }

 private:
  template <typename>
  friend class OptionBinding;

  using Reader = std::function<void(const Config&, Options&)>;
  struct Entry {
    KeySpec spec;  ///< what the schema declares
    Reader read;
  };

  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();

  OptionBinding& bind(KeySpec spec, Reader read) {
    entries_.push_back({std::move(spec), std::move(read)});
    return *this;
  }
  // A member read with `get` from the validated section, where its key always is (it has a
  // default or is required).
  template <typename Member, typename Value>
  OptionBinding& bind_value(KeySpec spec, Member& (*field)(Options&),
                            Value (Config::*get)(const std::string&) const) {
    const std::string key = spec.key;
    return bind(std::move(spec), [=](const Config& c, Options& o) {
      field(o) = static_cast<Member>((c.*get)(key));
    });
  }
  template <typename Int>
  OptionBinding& bind_integer(const std::string& key, const std::string& unit, double lo, double hi,
                              const std::string& doc, Int& (*field)(Options&)) {
    Options d;
    KeySpec spec = with_default(key, ValueType::kInt, std::to_string(field(d)), unit, doc);
    spec.range(lo, hi);
    return bind_value(std::move(spec), field, &Config::get_int);
  }
  // An optional member, set only when the user set its key.
  template <typename Member>
  OptionBinding& bind_optional(KeySpec spec, std::optional<Member>& (*field)(Options&),
                               Member (Config::*get)(const std::string&) const) {
    const std::string key = spec.key;
    return bind(std::move(spec), [=](const Config& c, Options& o) {
      if (c.has(key)) field(o) = (c.*get)(key);
    });
  }
  static KeySpec without_default(const std::string& key, ValueType type, const std::string& unit,
                                 const std::string& doc) {
    KeySpec spec;
    spec.key = key;
    spec.type = type;
    spec.unit = unit;
    spec.doc = doc;
    return spec;
  }
  static KeySpec with_default(const std::string& key, ValueType type, const std::string& text,
                              const std::string& unit, const std::string& doc) {
    KeySpec spec = without_default(key, type, unit, doc);
    spec.default_value = text;
    spec.has_default = true;
    return spec;
  }
  static std::string format(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    std::string text = buf;
    // A round number of a million or more as a config writes it: 1e9, not 1000000000.
    const size_t last_digit = text.find_last_not_of('0');
    const size_t zeros = last_digit == std::string::npos ? 0 : text.size() - 1 - last_digit;
    if (zeros >= 6 && text.find_first_of(".e") == std::string::npos)
      text = text.substr(0, text.size() - zeros) + "e" + std::to_string(zeros);
    return text;
  }
  template <typename T, typename Text>
  static std::string list_text(const std::vector<T>& values, Text text_of) {
    std::string text = "[";
    for (const T& v : values) text += (text.size() > 1 ? ", " : "") + text_of(v);
    return text + "]";
  }

  std::vector<Entry> entries_;
};

}  // namespace wisp
