#include "wisp/live_stages.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>

namespace wisp::live_stages {
namespace {

// Enough for the samples in flight between a bridge and a publisher (a second at 30 fps and
// then some); the oldest slot is reused when a new time arrives.
constexpr int kSlots = 128;

struct Slot {
  double t = 0;
  bool used = false;
  Stamps stamps{};
};

std::atomic<bool> g_enabled{false};
std::mutex g_mutex;
std::array<Slot, kSlots> g_slots;
int g_next = 0;

Slot* find(double t) {
  for (Slot& s : g_slots)
    if (s.used && s.t == t) return &s;
  return nullptr;
}

}  // namespace

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void set_enabled(bool on) { g_enabled = on; }
bool enabled() { return g_enabled; }

void mark(double t, Stage stage, double value) {
  if (!g_enabled || stage < 0 || stage >= kCount) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  Slot* s = find(t);
  if (!s) {
    s = &g_slots[g_next];
    g_next = (g_next + 1) % kSlots;
    *s = Slot{t, true, {}};
  }
  double& v = s->stamps[stage];
  v = stage == kReceived ? std::max(v, value) : value;
}

std::optional<Stamps> take(double t) {
  if (!g_enabled) return std::nullopt;
  std::lock_guard<std::mutex> lock(g_mutex);
  Slot* s = find(t);
  if (!s) return std::nullopt;
  s->used = false;
  return s->stamps;
}

}  // namespace wisp::live_stages
