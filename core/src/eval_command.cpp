// `wisp eval --ref REF --est EST ...`: reads two trajectories, prints ATE (and RPE when asked)
// as an evo-like table or as JSON. Parsing is strict: an unknown flag, a repeated flag or a
// value of the wrong kind is a usage error that says what was expected.
#include "eval_command.hpp"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "wisp/error.hpp"
#include "wisp/evaluation.hpp"

namespace wisp {
namespace {

constexpr const char* kUsage =
    "usage: wisp eval --ref REF --est EST [options]\n"
    "       wisp eval --format bag --ref-topic T --est-topic U BAG [options]\n"
    "\n"
    "Absolute trajectory error (ATE) of EST against REF and, with --rpe-delta, the relative\n"
    "pose error (RPE), computed as evo does.\n"
    "\n"
    "  --ref FILE             reference (ground-truth) trajectory\n"
    "  --est FILE             estimated trajectory\n"
    "  --format tum|kitti|bag file format (default tum); kitti pairs pose i with pose i;\n"
    "                         bag reads the poses of a topic of a ROS 1 bag (PoseStamped,\n"
    "                         PoseWithCovarianceStamped, TransformStamped, Odometry) by\n"
    "                         header stamp, as evo does (needs wisp built with ROS)\n"
    "  --ref-topic T, --est-topic U\n"
    "                         bag topics of the reference and the estimate; BAG (one file\n"
    "                         holding both) or --ref/--est bags\n"
    "  --align none|se3|sim3|origin|se2|sim2\n"
    "                         alignment of the estimate onto the reference (default se3)\n"
    "  --max-diff S           time association tolerance in seconds (tum only, default 0.02)\n"
    "  --rpe-delta D          also compute the RPE over pose pairs D apart\n"
    "  --rpe-unit f|m|s       unit of D: frames, metres travelled, seconds (default f)\n"
    "  --json                 print a JSON object instead of a table\n"
    "  --help                 print this help\n"
    "\n"
    "Exit codes: 0 ok, 2 usage error, 3 missing or malformed trajectory file.\n";

enum class Format { kTum, kKitti, kBag };

struct EvalArgs {
  std::string ref, est;
  std::string ref_topic, est_topic;  // --format bag
  Format format = Format::kTum;
  Alignment alignment = Alignment::kSE3;
  std::optional<double> max_diff;
  std::optional<double> rpe_delta;
  std::optional<DeltaUnit> rpe_unit;
  bool json = false;
  bool help = false;
};

std::string shortest(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

ConfigError usage_error(const std::string& message) {
  return ConfigError(message + " (see 'wisp eval --help')");
}

double parse_number(const std::string& flag, const std::string& text, const char* expected) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || !std::isfinite(v)) {
    throw usage_error(flag + " expects " + expected + ", found '" + text + "'");
  }
  return v;
}

Format parse_format(const std::string& text) {
  if (text == "tum") return Format::kTum;
  if (text == "kitti") return Format::kKitti;
  if (text == "bag") return Format::kBag;
  throw usage_error("--format expects tum or kitti, or bag for a ROS bag, found '" + text + "'");
}

// Re-raises a parser's ConfigError with the flag it came from.
template <typename Parse>
auto parse_flag_value(const std::string& flag, const std::string& text, Parse parse) {
  try {
    return parse(text);
  } catch (const ConfigError& e) {
    throw usage_error(flag + ": " + e.what());
  }
}

template <typename T>
void set_once(std::optional<T>& slot, const std::string& flag, T value) {
  if (slot) throw usage_error(flag + " given more than once");
  slot = value;
}

void set_once(std::string& slot, const std::string& flag, const std::string& value) {
  if (!slot.empty()) throw usage_error(flag + " given more than once");
  if (value.empty()) throw usage_error(flag + " expects a file path, found ''");
  slot = value;
}

bool takes_value(const std::string& flag) {
  return flag == "--ref" || flag == "--est" || flag == "--ref-topic" || flag == "--est-topic" ||
         flag == "--format" || flag == "--align" ||
         flag == "--max-diff" || flag == "--rpe-delta" || flag == "--rpe-unit";
}

void apply_flag(EvalArgs& a, const std::string& flag, const std::string& value,
                std::optional<Format>& format, std::optional<Alignment>& alignment) {
  if (flag == "--ref") {
    set_once(a.ref, flag, value);
  } else if (flag == "--est") {
    set_once(a.est, flag, value);
  } else if (flag == "--ref-topic") {
    set_once(a.ref_topic, flag, value);
  } else if (flag == "--est-topic") {
    set_once(a.est_topic, flag, value);
  } else if (flag == "--format") {
    set_once(format, flag, parse_format(value));
  } else if (flag == "--align") {
    set_once(alignment, flag, parse_flag_value(flag, value, parse_alignment));
  } else if (flag == "--max-diff") {
    const double s = parse_number(flag, value, "a non-negative number of seconds");
    if (s < 0)
      throw usage_error(flag + " expects a non-negative number of seconds, found '" + value + "'");
    set_once(a.max_diff, flag, s);
  } else if (flag == "--rpe-delta") {
    const double d = parse_number(flag, value, "a positive number");
    if (d <= 0) throw usage_error(flag + " expects a positive number, found '" + value + "'");
    set_once(a.rpe_delta, flag, d);
  } else if (flag == "--rpe-unit") {
    set_once(a.rpe_unit, flag, parse_flag_value(flag, value, parse_delta_unit));
  }
}

void check_consistency(EvalArgs& a, const std::vector<std::string>& files) {
  const bool topics = !a.ref_topic.empty() || !a.est_topic.empty();
  if (a.format == Format::kBag) {
    if (a.ref_topic.empty()) throw usage_error("--format bag needs --ref-topic T");
    if (a.est_topic.empty()) throw usage_error("--format bag needs --est-topic U");
    if (files.size() > 1) throw usage_error("expected one BAG, found " + std::to_string(files.size()));
    if (files.size() == 1) {
      if (!a.ref.empty() || !a.est.empty())
        throw usage_error("give BAG or --ref/--est, not both");
      a.ref = a.est = files[0];
    }
  } else {
    if (topics) throw usage_error("--ref-topic and --est-topic apply to --format bag only");
    if (!files.empty())
      throw usage_error("unexpected argument '" + files[0] + "'; expected options only");
  }
  if (a.ref.empty()) throw usage_error("missing --ref FILE (the reference trajectory)");
  if (a.est.empty()) throw usage_error("missing --est FILE (the estimated trajectory)");
  if (a.format == Format::kKitti && a.max_diff) {
    throw usage_error("--max-diff applies to tum files only; kitti poses are matched by index");
  }
  if (a.rpe_unit && !a.rpe_delta) throw usage_error("--rpe-unit needs --rpe-delta");
  const DeltaUnit unit = a.rpe_unit.value_or(DeltaUnit::kFrames);
  if (a.rpe_delta && unit == DeltaUnit::kFrames && *a.rpe_delta != std::floor(*a.rpe_delta)) {
    throw usage_error("--rpe-delta expects a whole number of frames with --rpe-unit f, found " +
                      shortest(*a.rpe_delta));
  }
}

EvalArgs parse_args(const std::vector<std::string>& args) {
  EvalArgs a;
  std::optional<Format> format;
  std::optional<Alignment> alignment;
  std::vector<std::string> files;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i], value;
    const size_t eq = flag.find('=');
    const bool inline_value = flag.rfind("--", 0) == 0 && eq != std::string::npos;
    if (inline_value) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    if (flag == "--help" || flag == "-h") {
      a.help = true;
      return a;
    }
    if (flag == "--json" && !inline_value) {
      a.json = true;
      continue;
    }
    if (!takes_value(flag)) {
      if (flag.rfind("-", 0) == 0) {
        throw usage_error("unknown option '" + args[i] +
                          "'; expected --ref, --est, --ref-topic, --est-topic, --format, "
                          "--align, --max-diff, "
                          "--rpe-delta, --rpe-unit, --json or --help");
      }
      files.push_back(args[i]);  // a BAG of --format bag; checked below
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= args.size()) throw usage_error(flag + " expects a value, found none");
      value = args[++i];
    }
    apply_flag(a, flag, value, format, alignment);
  }
  a.format = format.value_or(Format::kTum);
  a.alignment = alignment.value_or(Alignment::kSE3);
  check_consistency(a, files);
  return a;
}

// --- evaluation and output --------------------------------------------------------------------

Trajectory read(const std::string& path, Format format, const std::string& topic,
                const EvalFormats& formats) {
  if (format == Format::kBag) {
    if (!formats.bag)
      throw ConfigError("--format bag needs the ROS bridge, and this wisp was built without ROS "
                        "(configure with -DWISP_WITH_ROS=ON, or run ./setup.sh --with-ros)");
    return formats.bag(path, topic);
  }
  return format == Format::kKitti ? read_kitti(path) : read_tum(path);
}

struct Evaluation {
  AteResult ate;
  std::optional<RpeResult> rpe;
};

// A trajectory's name in messages and output: the file, and for a bag its topic.
std::string label(const std::string& file, const std::string& topic) {
  return topic.empty() ? file : file + " topic " + topic;
}

Evaluation evaluate(const EvalArgs& a, const EvalFormats& formats) {
  const Trajectory ref = read(a.ref, a.format, a.ref_topic, formats);
  const Trajectory est = read(a.est, a.format, a.est_topic, formats);
  const bool by_index = a.format == Format::kKitti;
  const double max_diff = a.max_diff.value_or(AteOptions{}.max_time_diff_s);
  try {
    Evaluation e;
    e.ate = compute_ate(ref, est, {a.alignment, max_diff, by_index});
    if (a.rpe_delta) {
      RpeOptions o;
      o.delta = *a.rpe_delta;
      o.unit = a.rpe_unit.value_or(DeltaUnit::kFrames);
      o.alignment = a.alignment;  // se3/origin leave RPE unchanged; sim3 rescales first
      o.max_time_diff_s = max_diff;
      o.match_by_index = by_index;
      e.rpe = compute_rpe(ref, est, o);
    }
    return e;
  } catch (const DataError& e) {
    throw DataError(label(a.est, a.est_topic) + " against " + label(a.ref, a.ref_topic) + ": " +
                    e.what());
  }
}

const char* unit_text(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "f";
    case DeltaUnit::kMetres:
      return "m";
    case DeltaUnit::kSeconds:
      return "s";
  }
  return "?";
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"count", s.count}};
}

nlohmann::json alignment_json(Alignment method, const Similarity3& s) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    rotation.push_back({s.rotation(r, 0), s.rotation(r, 1), s.rotation(r, 2)});
  }
  return {{"method", to_string(method)},
          {"scale", s.scale},
          {"rotation", rotation},
          {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}}};
}

void print_json(const EvalArgs& a, const Evaluation& e, std::ostream& out) {
  nlohmann::json j;
  j["reference"] = label(a.ref, a.ref_topic);
  j["estimate"] = label(a.est, a.est_topic);
  j["matched"] = e.ate.errors.size();
  j["alignment"] = alignment_json(a.alignment, e.ate.alignment);
  j["ate"] = stats_json(e.ate.stats);
  j["rpe"] = nullptr;
  if (e.rpe) {
    j["rpe"] = stats_json(e.rpe->stats);
    j["rpe"]["delta"] = *a.rpe_delta;
    j["rpe"]["unit"] = unit_text(a.rpe_unit.value_or(DeltaUnit::kFrames));
  }
  out << j.dump(2) << "\n";
}

void print_stats(const ErrorStats& s, std::ostream& out) {
  const std::pair<const char*, double> rows[] = {{"rmse", s.rmse},     {"mean", s.mean},
                                                 {"median", s.median}, {"std", s.std},
                                                 {"min", s.min},       {"max", s.max}};
  for (const auto& [name, value] : rows) {
    out << std::setw(10) << name << "  " << std::fixed << std::setprecision(6) << value << "\n";
  }
  out << std::setw(10) << "count"
      << "  " << s.count << "\n";
}

void print_table(const EvalArgs& a, const Evaluation& e, std::ostream& out) {
  const Similarity3& s = e.ate.alignment;
  out << "reference  " << label(a.ref, a.ref_topic) << "\n"
      << "estimate   " << label(a.est, a.est_topic) << "\n"
      << "matched    " << e.ate.errors.size() << " poses"
      << (a.format == Format::kKitti ? " (by index)" : "") << "\n"
      << "alignment  " << to_string(a.alignment) << std::setprecision(6) << std::fixed << " (scale "
      << s.scale << ", translation " << s.translation.x() << " " << s.translation.y() << " "
      << s.translation.z() << ")\n\n"
      << "ATE w.r.t. translation (m)\n";
  print_stats(e.ate.stats, out);
  if (e.rpe) {
    out << "\nRPE w.r.t. translation (m), delta " << std::defaultfloat << *a.rpe_delta << " "
        << unit_text(a.rpe_unit.value_or(DeltaUnit::kFrames)) << "\n";
    print_stats(e.rpe->stats, out);
  }
}

}  // namespace

int run_eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                     const EvalFormats& formats) {
  try {
    const EvalArgs a = parse_args(args);
    if (a.help) {
      out << kUsage;
      return kExitOk;
    }
    const Evaluation e = evaluate(a, formats);
    if (a.json) {
      print_json(a, e, out);
    } else {
      print_table(a, e, out);
    }
    return kExitOk;
  } catch (const Error& e) {
    err << "wisp eval: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    err << "wisp eval: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace wisp
