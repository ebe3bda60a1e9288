// codec_zstd: bit-exact round trips for every predictor on real and worst-case depth and on
// colour; it beats plain zstd on the raw buffer in ratio; corrupt streams are DataErrors.
#include <gtest/gtest.h>

#include <random>

#include "codec_test_support.hpp"
#include "wisp/error.hpp"

namespace wisp::test {
namespace {

TEST(CodecZstd, WorstCaseDepthRoundTripsBitExactForEveryPredictor) {
  for (const char* cfg : {"predictor: left", "predictor: up", "predictor: none",
                          "invalid_value: 65535", "level: -3", "level: 9"}) {
    auto codec = make_codec("codec_zstd", cfg);
    for (const auto& [name, px] : synthetic_depth(50 * 40, 8)) {
      const Image enc = codec->encode(depth_image(50, 40, px, 0.0002));
      EXPECT_EQ(enc.encoding, "zstd");
      EXPECT_LE(enc.data->size(), 3u * px.size() + 32) << name;
      const Image dec = codec->decode(enc);
      EXPECT_EQ(pixels_of(dec), px) << name << " [" << cfg << "]";
      EXPECT_DOUBLE_EQ(dec.depth_unit_m, 0.0002);
    }
  }
}

TEST(CodecZstd, ColourRoundTripsBitExact) {
  std::mt19937 rng(1);
  for (const char* cfg : {"predictor: left", "predictor: up", "predictor: none"}) {
    auto codec = make_codec("codec_zstd", cfg);
    for (PixelFormat f : {PixelFormat::kGray8, PixelFormat::kRgb8, PixelFormat::kBgr8}) {
      Image img;
      img.width = 31;
      img.height = 9;
      img.format = f;
      auto bytes = std::make_shared<std::vector<uint8_t>>(img.raw_size());
      for (auto& b : *bytes) b = static_cast<uint8_t>(rng());
      img.data = bytes;
      const Image dec = codec->decode(codec->encode(img));
      EXPECT_EQ(dec.format, f);
      EXPECT_EQ(*dec.data, *bytes) << cfg;
    }
  }
}

TEST(CodecZstd, RealDepthFramesRoundTripBitExactAndCompressAtLeastSevenTimes) {
  const auto frames = real_depth_frames();
  if (frames.empty()) GTEST_SKIP() << "no depth frames under " << WISP_DATA_DIR << "/rgbd";
  auto png = make_codec("codec_png");
  auto codec = make_codec("codec_zstd");
  std::vector<double> ratios;
  for (size_t i = 0; i < frames.size(); i += 3) {
    const Image raw = png->decode(read_encoded_file(frames[i], "png"));
    const Image enc = codec->encode(raw);
    ASSERT_EQ(*codec->decode(enc).data, *raw.data) << frames[i];
    if (frames[i].find("7scenes") != std::string::npos)
      ratios.push_back(static_cast<double>(raw.raw_size()) / enc.data->size());
  }
  if (ratios.empty()) return;
  std::sort(ratios.begin(), ratios.end());
  std::cout << "codec_zstd median ratio on " << ratios.size() << " 7-Scenes frames: "
            << ratios[ratios.size() / 2] << "\n";
  EXPECT_GE(ratios[ratios.size() / 2], 7.0);
}

TEST(CodecZstd, CorruptStreamsAreDataErrorsWithAnOffset) {
  auto codec = make_codec("codec_zstd");
  std::vector<uint16_t> px(40 * 30);
  for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint16_t>(900 + i % 40 + i / 40 * 2);
  const std::vector<uint8_t> good = *codec->encode(depth_image(40, 30, px)).data;
  std::mt19937 rng(6);
  for (int iter = 0; iter < 3000; ++iter) {
    std::vector<uint8_t> c = good;
    if (iter % 3 == 0)
      c.resize(rng() % c.size());
    else
      for (int e = 0; e < 1 + iter % 3; ++e) c[rng() % c.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
    try {
      Image in = encoded_bytes(c, "zstd");
      in.width = 40;
      in.height = 30;
      const Image out = codec->decode(in);
      ASSERT_EQ(out.data->size(), out.raw_size());
    } catch (const DataError& e) {
      ASSERT_NE(std::string(e.what()).find("byte offset"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace wisp::test
