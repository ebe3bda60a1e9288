#pragma once
// roscpp registers a node's publications and subscriptions with the master once, when they are
// made, and never again, so a master that restarts has forgotten every running node: nodes that
// start afterwards cannot find them. Connections made before the restart go peer to peer and
// keep working without the master. The watchdog asks the master every period whether it still
// knows this node and, when it does not, registers the node's topics again (read from the
// node's own slave API, so it covers every publisher and subscriber of the process).
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>

namespace wisp::ros1 {

class MasterWatchdog {
 public:
  /// Starts watching (the process's node must be started: ensure_node()).
  explicit MasterWatchdog(double period_s = 0.5);
  /// Stops and joins the watching thread.
  ~MasterWatchdog();
  MasterWatchdog(const MasterWatchdog&) = delete;
  MasterWatchdog& operator=(const MasterWatchdog&) = delete;

  /// How many times the master had forgotten this node and its topics were registered again.
  size_t reregistrations() const { return reregistrations_; }

 private:
  void watch();
  void check_once();

  double period_s_;
  std::atomic<size_t> reregistrations_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace wisp::ros1
