#include "ranging_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::ranging {
namespace {

using O = RangingOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .number("sigma_m", "m", 1e-6, 1e3, "Standard deviation of one range.",
              [](O& o) -> double& { return o.sigma_m; })
      .number("min_range_m", "m", 0, 1e6, "Shorter readings are dropped.",
              [](O& o) -> double& { return o.min_range_m; })
      .number("max_range_m", "m", 0, 1e12, "Longer readings are dropped.",
              [](O& o) -> double& { return o.max_range_m; });
  return b;
}

}  // namespace

Schema ranging_schema() { return binding().schema(); }

RangingOptions read_ranging_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::ranging
