#include "pair_encoder.hpp"

#include <chrono>

namespace wisp::ros1 {
namespace {

// Encodes into `kept`, whose buffer is reused once the caller has let go of the previous
// frame's copy (so a steady stream allocates nothing here).
Image encode_one(const Codec* codec, const Image& raw, Image& kept, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  Image out = raw;
  if (codec && !raw.empty()) {
    codec->encode_image_into(raw, kept);
    out = kept;
  }
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

PairEncoder::PairEncoder() : worker_([this] { work(); }) {}

PairEncoder::~PairEncoder() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

void PairEncoder::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return pending_ || stopping_; });
    if (stopping_) return;
    const Codec* codec = codec_;
    const Image* input = input_;
    lock.unlock();
    Image out;
    double ms = 0;
    std::exception_ptr error;
    try {
      out = encode_one(codec, *input, color_kept_, ms);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    output_ = std::move(out);
    ms_ = ms;
    error_ = error;
    pending_ = false;
    done_.notify_all();
  }
}

PairEncoder::Encoded PairEncoder::encode(const Codec* color_codec, const Image& color,
                                         const Codec* depth_codec, const Image& depth) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    codec_ = color_codec;
    input_ = &color;
    error_ = nullptr;
    pending_ = true;
  }
  wake_.notify_all();
  Encoded e;
  std::exception_ptr depth_error;
  try {
    e.depth = encode_one(depth_codec, depth, depth_kept_, e.depth_ms);
  } catch (...) {
    depth_error = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !pending_; });  // `color` must outlive the worker's use
  if (error_) std::rethrow_exception(error_);
  if (depth_error) std::rethrow_exception(depth_error);
  e.color = std::move(output_);
  e.color_ms = ms_;
  return e;
}

}  // namespace wisp::ros1
