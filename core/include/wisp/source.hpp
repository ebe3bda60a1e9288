#pragma once
// Source plugins yield samples (sensor data and ground truth) in time order.
#include <optional>
#include <string>
#include <vector>

#include "wisp/estimate.hpp"
#include "wisp/plugin.hpp"
#include "wisp/sample.hpp"

namespace wisp {

/// A stretch of time a source marks for the plots, e.g. {88.2, 121.5, "dark"}.
struct MarkedSpan {
  double from_s = 0, to_s = 0;
  std::string label;
};

class Source : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::kSource; }
  /// The streams this source yields; names must be unique across the sources of a run.
  virtual std::vector<StreamInfo> streams() const = 0;
  /// The next sample, with a time not earlier than the previous one's; nullopt at the end.
  /// Malformed input is a DataError naming the file and line. A live() source may yield a
  /// measurement that arrived late (older than the previous sample): the runtime passes it
  /// on and counts it (`late_samples` in metrics.json); from a file that is a DataError.
  virtual std::optional<Sample> next() = 0;
  /// Total number of samples when known in advance (for progress and ETA).
  virtual std::optional<size_t> size_hint() const { return std::nullopt; }
  /// Ground-truth landmark (access point, beacon) positions when the source knows them.
  virtual std::vector<LandmarkEstimate> groundtruth_landmarks() const { return {}; }
  /// Whether this source is live (a network stream that cannot be read again). A sample of a
  /// live source that its codec cannot decode is dropped and counted (`frames_undecodable`)
  /// and the run goes on; in a file (not live) it is a DataError that stops the run.
  virtual bool live() const { return false; }
  /// Stretches of the run worth marking in its plots (a simulator's dark or featureless
  /// stretch, an occlusion), known once the source is exhausted.
  virtual std::vector<MarkedSpan> marked_spans() const { return {}; }
};

/// A source that reads or computes all its samples up front (dataset files, a simulated
/// sequence): append them in time order to `samples_` in the constructor; next() and
/// size_hint() hand them out.
class PrecomputedSource : public Source {
 public:
  std::optional<Sample> next() override {
    if (next_ >= samples_.size()) return std::nullopt;
    return std::move(samples_[next_++]);
  }
  std::optional<size_t> size_hint() const override { return samples_.size(); }

 protected:
  std::vector<Sample> samples_;

 private:
  size_t next_ = 0;
};

}  // namespace wisp
