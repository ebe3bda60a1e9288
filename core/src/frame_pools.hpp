#pragma once
// Reusable buffers for the images the runtime decodes (shared with bench_alloc_per_frame).
#include <string>
#include <vector>

#include "wisp/image.hpp"

namespace wisp {

// Decoded images go into buffers kept per stream (colour, depth): a slot is decoded into
// again once no sample or sensor holds its pixels any more, so a steady stream allocates
// nothing per frame (a fresh 0.6 MB image a frame costs more in page faults than its decode).
// A sensor that keeps frames (a keyframe) only keeps its slot busy; past kSlots busy ones a
// frame gets a buffer of its own, as before.
class FramePools {
 public:
  /// The image to decode image `which` (1 colour, 2 depth) of a frame of `stream` into.
  Image& slot(const std::string& stream, int which) {
    std::vector<Image>* slots = nullptr;
    for (auto& p : pools_)
      if (p.which == which && p.stream == stream) slots = &p.slots;
    if (!slots) {
      pools_.push_back({stream, which, {}});
      slots = &pools_.back().slots;
      slots->reserve(kSlots);
    }
    for (Image& s : *slots)
      if (!s.data || s.data.use_count() == 1) return s;
    if (slots->size() < kSlots) return slots->emplace_back();
    spare_ = Image{};  // every slot busy: a new buffer for this frame
    return spare_;
  }

 private:
  static constexpr size_t kSlots = 4;
  struct Pool {
    std::string stream;
    int which;
    std::vector<Image> slots;
  };
  std::vector<Pool> pools_;
  Image spare_;
};

}  // namespace wisp
