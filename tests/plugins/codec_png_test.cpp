// codec_png: PNG levels round-trip bit-exact (depth, grey, RGB, BGR), real depth PNGs decode
// and re-encode exactly, JPEG is for colour only, corrupt files are DataErrors with an offset.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "codec_test_support.hpp"
#include "wisp/error.hpp"

namespace wisp::test {
namespace {

Image colour_image(int w, int h, PixelFormat f, uint32_t seed) {
  std::mt19937 rng(seed);
  Image img;
  img.width = w;
  img.height = h;
  img.format = f;
  auto bytes = std::make_shared<std::vector<uint8_t>>(img.raw_size());
  for (size_t i = 0; i < bytes->size(); ++i)  // smooth gradient plus a little noise
    (*bytes)[i] = static_cast<uint8_t>((i % (w * 3)) / 4 + (i / (w * 3)) + rng() % 4);
  img.data = bytes;
  return img;
}

TEST(CodecPng, EveryLevelRoundTripsDepthBitExact) {
  for (const auto& [name, px] : synthetic_depth(40 * 30, 5))
    for (int level : {0, 1, 6, 9}) {
      auto codec = make_codec("codec_png", "level: " + std::to_string(level));
      const Image enc = codec->encode(depth_image(40, 30, px));
      EXPECT_EQ(enc.encoding, "png");
      EXPECT_EQ(pixels_of(codec->decode(enc)), px) << name << " level " << level;
    }
}

TEST(CodecPng, InvalidValueIsSwappedAndRecordedInTheFile) {
  auto codec = make_codec("codec_png", "invalid_value: 65535\nstrategy: rle");
  const std::vector<uint16_t> px = {65535, 0, 1200, 65535, 1201, 0};
  const Image enc = codec->encode(depth_image(3, 2, px));
  // A decoder configured otherwise still gets the original values: the file says.
  EXPECT_EQ(pixels_of(make_codec("codec_png")->decode(enc)), px);
}

TEST(CodecPng, ColourAndGreyRoundTripBitExact) {
  auto codec = make_codec("codec_png", "level: 3");
  for (PixelFormat f : {PixelFormat::kGray8, PixelFormat::kRgb8, PixelFormat::kBgr8}) {
    const Image raw = colour_image(33, 17, f, 2);
    const Image dec = codec->decode(codec->encode(raw));
    EXPECT_EQ(dec.format, f);
    EXPECT_EQ(*dec.data, *raw.data) << static_cast<int>(f);
  }
}

TEST(CodecPng, RealDepthPngsDecodeAndReencodeExactly) {
  auto frames = real_depth_frames();
  if (frames.empty()) GTEST_SKIP() << "no depth frames under " << WISP_DATA_DIR << "/rgbd";
  auto codec = make_codec("codec_png");
  for (size_t i = 0; i < frames.size(); i += 25) {
    const Image raw = codec->decode(read_encoded_file(frames[i], "png"));
    ASSERT_EQ(raw.format, PixelFormat::kDepth16);
    ASSERT_EQ(raw.width, 640);
    ASSERT_EQ(raw.height, 480);
    EXPECT_EQ(*codec->decode(codec->encode(raw)).data, *raw.data) << frames[i];
  }
}

TEST(CodecPng, JpegIsLossyColourWithTheConfiguredQuality) {
  const Image raw = colour_image(64, 48, PixelFormat::kRgb8, 9);
  size_t previous = 0;
  for (int q : {30, 90}) {
    auto codec = make_codec("codec_png", "format: jpeg\nquality: " + std::to_string(q));
    const Image enc = codec->encode(raw);
    EXPECT_EQ(enc.encoding, "jpeg");
    EXPECT_GT(enc.data->size(), previous);  // higher quality, more bytes
    previous = enc.data->size();
    const Image dec = codec->decode(enc);
    ASSERT_EQ(dec.data->size(), raw.data->size());
    double se = 0;
    for (size_t i = 0; i < raw.data->size(); ++i)
      se += std::pow(double((*dec.data)[i]) - (*raw.data)[i], 2);
    const double psnr = 10 * std::log10(255.0 * 255.0 / (se / raw.data->size()));
    EXPECT_GT(psnr, q == 90 ? 30 : 25) << q;
  }
}

TEST(CodecPng, JpegForDepthIsAConfigErrorNamingTheKey) {
  auto codec = make_codec("codec_png", "format: jpeg");
  try {
    codec->encode(depth_image(2, 1, {1, 2}));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("format"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_codec("codec_png", "format: jpeg\ninvalid_value: 65535"), ConfigError);
}

TEST(CodecPng, CorruptAndTruncatedFilesAreDataErrorsWithAnOffset) {
  auto png = make_codec("codec_png");
  auto jpeg = make_codec("codec_png", "format: jpeg");
  std::vector<uint16_t> px(30 * 20);
  for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint16_t>(i * 91);
  const std::vector<uint8_t> p = *png->encode(depth_image(30, 20, px)).data;
  const std::vector<uint8_t> j = *jpeg->encode(colour_image(30, 20, PixelFormat::kRgb8, 1)).data;
  std::mt19937 rng(4);
  for (int iter = 0; iter < 600; ++iter) {
    const bool is_png = iter % 2 == 0;
    std::vector<uint8_t> c = is_png ? p : j;
    if (iter % 3 == 0)
      c.resize(rng() % c.size());
    else
      for (int e = 0; e < 3; ++e) c[rng() % c.size()] = static_cast<uint8_t>(rng());
    try {
      Image in = encoded_bytes(c, is_png ? "png" : "jpeg");
      in.format = is_png ? PixelFormat::kDepth16 : PixelFormat::kRgb8;
      const Image out = (is_png ? *png : *jpeg).decode(in);
      ASSERT_EQ(out.data->size(), out.raw_size());
    } catch (const DataError& e) {
      ASSERT_NE(std::string(e.what()).find("byte offset"), std::string::npos) << e.what();
    }
  }
  try {
    png->decode(encoded_bytes(std::vector<uint8_t>(p.begin(), p.begin() + 60), "png"));
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("at byte offset"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wisp::test
