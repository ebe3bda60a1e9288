#include "fusion_policy.hpp"

#include <cmath>

#include "wisp/option_binding.hpp"

namespace wisp {

namespace {

const OptionBinding<FusionOptions>& binding() {
  using O = FusionOptions;
  static const auto b = OptionBinding<O>()
      .choice("fusion.mode", {"all", "degeneracy", "tight"},
              "all: every measurement goes to the estimator, which weighs them (loose coupling "
              "with PoseFix, tight with raw Rssi). degeneracy: the paper's switch: pose fixes of "
              "the fallback sensors pass only while the primary sensor is degenerate. tight: the "
              "fallback sensors' pose fixes never reach the estimator (other sensors still "
              "observe them), their raw measurements (e.g. Rssi with emit_rssi) do: one graph "
              "weighs them.",
              [](O& o) -> std::string& { return o.mode; })
      .optional_text("fusion.primary",
                     "Sensor instance whose health decides (degeneracy mode), e.g. vision_orb.",
                     [](O& o) -> std::optional<std::string>& { return o.primary; })
      .strings("fusion.fallback",
               "Sensor instances whose PoseFix measurements carry the pose while the primary is "
               "degenerate, e.g. [wifi_rssi].",
               [](O& o) -> std::vector<std::string>& { return o.fallback; })
      .number("fusion.threshold", "", 0, 1e300,
              "The primary is degenerate below this smallest eigenvalue of JᵀJ (vision_orb "
              "reports 0 when lost; the README gives what it reports when tracking well).",
              [](O& o) -> double& { return o.threshold; })
      .number("fusion.max_age_s", "s", 0, 1e9,
              "The primary also counts as degenerate when its last health report is older.",
              [](O& o) -> double& { return o.max_age_s; })
      .number("fusion.fix_information_scale", "", 0, 1e6,
              "Multiplies the information of each fallback PoseFix that reaches the estimator. "
              "The fix's own information says how accurate one fix is (what other sensors gate "
              "on); consecutive WiFi fixes share the errors of one AP map, so n of them are "
              "worth far fewer than n independent ones to the estimator. degeneracy and all "
              "modes.",
              [](O& o) -> double& { return o.fix_information_scale; });
  return b;
}

}  // namespace

void FusionPolicy::add_schema(Schema& s) { binding().add_to(s); }

FusionPolicy::FusionPolicy(const Config& run, const std::set<std::string>& sensors,
                           std::vector<std::string>& errors) {
  const FusionOptions o = binding().read(run);
  degeneracy_ = o.mode == "degeneracy";
  tight_ = o.mode == "tight";
  const auto where = [&](const std::string& key) { return run.where(key).str() + ": " + key; };
  // In `all` mode the list only scales fixes, so a sensor left out (enabled: false, as in a
  // compare variant without WiFi) is no error there.
  for (const auto& f : o.fallback) {
    if (!sensors.count(f) && (degeneracy_ || tight_))
      errors.push_back(where("fusion.fallback") + ": no sensor instance '" + f + "'");
    fallback_.insert(f);
  }
  threshold_ = o.threshold;
  max_age_s_ = o.max_age_s;
  fix_scale_ = o.fix_information_scale;
  if (!degeneracy_) return;
  if (!o.primary) {
    errors.push_back(where("fusion.mode") + ": degeneracy mode needs fusion.primary (a sensor instance)");
    return;
  }
  primary_ = *o.primary;
  if (!sensors.count(primary_))
    errors.push_back(where("fusion.primary") + ": no sensor instance '" + primary_ + "'");
  if (fallback_.empty()) errors.push_back(where("fusion.fallback") + ": degeneracy mode needs a fallback sensor");
}

void FusionPolicy::on_health(const std::string& instance, const std::vector<HealthReport>& reports) {
  if (!degeneracy_ || instance != primary_ || reports.empty()) return;
  last_t_ = reports.back().t;
  last_value_ = reports.back().min_eigenvalue;
}

bool FusionPolicy::pass(const std::string& instance, Measurement& m) {
  auto* fix = std::get_if<PoseFix>(&m);
  if (!fallback_.count(instance) || !fix) return true;
  if (tight_) {
    ++suppressed_;
    return false;
  }
  const double t = measurement_time(m);
  const bool degenerate = !degeneracy_ || !(last_value_ >= threshold_) || std::abs(t - last_t_) > max_age_s_;
  ++(degenerate ? passed_ : suppressed_);
  if (degenerate) fix->information *= fix_scale_;
  return degenerate;
}

Metrics FusionPolicy::metrics() const {
  if (!active() && fallback_.empty()) return {};
  return {{"fixes_passed", static_cast<double>(passed_)}, {"fixes_suppressed", static_cast<double>(suppressed_)}};
}

}  // namespace wisp
