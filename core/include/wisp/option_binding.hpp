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
#include <string>
#include <utility>
#include <vector>

#include "wisp/config.hpp"

namespace wisp {

template <typename Options>
class OptionBinding {
 public:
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
    return buf;
  }
  struct Entry {
    std::function<void(Schema&)> declare;
    std::function<void(const Config&, Options&)> read;
  };
  std::vector<Entry> entries_;
};

}  // namespace wisp
