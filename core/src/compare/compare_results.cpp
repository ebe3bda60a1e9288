#include "compare/compare_results.hpp"
#include "outputs/json_text.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "outputs/ate_errors_csv.hpp"
#include "outputs/atomic_file.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace fs = std::filesystem;
namespace {

constexpr const char* kSpecFile = "compare_spec.json";

double number_or_nan(const nlohmann::json& doc, std::initializer_list<const char*> path) {
  const nlohmann::json* node = &doc;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return std::numeric_limits<double>::quiet_NaN();
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : std::numeric_limits<double>::quiet_NaN();
}

CompareRunResult read_run(const CompareSpec& spec, const CompareTask& task) {
  CompareRunResult r;
  r.task = task;
  const std::string log = compare_task_log(spec, task.index);
  if (fs::exists(log)) r.log = log;
  const fs::path dir(task.run.output_dir);
  const fs::path metrics = dir / "metrics.json";
  if (!fs::exists(metrics)) {
    r.missing = "no " + metrics.string() + " (the run did not finish)";
    return r;
  }
  std::ifstream in(metrics);
  const nlohmann::json doc = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) {
    r.missing = metrics.string() + " is not a JSON object";
    return r;
  }
  if (!doc.contains("seed") || !doc["seed"].is_number_integer() ||
      doc["seed"].get<int64_t>() != task.seed) {
    r.missing = metrics.string() + " is of another seed (a stale run)";
    return r;
  }
  CompareFigures& f = r.figures;
  f.rmse = number_or_nan(doc, {"ate_rmse_m"});
  f.median = number_or_nan(doc, {"ate_median_m"});
  f.std = number_or_nan(doc, {"ate_std_m"});
  f.min = number_or_nan(doc, {"ate_min_m"});
  f.max = number_or_nan(doc, {"ate_max_m"});
  f.landmark_rmse = number_or_nan(doc, {"landmarks", "aligned_position_rmse_m"});
  f.step_ms = number_or_nan(doc, {"per_step_ms", "median"});
  f.runtime_s = number_or_nan(doc, {"runtime_s"});
  const fs::path errors = dir / "ate_errors.csv";
  if (fs::exists(errors)) {
    try {
      AteErrorSeries s = read_ate_errors_csv(errors.string());
      r.times = std::move(s.times);
      r.errors = std::move(s.errors);
      r.reference = std::move(s.reference);
      r.aligned_estimate = std::move(s.aligned_estimate);
    } catch (const Error& e) {
      r.missing = e.what();
      return r;
    }
  }
  r.complete = true;
  return r;
}

}  // namespace

void write_compare_spec(const CompareSpec& spec) {
  nlohmann::json j;
  j["compare_file"] = spec.file;
  j["base"] = spec.base_config;
  j["seeds"] = spec.seeds;
  j["working_directory"] = spec.working_directory;
  j["variants"] = nlohmann::json::array();
  for (const auto& v : spec.variants)
    j["variants"].push_back({{"name", v.name}, {"overrides", v.overrides}});
  fs::create_directories(spec.output_dir);
  write_file_atomically((fs::path(spec.output_dir) / kSpecFile).string(), json_text(j) + "\n");
}

CompareSpec read_compare_spec(const std::string& dir) {
  const fs::path file = fs::path(dir) / kSpecFile;
  if (!fs::is_regular_file(file))
    throw DataError(file.string() + ": not found; --collect takes the output folder of a " +
                    "`wisp compare` (it holds " + kSpecFile + ")");
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  auto bad = [&](const std::string& what) {
    return DataError(file.string() + ": " + what + " (a file `wisp compare` writes; rerun it)");
  };
  if (j.is_discarded() || !j.is_object()) throw bad("not a JSON object");
  CompareSpec spec;
  try {
    spec.file = j.at("compare_file").get<std::string>();
    spec.base_config = j.at("base").get<std::string>();
    spec.seeds = j.at("seeds").get<std::vector<int64_t>>();
    spec.working_directory = j.at("working_directory").get<std::string>();
    for (const auto& v : j.at("variants"))
      spec.variants.push_back(
          {v.at("name").get<std::string>(), v.at("overrides").get<std::vector<std::string>>()});
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("expected compare_file, base, seeds, working_directory and variants: ") +
              e.what());
  }
  if (spec.variants.empty() || spec.seeds.empty()) throw bad("no variants or no seeds");
  spec.output_dir = dir;
  return spec;
}

std::string compare_task_log(const CompareSpec& spec, size_t index) {
  return (fs::path(spec.output_dir) / "logs" / ("task_" + std::to_string(index) + ".log")).string();
}

std::vector<CompareRunResult> collect_compare_runs(const CompareSpec& spec) {
  std::vector<CompareRunResult> runs;
  for (const CompareTask& task : compare_tasks(spec)) runs.push_back(read_run(spec, task));
  return runs;
}

}  // namespace wisp
