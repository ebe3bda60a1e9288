#pragma once
// Encodes the colour and the depth image of one RGB-D frame at the same time: colour on a
// worker thread, depth on the caller's, so a frame costs the slower of the two encodes rather
// than their sum (JPEG q90 and RVL of 640x480 take about as long each). Used by `wisp stream`
// and bench_ros_link.
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "wisp/codec.hpp"
#include "wisp/image.hpp"

namespace wisp::ros1 {

class PairEncoder {
 public:
  PairEncoder();
  ~PairEncoder();
  PairEncoder(const PairEncoder&) = delete;
  PairEncoder& operator=(const PairEncoder&) = delete;

  struct Encoded {
    Image color, depth;
    double color_ms = 0, depth_ms = 0;  ///< wall time of each encode
  };
  /// Encodes `color` with `color_codec` and `depth` with `depth_codec` concurrently; a null
  /// codec or an empty image passes the image through unchanged. An encode's exception is
  /// rethrown here (the colour's first). The encoded images share buffers this encoder keeps:
  /// drop them before the next call and it reuses them (no allocation a frame); kept longer,
  /// they stay unchanged and the next frame gets new buffers.
  Encoded encode(const Codec* color_codec, const Image& color, const Codec* depth_codec,
                 const Image& depth);

 private:
  void work();

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const Codec* codec_ = nullptr;
  const Image* input_ = nullptr;
  Image output_;
  Image color_kept_, depth_kept_;  // encoded into again and again
  double ms_ = 0;
  std::exception_ptr error_;
  bool pending_ = false, stopping_ = false;
  std::thread worker_;
};

}  // namespace wisp::ros1
