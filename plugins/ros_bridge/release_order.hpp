#pragma once
// When a live source may hand a sample on without breaking time order. Each input (a topic)
// delivers its messages in time order (one publisher, one TCP link), so once every input has
// delivered something at least as new as a held sample, nothing older than it can still come:
// it can go at once. An input that is silent (a slow WiFi scanner, a stopped pose stream) would
// hold everything back, so the wait has a deadline: a sample also goes once the newest message
// heard is `deadline_s` (message time) newer than it. With every input flowing a sample waits
// only for the slowest input's next message; a silent one costs at most the deadline.
// An input whose samples may go out of order anyway (WiFi scans) is waited for but does not
// set the deadline's clock: one scan stamped far ahead (a phone's clock) would otherwise let
// every held frame go at once, and a frame still on its way would then come late.
//
// Header-only and free of ROS so it can be tested with fake streams and a fake clock.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <vector>

namespace wisp::ros1 {

class ReleaseOrder {
 public:
  ReleaseOrder(size_t inputs, double deadline_s)
      : deadline_(deadline_s),
        last_(inputs, -std::numeric_limits<double>::infinity()),
        waiting_(inputs, std::numeric_limits<double>::infinity()),
        active_(inputs, true),
        paces_(inputs, true) {}

  /// Whether input `i` can deliver at all (a topic with a publisher); an inactive one is not
  /// waited for.
  void active(size_t i, bool on) { active_[i] = on; }

  /// Whether input `i`'s stamps advance the deadline's clock (default: yes).
  void paces(size_t i, bool on) { paces_[i] = on; }

  /// Input `i` delivered a message stamped `t`.
  void heard(size_t i, double t) {
    last_[i] = std::max(last_[i], t);
    if (paces_[i]) newest_ = std::max(newest_, t);
  }
  /// Input `i` still holds something stamped `t` that may become a sample later (a colour
  /// image waiting for its depth); nullopt: nothing.
  void waiting(size_t i, std::optional<double> t) {
    waiting_[i] = t ? *t : std::numeric_limits<double>::infinity();
  }
  /// Samples at or before this time can be released.
  double watermark() const {
    double all = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < last_.size(); ++i) {
      if (active_[i]) all = std::min(all, last_[i]);
      all = std::min(all, waiting_[i]);  // already received, whatever its publisher does now
    }
    return std::max(newest_ - deadline_, all);
  }
  /// The newest stamp of the inputs that pace the deadline.
  double newest() const { return newest_; }

 private:
  double deadline_;
  double newest_ = -std::numeric_limits<double>::infinity();
  std::vector<double> last_, waiting_;
  std::vector<bool> active_, paces_;
};

/// Samples held until ReleaseOrder lets them go, released oldest first (ties in arrival order).
template <typename T>
class HeldSamples {
 public:
  /// Holds `item` stamped `t`; false when it is older than something already released (late).
  bool hold(double t, T item) {
    if (t < last_released_) return false;
    held_.emplace(t, std::move(item));
    return true;
  }
  /// Moves every held item stamped at or before `until` to `out`, in time order.
  template <typename Out>
  void release(double until, Out&& out) {
    while (!held_.empty() && held_.begin()->first <= until) {
      last_released_ = held_.begin()->first;
      out(held_.begin()->first, std::move(held_.begin()->second));
      held_.erase(held_.begin());
    }
  }
  template <typename Out>
  void release_all(Out&& out) {
    release(std::numeric_limits<double>::infinity(), out);
  }
  double last_released() const { return last_released_; }
  size_t size() const { return held_.size(); }

 private:
  std::multimap<double, T> held_;
  double last_released_ = -std::numeric_limits<double>::infinity();
};

}  // namespace wisp::ros1
