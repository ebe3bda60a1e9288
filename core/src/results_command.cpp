// `wisp results`: one row per metric of each file, rmse/mean/median/std/min/max/count, as a
// markdown table or JSON. Two layouts are read: `wisp eval`'s result object ("ate" and "rpe"
// objects of statistics) and a run's metrics.json (ate_rmse_m, ..., "rpe": {rmse_m, ...});
// a folder stands for the metrics.json inside it (a run's output folder).
#include "results_command.hpp"
#include "outputs/json_text.hpp"

#include <boost/filesystem.hpp>
#include <fstream>

#include "wisp/limits.hpp"
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "wisp/error.hpp"

namespace wisp {
namespace {

using nlohmann::json;

constexpr const char* kUsage =
    "usage: wisp results FILE... [--json]\n"
    "\n"
    "Tabulates evaluations side by side, as evo_res does: rmse, mean, median, std, min, max and\n"
    "count per file and metric.\n"
    "\n"
    "  FILE        a `wisp eval --save_results` (or --json) file, a run's metrics.json, or a\n"
    "              run's output folder (its metrics.json)\n"
    "  --json      print a JSON array of the rows instead of a markdown table\n"
    "  --help      print this help\n"
    "\n"
    "Exit codes: 0 ok, 2 usage error, 3 missing or unreadable file.\n";

const char* const kStatNames[] = {"rmse", "mean", "median", "std", "min", "max"};

struct Row {
  std::string file, metric;
  std::optional<double> stats[6];  // kStatNames; empty where the file has null
  std::optional<double> count;
};

ConfigError usage_error(const std::string& message) {
  return ConfigError(message + " (see 'wisp results --help')");
}

std::optional<double> number_at(const json& object, const std::string& key) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number()) return std::nullopt;
  return found->get<double>();
}

std::string text_at(const json& object, const std::string& key) {
  const auto found = object.find(key);
  if (found == object.end() || found->is_null()) return "";
  if (found->is_string()) return found->get<std::string>();
  return found->dump();
}

// `wisp eval`'s layout: statistics under their own names.
Row eval_row(const std::string& file, const std::string& metric, const json& stats) {
  Row row{file, metric, {}, number_at(stats, "count")};
  for (size_t k = 0; k < 6; ++k) row.stats[k] = number_at(stats, kStatNames[k]);
  return row;
}

// A run's metrics.json: "<prefix><stat>_m" keys.
Row run_row(const std::string& file, const std::string& metric, const json& object,
            const std::string& prefix, const std::string& count_key) {
  Row row{file, metric, {}, number_at(object, count_key)};
  for (size_t k = 0; k < 6; ++k) row.stats[k] = number_at(object, prefix + kStatNames[k] + "_m");
  return row;
}

// A number as a user would type it: 1, 0.5, 1e-05.
std::string shortest(const json& value) {
  if (!value.is_number()) return value.is_string() ? value.get<std::string>() : json_text(value, -1);
  std::ostringstream s;
  s << value.get<double>();
  return s.str();
}

// "ATE trans_part (m), se3" or "RPE angle_deg (deg), delta 1 m, all pairs, sim3".
std::string eval_metric(const char* name, const json& doc) {
  const json& m = doc[std::string(name) == "ATE" ? "ate" : "rpe"];
  std::string label = std::string(name) + " " + text_at(m, "pose_relation");
  const std::string unit = m.contains("error_unit") ? text_at(m, "error_unit") : text_at(m, "unit");
  label += " (" + (unit.empty() ? std::string("unit-less") : unit) + ")";
  if (m.contains("delta")) label += ", delta " + shortest(m["delta"]) + " " + text_at(m, "unit");
  if (m.value("all_pairs", false)) label += ", all pairs";
  if (doc.contains("alignment") && doc["alignment"].is_object())
    label += ", " + text_at(doc["alignment"], "method");
  return label;
}

std::vector<Row> rows_of(const std::string& given) {
  std::string path = given;
  if (boost::filesystem::is_directory(path)) path = (boost::filesystem::path(path) / "metrics.json").string();
  std::string text;
  const std::string problem = read_input_file(path, &text);
  if (!problem.empty()) throw DataError("results file '" + path + "': " + problem);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw DataError(path + ": expected JSON, found a parse error: " + e.what());
  }
  std::vector<Row> rows;
  if (doc.is_object() && doc.contains("ate") && doc["ate"].is_object()) {  // wisp eval
    rows.push_back(eval_row(given, eval_metric("ATE", doc), doc["ate"]));
    if (doc.contains("rpe") && doc["rpe"].is_object())
      rows.push_back(eval_row(given, eval_metric("RPE", doc), doc["rpe"]));
    return rows;
  }
  if (doc.is_object() && doc.contains("ate_rmse_m")) {  // a run's metrics.json
    rows.push_back(run_row(given, "ATE trans_part (m), " + text_at(doc, "ate_alignment"), doc,
                           "ate_", "matched_poses"));
    if (doc.contains("rpe") && doc["rpe"].is_object()) {
      const json& rpe = doc["rpe"];
      rows.push_back(run_row(given,
                             "RPE trans_part (m), delta " + shortest(rpe["delta"]) + " " +
                                 text_at(rpe, "unit") + ", " + text_at(rpe, "alignment"),
                             rpe, "", "pairs"));
    }
    return rows;
  }
  throw DataError(path +
                  ": expected a `wisp eval --save_results` file (an \"ate\" object) or a run's "
                  "metrics.json (\"ate_rmse_m\"), found neither");
}

std::string cell(const std::optional<double>& v, bool whole = false) {
  if (!v) return "–";
  std::ostringstream s;
  if (whole)
    s << static_cast<long long>(*v);
  else
    s << std::fixed << std::setprecision(6) << *v;
  return s.str();
}

void print_markdown(const std::vector<Row>& rows, std::ostream& out) {
  out << "| file | metric | rmse | mean | median | std | min | max | count |\n"
      << "|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    out << "| " << r.file << " | " << r.metric;
    for (const auto& v : r.stats) out << " | " << cell(v);
    out << " | " << cell(r.count, true) << " |\n";
  }
}

void print_json(const std::vector<Row>& rows, std::ostream& out) {
  json array = json::array();
  for (const Row& r : rows) {
    json row = {{"file", r.file}, {"metric", r.metric}};
    for (size_t k = 0; k < 6; ++k) row[kStatNames[k]] = r.stats[k] ? json(*r.stats[k]) : json(nullptr);
    row["count"] = r.count ? json(static_cast<long long>(*r.count)) : json(nullptr);
    array.push_back(row);
  }
  out << json_text(array) << "\n";
}

}  // namespace

int run_results_command(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err) {
  try {
    bool as_json = false;
    std::vector<std::string> files;
    for (const std::string& a : args) {
      if (a == "--help" || a == "-h") {
        out << kUsage;
        return kExitOk;
      }
      if (a == "--json") {
        as_json = true;
      } else if (!a.empty() && a[0] == '-') {
        throw usage_error("unknown option '" + a + "'; expected FILE..., --json or --help");
      } else {
        files.push_back(a);
      }
    }
    if (files.empty()) throw usage_error("expected at least one results FILE, found none");
    std::vector<Row> rows;
    for (const std::string& f : files) {
      std::vector<Row> more = rows_of(f);
      rows.insert(rows.end(), more.begin(), more.end());
    }
    if (as_json)
      print_json(rows, out);
    else
      print_markdown(rows, out);
    return kExitOk;
  } catch (const Error& e) {
    err << "wisp results: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    err << "wisp results: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace wisp
