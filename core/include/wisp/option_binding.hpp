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
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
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
    const std::string def = format(field(d));
    entries_.push_back({[=](Schema& s) {
                          s.add(key, ValueType::kDouble, def, unit, doc).range(lo, hi);
                        },
                        [=](const Config& c, Options& o) { field(o) = c.get_double(key); }});
    return *this;
  }
  /// A double member with its unit and no range.
  OptionBinding& number(std::string key, std::string unit, std::string doc,
                        double& (*field)(Options&)) {
    constexpr double kNone = std::numeric_limits<double>::infinity();
    return number(std::move(key), std::move(unit), -kNone, kNone, std::move(doc), field);
  }
  /// An integer member.
  OptionBinding& integer(std::string key, std::string unit, double lo, double hi, std::string doc,
                         int& (*field)(Options&)) {
    Options d;
    const std::string def = std::to_string(field(d));
    entries_.push_back({[=](Schema& s) {
                          s.add(key, ValueType::kInt, def, unit, doc).range(lo, hi);
                        },
                        [=](const Config& c, Options& o) {
                          field(o) = static_cast<int>(c.get_int(key));
                        }});
    return *this;
  }
  /// A bool member.
  OptionBinding& flag(std::string key, std::string doc, bool& (*field)(Options&)) {
    Options d;
    const std::string def = field(d) ? "true" : "false";
    entries_.push_back({[=](Schema& s) { s.add(key, ValueType::kBool, def, "", doc); },
                        [=](const Config& c, Options& o) { field(o) = c.get_bool(key); }});
    return *this;
  }
  /// A string member that must be one of `choices`.
  OptionBinding& choice(std::string key, std::vector<std::string> choices, std::string doc,
                        std::string& (*field)(Options&)) {
    Options d;
    const std::string def = field(d);
    entries_.push_back({[=](Schema& s) {
                          s.add(key, ValueType::kEnum, def, "", doc).one_of(choices);
                        },
                        [=](const Config& c, Options& o) { field(o) = c.get_string(key); }});
    return *this;
  }
  /// A string member with any value (e.g. a stream's name).
  OptionBinding& text(std::string key, std::string doc, std::string& (*field)(Options&)) {
    Options d;
    const std::string def = field(d);
    entries_.push_back({[=](Schema& s) { s.add(key, ValueType::kString, def, "", doc); },
                        [=](const Config& c, Options& o) { field(o) = c.get_string(key); }});
    return *this;
  }
  /// A path the user may leave out (then the member stays empty); a relative one is resolved
  /// against the folder of the file that set it.
  OptionBinding& optional_path(std::string key, std::string doc,
                               std::optional<std::string>& (*field)(Options&)) {
    entries_.push_back({[=](Schema& s) { s.optional(key, ValueType::kPath, "", doc); },
                        [=](const Config& c, Options& o) {
                          if (c.has(key)) field(o) = c.get_path(key);
                        }});
    return *this;
  }
  /// A list-of-strings member (default: the struct's list).
  OptionBinding& strings(std::string key, std::string doc,
                         std::vector<std::string>& (*field)(Options&)) {
    Options d;
    std::string def = "[";
    for (const auto& v : field(d)) def += (def.size() > 1 ? ", " : "") + v;
    def += "]";
    entries_.push_back({[=](Schema& s) { s.add(key, ValueType::kStringList, def, "", doc); },
                        [=](const Config& c, Options& o) { field(o) = c.get_strings(key); }});
    return *this;
  }

  /// A list-of-numbers member with its unit and the inclusive range of each number.
  OptionBinding& numbers(std::string key, std::string unit, double lo, double hi, std::string doc,
                         std::vector<double>& (*field)(Options&)) {
    Options d;
    std::string def = "[";
    for (double v : field(d)) def += (def.size() > 1 ? ", " : "") + format(v);
    def += "]";
    entries_.push_back({[=](Schema& s) { s.add(key, ValueType::kDoubleList, def, unit, doc); },
                        [=](const Config& c, Options& o) {
                          std::vector<double> v = c.get_doubles(key);
                          for (double x : v)
                            if (!(x >= lo && x <= hi))
                              c.fail(key, "expected numbers in [" + format(lo) + ", " +
                                              format(hi) + "], found " + format(x));
                          field(o) = std::move(v);
                        }});
    return *this;
  }

  /// A list of numbers the user may leave out (then the member stays empty); its length and
  /// values are the plugin's to check.
  OptionBinding& optional_numbers(std::string key, std::string unit, std::string doc,
                                  std::optional<std::vector<double>>& (*field)(Options&)) {
    entries_.push_back({[=](Schema& s) { s.optional(key, ValueType::kDoubleList, unit, doc); },
                        [=](const Config& c, Options& o) {
                          if (c.has(key)) field(o) = c.get_doubles(key);
                        }});
    return *this;
  }

  /// Every key of another binding, read into the member it binds (options a plugin shares
  /// with a part of itself, e.g. a model's own struct).
  template <typename Part>
  OptionBinding& part(OptionBinding<Part> binding,
                      typename OptionBinding<Part>::Bound& (*field)(Options&)) {
    entries_.push_back({[=](Schema& s) { binding.add_to(s); },
                        [=](const Config& c, Options& o) { field(o) = binding.read(c); }});
    return *this;
  }

  /// A key whose contents the plugin reads itself (e.g. a list of maps through
  /// Config::items): declared here so it keeps its place among the bound keys.
  OptionBinding& structured(std::string key, ValueType type, std::string default_yaml,
                            std::string unit, std::string doc) {
    entries_.push_back({[=](Schema& s) { s.add(key, type, default_yaml, unit, doc); },
                        [](const Config&, Options&) {}});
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
    for (const auto& e : entries_) e.declare(s);
  }
  /// The options of a validated section.
  Options read(const Config& c) const {
    Options o;
    for (const auto& e : entries_) e.read(c, o);
    return o;
  }

 private:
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
  struct Entry {
    std::function<void(Schema&)> declare;
    std::function<void(const Config&, Options&)> read;
  };
  std::vector<Entry> entries_;
};

}  // namespace wisp
