#pragma once
// metrics.json: the numbers of a run, for scripts and `wisp compare`. Keys are sorted and
// numbers printed round-trip exact, so the same inputs give the same bytes — except
// `runtime_s` and `per_step_ms`, wall times that vary from run to run (the only such fields).
//
//   ate_{rmse,mean,median,std,min,max}_m  null without ground truth (ate_note says why)
//   ate_alignment, ate_scale, matched_poses
//   rpe {delta, unit, alignment, pairs, {rmse,mean,median,std,min,max}_m}  when enabled
//   frames (estimated poses), online_frames, samples, run_name, seed
//   landmarks {count, groundtruth_count, with_groundtruth, position_{rmse,mean,median,max}_m,
//              aligned_position_rmse_m}
//   sensors {instance: {samples, measurements, health {count, min, median}, <plugin metrics>}}
//   estimator {instance, type, <plugin metrics>}, sources / codecs {instance: <plugin metrics>}
//   other {instance: <plugin metrics>}  metrics of instances the plugin list does not name
//   runtime_s, per_step_ms {median, p90, max, mean}
// A plugin metric named like a runtime key (samples, measurements, health, instance, type) is
// shadowed by the runtime's value.
#include <string>

#include "outputs/run_evaluation.hpp"

namespace wisp {

/// The whole document, pretty-printed with a trailing newline.
std::string metrics_json(const RunRecord& record, const RunEvaluation& evaluation);

}  // namespace wisp
