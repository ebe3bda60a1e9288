// `wisp eval --ref REF --est EST ...`: reads two trajectories, prints ATE (and RPE when asked)
// as an evo-like table or as JSON. Parsing is strict: an unknown flag, a repeated flag or a
// value of the wrong kind is a usage error that says what was expected.
#include "eval_command.hpp"
#include "outputs/json_text.hpp"
#include "outputs/atomic_file.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "eval_plots.hpp"
#include "wisp/error.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/kitti_segments.hpp"
#include "wisp/limits.hpp"

namespace wisp {
namespace {

constexpr const char* kUsage =
    "usage: wisp eval --ref REF --est EST [options]\n"
    "       wisp eval --format bag --ref-topic T --est-topic U BAG [options]\n"
    "\n"
    "Absolute trajectory error (ATE, evo's APE) of EST against REF and, with --rpe or --delta,\n"
    "the relative pose error (RPE), computed as evo_ape / evo_rpe do, with evo's defaults: poses\n"
    "associated within 0.01 s, no alignment unless asked, translation part.\n"
    "\n"
    "  --ref FILE             reference (ground-truth) trajectory\n"
    "  --est FILE             estimated trajectory\n"
    "  --format tum|kitti|euroc|bag\n"
    "                         file format (default tum); kitti pairs pose i with pose i;\n"
    "                         euroc: REF is EuRoC's CSV (ns timestamps, position,\n"
    "                         q_RS_w..z), EST EuRoC CSV or TUM, as evo_ape euroc reads them;\n"
    "                         bag reads the poses of a topic of a ROS 1 bag (PoseStamped,\n"
    "                         PoseWithCovarianceStamped, TransformStamped, Odometry) by\n"
    "                         header stamp, as evo does (needs wisp built with ROS)\n"
    "  --ref-topic T, --est-topic U\n"
    "                         bag topics of the reference and the estimate; BAG (one file\n"
    "                         holding both) or --ref/--est bags\n"
    "  -a, --align            SE(3) Umeyama alignment of the estimate onto the reference\n"
    "  -s, --correct_scale    with -a: Sim(3) alignment; alone: correct the scale only\n"
    "  --align_origin         move the estimate so its first pose is the reference's first\n"
    "  --align none|se3|sim3|scale|origin|se2|sim2\n"
    "                         the alignment by name (default none); se2/sim2 are planar\n"
    "  --n_to_align N         fit the -a/-s alignment on the first N matched poses only\n"
    "  --t_max_diff S         time association tolerance in seconds (tum, bag; default 0.01)\n"
    "  --max-diff S           the same as --t_max_diff\n"
    "  --t_offset S           seconds added to the estimate's stamps before association\n"
    "  -r, --pose_relation trans_part|rot_part|full|angle_deg|angle_rad|point_distance\n"
    "                         what the ATE and RPE measure (default trans_part)\n"
    "  --rpe                  also compute the RPE (delta 1 frame unless --delta)\n"
    "  --delta D              also compute the RPE over pose pairs D apart (default 1)\n"
    "  --rpe-delta D          the same as --delta\n"
    "  --delta_unit f|m|d|r|s unit of D: frames, metres travelled, degrees or radians turned,\n"
    "                         seconds (default f; s is wisp's own)\n"
    "  --rpe-unit U           the same as --delta_unit\n"
    "  --all_pairs            RPE over all pairs D apart instead of consecutive ones\n"
    "  --delta_tol T          relative tolerance of D for --all_pairs in m, d, r, s (default 0.1)\n"
    "  --kitti_segments       KITTI devkit errors: translation % and rotation deg/100 m over\n"
    "                         100, 200, ..., 800 m segments of the reference\n"
    "  --save_aligned FILE    write the matched, aligned estimate as TUM\n"
    "  --save_plot DIR        write trajectory.svg (the aligned estimate over the reference,\n"
    "                         coloured by its error), ate.svg and rpe.svg (errors over time)\n"
    "                         into DIR (evo's --plot is a window; these are its figures)\n"
    "  --save_results FILE    write the statistics, per-pose errors, timestamps and options\n"
    "                         as JSON (read by 'wisp results')\n"
    "  --json                 print a JSON object instead of a table\n"
    "  --help                 print this help\n"
    "\n"
    "Exit codes: 0 ok, 2 usage error, 3 missing or malformed trajectory file.\n";

// evo's --t_max_diff default; runs keep their own (evaluation.max_time_diff_s).
constexpr double kDefaultMaxDiff = 0.01;

enum class Format { kTum, kKitti, kBag, kEuroc };

struct EvalArgs {
  std::string ref, est;
  std::string ref_topic, est_topic;  // --format bag
  Format format = Format::kTum;
  Alignment alignment = Alignment::kNone;
  std::optional<double> max_diff;
  std::optional<double> t_offset;
  std::optional<long> n_to_align;
  std::optional<PoseRelation> relation;
  std::optional<double> rpe_delta;
  std::optional<DeltaUnit> rpe_unit;
  std::optional<double> delta_tol;
  bool rpe = false;
  bool all_pairs = false;
  bool kitti_segments = false;
  std::string save_aligned, save_results, save_plot;
  bool json = false;
  bool help = false;
  // The spellings used, so that messages name the flag the user typed.
  std::string max_diff_flag = "--max-diff", delta_flag = "--rpe-delta", unit_flag = "--rpe-unit";

  bool wants_rpe() const { return rpe || rpe_delta.has_value(); }
  DeltaUnit unit() const { return rpe_unit.value_or(DeltaUnit::kFrames); }
};

// Flags as parsed before they are combined into one alignment.
struct AlignmentFlags {
  std::optional<Alignment> named;  // --align METHOD
  bool align = false, correct_scale = false, origin = false;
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

long parse_count(const std::string& flag, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || v <= 0) {
    throw usage_error(flag + " expects a positive whole number of poses, found '" + text + "'");
  }
  return v;
}

Format parse_format(const std::string& text) {
  if (text == "tum") return Format::kTum;
  if (text == "kitti") return Format::kKitti;
  if (text == "bag") return Format::kBag;
  if (text == "euroc") return Format::kEuroc;
  throw usage_error("--format expects tum, kitti or euroc, or bag for a ROS bag, found '" + text +
                    "'");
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

// evo's spellings and wisp's older ones name the same option.
std::string canonical(const std::string& flag) {
  if (flag == "--t_max_diff") return "--max-diff";
  if (flag == "--delta") return "--rpe-delta";
  if (flag == "--delta_unit") return "--rpe-unit";
  if (flag == "-r") return "--pose_relation";
  return flag;
}

bool takes_value(const std::string& flag) {
  static const char* const kValueFlags[] = {
      "--ref",       "--est",         "--ref-topic", "--est-topic",  "--format",
      "--max-diff",  "--rpe-delta",   "--rpe-unit",  "--n_to_align", "--pose_relation",
      "--delta_tol", "--save_aligned", "--save_results", "--save_plot", "--t_offset"};
  for (const char* f : kValueFlags)
    if (flag == f) return true;
  return false;
}

bool is_switch(const std::string& flag) {
  return flag == "--json" || flag == "--rpe" || flag == "--all_pairs" || flag == "--kitti_segments" ||
         flag == "--correct_scale" || flag == "--align_origin";
}

void apply_switch(EvalArgs& a, AlignmentFlags& align, const std::string& flag) {
  if (flag == "--json") a.json = true;
  if (flag == "--rpe") a.rpe = true;
  if (flag == "--all_pairs") a.all_pairs = true;
  if (flag == "--kitti_segments") a.kitti_segments = true;
  if (flag == "--correct_scale") align.correct_scale = true;
  if (flag == "--align_origin") align.origin = true;
}

void apply_flag(EvalArgs& a, const std::string& typed, const std::string& value,
                std::optional<Format>& format) {
  const std::string flag = canonical(typed);
  if (flag == "--ref") {
    set_once(a.ref, typed, value);
  } else if (flag == "--est") {
    set_once(a.est, typed, value);
  } else if (flag == "--ref-topic") {
    set_once(a.ref_topic, typed, value);
  } else if (flag == "--est-topic") {
    set_once(a.est_topic, typed, value);
  } else if (flag == "--format") {
    set_once(format, typed, parse_format(value));
  } else if (flag == "--max-diff") {
    const double s = parse_number(typed, value, "a non-negative number of seconds");
    if (s < 0)
      throw usage_error(typed + " expects a non-negative number of seconds, found '" + value + "'");
    set_once(a.max_diff, typed, s);
    a.max_diff_flag = typed;
  } else if (flag == "--rpe-delta") {
    const double d = parse_number(typed, value, "a positive number");
    if (d <= 0) throw usage_error(typed + " expects a positive number, found '" + value + "'");
    set_once(a.rpe_delta, typed, d);
    a.delta_flag = typed;
  } else if (flag == "--rpe-unit") {
    set_once(a.rpe_unit, typed, parse_flag_value(typed, value, parse_delta_unit));
    a.unit_flag = typed;
  } else if (flag == "--t_offset") {
    set_once(a.t_offset, typed, parse_number(typed, value, "a number of seconds"));
  } else if (flag == "--n_to_align") {
    set_once(a.n_to_align, typed, parse_count(typed, value));
  } else if (flag == "--pose_relation") {
    set_once(a.relation, typed, parse_flag_value(typed, value, parse_pose_relation));
  } else if (flag == "--delta_tol") {
    const double t = parse_number(typed, value, "a non-negative number");
    if (t < 0) throw usage_error(typed + " expects a non-negative number, found '" + value + "'");
    set_once(a.delta_tol, typed, t);
  } else if (flag == "--save_aligned") {
    set_once(a.save_aligned, typed, value);
  } else if (flag == "--save_results") {
    set_once(a.save_results, typed, value);
  } else if (flag == "--save_plot") {
    set_once(a.save_plot, typed, value);
  }
}

// -a, -s and --align_origin as evo combines them; --align METHOD names one directly.
Alignment resolve_alignment(const AlignmentFlags& f) {
  const bool evo_style = f.align || f.correct_scale || f.origin;
  if (f.named && evo_style)
    throw usage_error("--align " + std::string(to_string(*f.named)) +
                      " given with -a, -s or --align_origin; expected one way of naming the "
                      "alignment");
  if (f.named) return *f.named;
  if (f.origin && (f.align || f.correct_scale))
    throw usage_error("--align_origin given with -a or -s; expected one alignment");
  if (f.align) return f.correct_scale ? Alignment::kSim3 : Alignment::kSE3;
  if (f.correct_scale) return Alignment::kScale;
  if (f.origin) return Alignment::kOrigin;
  return Alignment::kNone;
}

void check_rpe_flags(const EvalArgs& a) {
  const std::string needs = " needs " + a.delta_flag + " D or --rpe";
  if (!a.wants_rpe()) {
    if (a.rpe_unit) throw usage_error(a.unit_flag + needs);
    if (a.all_pairs) throw usage_error("--all_pairs" + needs);
    if (a.delta_tol) throw usage_error("--delta_tol" + needs);
    return;
  }
  const double delta = a.rpe_delta.value_or(1.0);
  const DeltaUnit unit = a.unit();
  if (unit == DeltaUnit::kFrames && delta != std::floor(delta)) {
    throw usage_error(a.delta_flag + " expects a whole number of frames with " + a.unit_flag +
                      " f, found " + shortest(delta));
  }
  const bool degrees = unit == DeltaUnit::kDegrees;
  if ((degrees || unit == DeltaUnit::kRadians) && delta > (degrees ? 180.0 : M_PI)) {
    throw usage_error(a.delta_flag + " expects a rotation angle of at most " +
                      (degrees ? std::string("180 with ") : std::string("pi with ")) +
                      a.unit_flag + (degrees ? " d" : " r") + ", found " + shortest(delta));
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
  if (a.format == Format::kKitti && a.t_offset)
    throw usage_error("--t_offset applies to tum, euroc and bag files only; kitti poses are "
                      "matched by index");
  if (a.format == Format::kKitti && a.max_diff) {
    throw usage_error(a.max_diff_flag +
                      " applies to tum, euroc and bag files only; kitti poses are matched by "
                      "index");
  }
  if (a.n_to_align && a.alignment != Alignment::kSE3 && a.alignment != Alignment::kSim3 &&
      a.alignment != Alignment::kScale && a.alignment != Alignment::kSE2 &&
      a.alignment != Alignment::kSim2) {
    throw usage_error(std::string("--n_to_align expects a fitted alignment (-a, -s, --align "
                                  "se3|sim3|scale|se2|sim2), found alignment ") +
                      to_string(a.alignment));
  }
  check_rpe_flags(a);
}

// A word that --align takes as its value: anything that is not a flag. Bare --align (last,
// or followed by a flag) is evo's switch.
bool is_value_word(const std::vector<std::string>& args, size_t next) {
  return next < args.size() && !args[next].empty() && args[next][0] != '-';
}

EvalArgs parse_args(const std::vector<std::string>& args) {
  EvalArgs a;
  std::optional<Format> format;
  AlignmentFlags align;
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
    if (is_switch(flag) && !inline_value) {
      apply_switch(a, align, flag);
      continue;
    }
    // evo's short switches, alone or together: -a, -s, -as, -sa.
    if (flag.size() >= 2 && flag[0] == '-' && flag[1] != '-' &&
        flag.find_first_not_of("as", 1) == std::string::npos) {
      align.align |= flag.find('a') != std::string::npos;
      align.correct_scale |= flag.find('s') != std::string::npos;
      continue;
    }
    if (flag == "--align") {
      if (!inline_value && !is_value_word(args, i + 1)) {
        align.align = true;
        continue;
      }
      if (!inline_value) value = args[++i];
      try {
        set_once(align.named, flag, parse_alignment(value));
      } catch (const ConfigError& e) {
        throw usage_error(flag + ": " + e.what() + "; bare --align (or -a) is evo's SE(3) switch");
      }
      continue;
    }
    if (!takes_value(canonical(flag))) {
      if (flag.rfind("-", 0) == 0) {
        throw usage_error("unknown option '" + args[i] +
                          "'; expected --ref, --est, --format, -a/--align, -s/--correct_scale, "
                          "--align_origin, --n_to_align, --t_max_diff/--max-diff, --t_offset, "
                          "-r/--pose_relation, --rpe, --delta/--rpe-delta, "
                          "--delta_unit/--rpe-unit, --all_pairs, --delta_tol, --kitti_segments, "
                          "--save_aligned, "
                          "--save_results, --save_plot, --ref-topic, --est-topic, --json or --help");
      }
      files.push_back(args[i]);  // a BAG of --format bag; checked below
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= args.size()) throw usage_error(flag + " expects a value, found none");
      value = args[++i];
    }
    apply_flag(a, flag, value, format);
  }
  a.format = format.value_or(Format::kTum);
  a.alignment = resolve_alignment(align);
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
  if (format == Format::kEuroc) return read_euroc(path);
  return format == Format::kKitti ? read_kitti(path) : read_tum(path);
}

struct Evaluation {
  Trajectory reference;  // as read, for the plots
  AteResult ate;
  std::optional<RpeResult> rpe;
  std::optional<KittiSegmentResult> segments;
  std::vector<std::string> notes;  // where wisp's figures may differ from evo's
};

// A trajectory's name in messages and output: the file, and for a bag its topic.
std::string label(const std::string& file, const std::string& topic) {
  return topic.empty() ? file : file + " topic " + topic;
}

double max_diff_of(const EvalArgs& a) { return a.max_diff.value_or(kDefaultMaxDiff); }

// Every choice of this run that evo does not make the same way.
std::vector<std::string> evo_differences(const EvalArgs& a) {
  std::vector<std::string> notes;
  if (a.format == Format::kKitti && a.relation.value_or(PoseRelation::kTransPart) !=
                                        PoseRelation::kTransPart)
    notes.push_back("KITTI rotations are read as unit quaternions; evo keeps the printed, "
                    "slightly non-orthonormal matrices, so rotation figures can differ from "
                    "evo's in the fifth significant digit");
  else if (a.format == Format::kKitti && (a.wants_rpe() || a.alignment == Alignment::kOrigin))
    notes.push_back("KITTI rotations are read as unit quaternions; evo keeps the printed, "
                    "slightly non-orthonormal matrices, so RPE and origin-aligned figures can "
                    "differ from evo's in the fifth significant digit");
  if (a.alignment == Alignment::kSE2 || a.alignment == Alignment::kSim2)
    notes.push_back(std::string("alignment ") + to_string(a.alignment) +
                    " is wisp's own (evo aligns in 3-D only)");
  if (a.kitti_segments)
    notes.push_back("KITTI segments are wisp's (evo has none), computed as the KITTI devkit's" +
                    std::string(a.alignment == Alignment::kNone
                                    ? ""
                                    : " but on the aligned estimate (the devkit aligns nothing)"));
  if (a.wants_rpe() && a.unit() == DeltaUnit::kSeconds)
    notes.push_back("delta unit s (seconds) is wisp's own: evo's path rule with time elapsed "
                    "in place of distance");
  return notes;
}

// evo_ape euroc takes a TUM estimate; a comma in the first data line means EuRoC's CSV.
bool looks_like_csv(const std::string& path) {
  if (!input_file_problem(path, UINT64_MAX).empty()) return true;  // the reader says why
  std::ifstream file(path);
  for (std::string line; read_line(file, line) == LineRead::kLine;) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    return line.find(',') != std::string::npos;
  }
  return true;  // empty or missing: the EuRoC reader names the problem
}

Evaluation evaluate(const EvalArgs& a, const EvalFormats& formats) {
  const Trajectory ref = read(a.ref, a.format, a.ref_topic, formats);
  const Format est_format =
      a.format == Format::kEuroc && !looks_like_csv(a.est) ? Format::kTum : a.format;
  const Trajectory est = read(a.est, est_format, a.est_topic, formats);
  const bool by_index = a.format == Format::kKitti;
  try {
    Evaluation e;
    e.reference = ref;
    AteOptions ate;
    ate.alignment = a.alignment;
    ate.max_time_diff_s = max_diff_of(a);
    ate.match_by_index = by_index;
    ate.relation = a.relation.value_or(PoseRelation::kTransPart);
    ate.n_to_align = a.n_to_align.value_or(-1);
    ate.time_offset_s = a.t_offset.value_or(0.0);
    e.ate = compute_ate(ref, est, ate);
    if (a.wants_rpe()) {
      RpeOptions o;
      o.delta = a.rpe_delta.value_or(1.0);
      o.unit = a.unit();
      o.alignment = a.alignment;  // se3/origin leave RPE unchanged; sim3 rescales first
      o.max_time_diff_s = ate.max_time_diff_s;
      o.match_by_index = by_index;
      o.relation = ate.relation;
      o.all_pairs = a.all_pairs;
      o.delta_tol = a.delta_tol.value_or(RpeOptions{}.delta_tol);
      o.n_to_align = ate.n_to_align;
      o.time_offset_s = ate.time_offset_s;
      e.rpe = compute_rpe(ref, est, o);
    }
    if (a.kitti_segments)
      e.segments = kitti_segment_errors(e.ate.reference, e.ate.aligned_estimate);
    e.notes = evo_differences(a);
    return e;
  } catch (const DataError& e) {
    throw DataError(label(a.est, a.est_topic) + " against " + label(a.ref, a.ref_topic) + ": " +
                    e.what());
  }
}

const char* unit_text(DeltaUnit unit) {  // the spelling --delta_unit reads
  switch (unit) {
    case DeltaUnit::kFrames:
      return "f";
    case DeltaUnit::kMetres:
      return "m";
    case DeltaUnit::kSeconds:
      return "s";
    case DeltaUnit::kDegrees:
      return "d";
    case DeltaUnit::kRadians:
      return "r";
  }
  return "?";
}

// evo's titles: "translation (m)", "rotation angle (deg)", "full transformation (unit-less)".
std::string relation_title(PoseRelation r) {
  const char* name = "translation";
  switch (r) {
    case PoseRelation::kTransPart:
      break;
    case PoseRelation::kRotPart:
      name = "rotation part";
      break;
    case PoseRelation::kFull:
      name = "full transformation";
      break;
    case PoseRelation::kAngleDeg:
    case PoseRelation::kAngleRad:
      name = "rotation angle";
      break;
    case PoseRelation::kPointDistance:
      name = "point distance";
      break;
  }
  const std::string unit = unit_of(r);
  return std::string(name) + " (" + (unit.empty() ? "unit-less" : unit) + ")";
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"min", s.min},   {"max", s.max},   {"sse", s.sse},       {"count", s.count}};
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

nlohmann::json options_json(const EvalArgs& a) {
  const char* formats[] = {"tum", "kitti", "bag", "euroc"};
  nlohmann::json o = {
      {"format", formats[static_cast<int>(a.format)]},
      {"alignment", to_string(a.alignment)},
      {"t_max_diff", a.format == Format::kKitti ? nlohmann::json(nullptr)
                                                : nlohmann::json(max_diff_of(a))},
      {"t_offset", a.t_offset.value_or(0.0)},
      {"n_to_align", a.n_to_align.value_or(-1)},
      {"pose_relation", to_string(a.relation.value_or(PoseRelation::kTransPart))},
      {"rpe", a.wants_rpe()}};
  if (a.wants_rpe()) {
    o["delta"] = a.rpe_delta.value_or(1.0);
    o["delta_unit"] = unit_text(a.unit());
    o["all_pairs"] = a.all_pairs;
    o["delta_tol"] = a.delta_tol.value_or(RpeOptions{}.delta_tol);
  }
  return o;
}

// The --json object; with `per_pose` also every error and its timestamp (--save_results).
nlohmann::json result_json(const EvalArgs& a, const Evaluation& e, bool per_pose) {
  const PoseRelation relation = a.relation.value_or(PoseRelation::kTransPart);
  nlohmann::json j;
  j["wisp_eval_result"] = 1;  // the layout's version, for `wisp results`
  j["reference"] = label(a.ref, a.ref_topic);
  j["estimate"] = label(a.est, a.est_topic);
  j["matched"] = e.ate.errors.size();
  j["alignment"] = alignment_json(a.alignment, e.ate.alignment);
  j["options"] = options_json(a);
  j["ate"] = stats_json(e.ate.stats);
  j["ate"]["pose_relation"] = to_string(relation);
  j["ate"]["error_unit"] = unit_of(relation);
  if (per_pose) {
    j["ate"]["errors"] = e.ate.errors;
    j["ate"]["timestamps"] = e.ate.times;
  }
  j["rpe"] = nullptr;
  if (e.rpe) {
    j["rpe"] = stats_json(e.rpe->stats);
    j["rpe"]["delta"] = a.rpe_delta.value_or(1.0);
    j["rpe"]["unit"] = unit_text(a.unit());
    j["rpe"]["pose_relation"] = to_string(relation);
    j["rpe"]["error_unit"] = unit_of(relation);
    j["rpe"]["all_pairs"] = a.all_pairs;
    if (per_pose) {
      j["rpe"]["errors"] = e.rpe->errors;
      j["rpe"]["timestamps"] = e.rpe->times;
    }
  }
  if (e.segments) {
    nlohmann::json lengths = nlohmann::json::array();
    for (const KittiSegmentLength& l : e.segments->lengths)
      lengths.push_back({{"length_m", l.length_m},
                         {"segments", l.segments},
                         {"translation_percent", l.translation_percent},
                         {"rotation_deg_per_100m", l.rotation_deg_per_100m}});
    j["kitti_segments"] = {{"segments", e.segments->segments},
                           {"translation_percent", e.segments->translation_percent},
                           {"rotation_deg_per_100m", e.segments->rotation_deg_per_100m},
                           {"lengths", lengths}};
  }
  j["notes"] = e.notes;
  return j;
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
  const PoseRelation relation = a.relation.value_or(PoseRelation::kTransPart);
  out << "reference  " << label(a.ref, a.ref_topic) << "\n"
      << "estimate   " << label(a.est, a.est_topic) << "\n"
      << "matched    " << e.ate.errors.size() << " poses";
  if (a.format == Format::kKitti)
    out << " (by index)";
  else
    out << " (within " << shortest(max_diff_of(a)) << " s)";
  out << "\n"
      << "alignment  " << to_string(a.alignment);
  if (a.n_to_align) out << " on the first " << *a.n_to_align << " poses";
  out << std::setprecision(6) << std::fixed << " (scale " << s.scale << ", translation "
      << s.translation.x() << " " << s.translation.y() << " " << s.translation.z() << ")\n\n"
      << "ATE w.r.t. " << relation_title(relation) << "\n";
  print_stats(e.ate.stats, out);
  if (e.rpe) {
    out << "\nRPE w.r.t. " << relation_title(relation) << ", delta " << std::defaultfloat
        << a.rpe_delta.value_or(1.0) << " " << unit_text(a.unit())
        << (a.all_pairs ? ", all pairs" : "") << "\n";
    print_stats(e.rpe->stats, out);
  }
  if (e.segments) {
    out << "\nKITTI segments (every 10th pose, 100-800 m of the reference)\n"
        << std::setw(10) << "length" << std::setw(10) << "segments" << std::setw(12) << "t_err %"
        << std::setw(18) << "r_err deg/100m" << "\n";
    const auto row = [&](const std::string& name, size_t n, double t, double r) {
      out << std::setw(10) << name << std::setw(10) << n << std::fixed << std::setprecision(4)
          << std::setw(12) << t << std::setw(18) << r << "\n";
    };
    for (const KittiSegmentLength& l : e.segments->lengths)
      row(shortest(l.length_m) + " m", l.segments, l.translation_percent, l.rotation_deg_per_100m);
    row("all", e.segments->segments, e.segments->translation_percent,
        e.segments->rotation_deg_per_100m);
  }
  if (!e.notes.empty()) out << "\n";
  for (const std::string& note : e.notes) out << "note: " << note << "\n";
}

void save_results(const std::string& path, const nlohmann::json& j) {
  try {
    write_file_atomically(path, json_text(j) + "\n");  // whole, or the previous file kept
  } catch (const std::exception& e) {
    throw Error("cannot write --save_results file '" + path + "': " + e.what(), kExitFailure);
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
    if (!a.save_aligned.empty()) write_tum(e.ate.aligned_estimate, a.save_aligned);
    if (!a.save_results.empty()) save_results(a.save_results, result_json(a, e, true));
    if (!a.save_plot.empty())
      for (const std::string& f :
           write_eval_plots(a.save_plot, e.reference, e.ate, e.rpe,
                            a.relation.value_or(PoseRelation::kTransPart), a.alignment))
        err << "wrote " << f << "\n";
    if (a.json) {
      out << json_text(result_json(a, e, false)) << "\n";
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
