// Every codec's encode_into()/decode_into() with buffers kept across frames: the same bytes as
// encode(), pixels bit-exact (JPEG: the same pixels as decode()), the kept storage reused
// (same address) once it is big enough, a buffer someone else still holds never overwritten,
// and frames of different sizes and formats through the same kept image.
#include <gtest/gtest.h>

#include <random>

#include "codec_test_support.hpp"
#include "wisp/error.hpp"

namespace wisp::test {
namespace {

struct Case {
  const char* plugin;
  const char* yaml;
  bool depth;   // codes kDepth16 (else 8-bit colour and grey)
  bool lossy;
};

const Case kCases[] = {
    {"codec_rvl", "", true, false},
    {"codec_rvl", "framing: ros", true, false},
    {"codec_rvl", "kernel: scalar", true, false},
    {"codec_rvl", "invalid_value: 65535", true, false},
    {"codec_zstd", "", true, false},
    {"codec_zstd", "predictor: left", true, false},
    {"codec_zstd", "predictor: none", false, false},
    {"codec_zstd", "", false, false},
    {"codec_png", "", true, false},
    {"codec_png", "", false, false},
    {"codec_png", "format: jpeg", false, true},
};

Image colour_image(int w, int h, PixelFormat f, uint32_t seed) {
  std::mt19937 rng(seed);
  Image img;
  img.width = w;
  img.height = h;
  img.format = f;
  auto bytes = std::make_shared<std::vector<uint8_t>>(img.raw_size());
  for (size_t i = 0; i < bytes->size(); ++i)  // smooth with noise: JPEG-like content
    (*bytes)[i] = static_cast<uint8_t>((i / 7) % 200 + rng() % 16);
  img.data = bytes;
  return img;
}

/// Frames of changing sizes (and, for colour, formats), then several of one size.
std::vector<Image> frames_for(const Case& c) {
  std::vector<Image> out;
  if (c.depth) {
    const auto real = real_depth_frames(true);
    auto png = make_codec("codec_png");
    for (size_t i = 0; i < real.size() && i < 6; ++i)
      out.push_back(png->decode(read_encoded_file(real[i], "png")));
    for (const auto& [name, px] : synthetic_depth(50 * 40, 3))
      out.push_back(depth_image(50, 40, px, 0.0002));
    for (const auto& [name, px] : synthetic_depth(64 * 48, 4))
      out.push_back(depth_image(64, 48, px));
  } else {
    out.push_back(colour_image(64, 48, PixelFormat::kRgb8, 1));
    out.push_back(colour_image(96, 40, PixelFormat::kBgr8, 2));
    out.push_back(colour_image(33, 17, PixelFormat::kGray8, 3));
    for (uint32_t s = 0; s < 4; ++s)
      out.push_back(colour_image(64, 48, PixelFormat::kRgb8, 10 + s));
  }
  return out;
}

TEST(CodecReuse, IntoKeptBuffersGivesTheSameBytesAndBitExactPixels) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.plugin) + " {" + c.yaml + "}");
    auto codec = make_codec(c.plugin, c.yaml);
    std::vector<uint8_t> bytes;
    Image dec;
    for (const Image& raw : frames_for(c)) {
      const Image fresh = codec->encode(raw);
      codec->encode_into(raw, bytes);
      ASSERT_EQ(bytes, *fresh.data);
      Image enc = raw;
      enc.encoding = codec->encoding();
      enc.data = std::make_shared<std::vector<uint8_t>>(bytes);
      codec->decode_into(enc, dec);
      EXPECT_TRUE(dec.encoding.empty());
      EXPECT_EQ(dec.width, raw.width);
      EXPECT_EQ(dec.height, raw.height);
      EXPECT_EQ(dec.format, raw.format);
      EXPECT_DOUBLE_EQ(dec.depth_unit_m, raw.depth_unit_m);
      if (c.lossy)
        EXPECT_EQ(*dec.data, *codec->decode(fresh).data);
      else
        EXPECT_EQ(*dec.data, *raw.data);
    }
  }
}

TEST(CodecReuse, KeptStorageIsReusedInPlaceOnceBigEnough) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.plugin) + " {" + c.yaml + "}");
    auto codec = make_codec(c.plugin, c.yaml);
    const auto frames = frames_for(c);
    const Image& raw = frames.back();  // one size, coded repeatedly
    Image enc, dec;
    codec->encode_image_into(raw, enc);
    codec->decode_into(enc, dec);
    const uint8_t* enc_at = enc.data->data();
    const std::vector<uint8_t>* dec_buffer = dec.data.get();
    const uint8_t* dec_at = dec.data->data();
    for (int i = 0; i < 5; ++i) {
      codec->encode_image_into(raw, enc);
      codec->decode_into(enc, dec);
      EXPECT_EQ(enc.data->data(), enc_at) << "frame " << i;
      EXPECT_EQ(dec.data.get(), dec_buffer) << "frame " << i;
      EXPECT_EQ(dec.data->data(), dec_at) << "frame " << i;
      if (!c.lossy) EXPECT_EQ(*dec.data, *raw.data);
    }
    EXPECT_EQ(enc.encoding, codec->encoding());
  }
}

TEST(CodecReuse, ABufferSomeoneStillHoldsIsNeverOverwritten) {
  auto codec = make_codec("codec_rvl");
  const auto frames = frames_for(kCases[0]);
  ASSERT_GE(frames.size(), 2u);
  Image dec;
  codec->decode_into(codec->encode(frames[0]), dec);
  const Image held = dec;  // a sensor keeps the frame (shares the pixels)
  codec->decode_into(codec->encode(frames[1]), dec);
  EXPECT_NE(dec.data.get(), held.data.get());
  EXPECT_EQ(*held.data, *frames[0].data);
  EXPECT_EQ(*dec.data, *frames[1].data);
}

TEST(CodecReuse, ACorruptStreamIntoAKeptImageIsADataErrorAndSparesHeldPixels) {
  for (const Case& c : kCases) {
    if (c.lossy) continue;  // libjpeg decodes a truncated file with a warning, grey-filled
    SCOPED_TRACE(std::string(c.plugin) + " {" + c.yaml + "}");
    auto codec = make_codec(c.plugin, c.yaml);
    const Image raw = frames_for(c).back();
    Image dec;
    codec->decode_into(codec->encode(raw), dec);
    const Image held = dec;
    const std::vector<uint8_t> before = *held.data;
    Image enc = codec->encode(raw);
    std::vector<uint8_t> cut(enc.data->begin(), enc.data->begin() + enc.data->size() / 3);
    enc.data = std::make_shared<std::vector<uint8_t>>(cut);
    EXPECT_THROW(codec->decode_into(enc, dec), DataError);
    EXPECT_EQ(*held.data, before);
  }
}

}  // namespace
}  // namespace wisp::test
