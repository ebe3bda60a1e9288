// codec_rvl: exact RVL bytes, both framings, bit-exact round trips on real and worst-case
// frames, and a hardened decoder (corrupt or truncated streams are DataErrors with an offset).
#include <gtest/gtest.h>

#include <cstring>
#include <iostream>
#include <memory>
#include <random>

#include "codec_test_support.hpp"
#include "wisp/error.hpp"

namespace wisp::test {
namespace {

std::vector<uint8_t> bytes_of(const Image& img) { return *img.data; }

// 1x5 image {0, 0, 5, 7, 0}, worked by hand: zeros 2 -> 2; values 2 -> 2; 5 (delta 5,
// zigzag 10 = 0b1010) -> A 1; 7 (delta 2, zigzag 4) -> 4; zeros 1 -> 1; values 0 -> 0; one
// padding nibble. Word 0x22A14100, little-endian.
TEST(CodecRvl, HandWorkedImageGivesTheExactRosBytes) {
  auto codec = make_codec("codec_rvl", "framing: ros");
  const Image enc = codec->encode(depth_image(5, 1, {0, 0, 5, 7, 0}));
  const std::vector<uint8_t> expected = {
      0, 0, 0, 0,  0, 0, 0, 0,  0, 0, 0, 0,  // format INV_DEPTH, depthParam {0, 0}
      5, 0, 0, 0,  1, 0, 0, 0,               // cols, rows
      0x00, 0x41, 0xA1, 0x22};
  EXPECT_EQ(bytes_of(enc), expected);
  EXPECT_EQ(enc.encoding, "rvl");
  EXPECT_EQ(pixels_of(codec->decode(enc)), (std::vector<uint16_t>{0, 0, 5, 7, 0}));
}

// {1000}: zeros 0; values 1; zigzag 2000 = 0b11'111'010'000 -> 8 A F 3. Negative deltas: {3, 1}
// has zigzag 6 then 3.
TEST(CodecRvl, LongChainsAndNegativeDeltasGiveTheExactBytes) {
  auto codec = make_codec("codec_rvl", "framing: ros");
  std::vector<uint8_t> a = bytes_of(codec->encode(depth_image(1, 1, {1000})));
  EXPECT_EQ(std::vector<uint8_t>(a.begin() + 20, a.end()),
            (std::vector<uint8_t>{0x00, 0xF3, 0x8A, 0x01}));
  std::vector<uint8_t> b = bytes_of(codec->encode(depth_image(2, 1, {3, 1})));
  EXPECT_EQ(std::vector<uint8_t>(b.begin() + 20, b.end()),
            (std::vector<uint8_t>{0x00, 0x00, 0x63, 0x02}));
}

TEST(CodecRvl, WispFramingCarriesSizeUnitAndInvalidValue) {
  auto codec = make_codec("codec_rvl", "invalid_value: 65535");
  const Image enc = codec->encode(depth_image(3, 2, {65535, 0, 7, 7, 65535, 9}, 0.0002));
  const std::vector<uint8_t>& b = *enc.data;
  ASSERT_GE(b.size(), 32u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "WRVL");
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(b[6] | b[7] << 8, 65535);
  EXPECT_EQ(b[8], 3);
  EXPECT_EQ(b[12], 2);
  EXPECT_EQ(b[24] | b[25] << 8, static_cast<int>(b.size() - 32));
  // The decoder needs no configuration: the framing says everything.
  auto plain = make_codec("codec_rvl");
  Image e2 = enc;
  e2.depth_unit_m = 1;
  const Image dec = plain->decode(e2);
  EXPECT_EQ(pixels_of(dec), (std::vector<uint16_t>{65535, 0, 7, 7, 65535, 9}));
  EXPECT_DOUBLE_EQ(dec.depth_unit_m, 0.0002);
}

TEST(CodecRvl, RosFramingWithAnInvalidValueIsAConfigErrorNamingTheKey) {
  try {
    make_codec("codec_rvl", "framing: ros\ninvalid_value: 65535");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid_value"), std::string::npos) << e.what();
  }
}

TEST(CodecRvl, WorstCaseImagesRoundTripBitExactWithinThreeBytesAPixel) {
  const int w = 64, h = 48;
  for (const char* cfg : {"", "framing: ros", "invalid_value: 65535", "invalid_value: 1",
                          "kernel: scalar", "kernel: scalar\ninvalid_value: 65535"}) {
    auto codec = make_codec("codec_rvl", cfg);
    for (const auto& [name, px] : synthetic_depth(static_cast<size_t>(w) * h, 7)) {
      const Image enc = codec->encode(depth_image(w, h, px));
      EXPECT_LE(enc.data->size(), 3u * w * h + 32) << name << " [" << cfg << "]";
      EXPECT_EQ(pixels_of(codec->decode(enc)), px) << name << " [" << cfg << "]";
    }
  }
}

TEST(CodecRvl, TinyAndOddSizesRoundTrip) {
  auto codec = make_codec("codec_rvl", "invalid_value: 65535");
  std::mt19937 rng(3);
  for (int n = 1; n <= 40; ++n) {
    std::vector<uint16_t> px(n);
    for (auto& p : px) p = rng() % 4 == 0 ? 65535 : rng() % 3 == 0 ? 0 : rng() % 50000;
    EXPECT_EQ(pixels_of(codec->decode(codec->encode(depth_image(n, 1, px)))), px) << n;
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Every real frame, both framings and both invalid markers, bit-exact, and the two kernels give
// the same bytes. The frames in shared/data mark missing depth with 0 (10% of their pixels;
// only 4 of the 600 7-Scenes frames hold any 65535, 108 pixels in all), so with
// `invalid_value: 65535` the encoder leaves them unswapped and keeps RVL's zero runs: the ratio
// bar holds with either setting. Both medians are printed.
TEST(CodecRvl, EveryRealDepthFrameRoundTripsBitExactAndSevenScenesCompresses) {
  const auto frames = real_depth_frames();
  if (frames.empty()) GTEST_SKIP() << "no depth frames under " << WISP_DATA_DIR << "/rgbd";
  auto png = make_codec("codec_png");
  auto rvl_max = make_codec("codec_rvl", "invalid_value: 65535");
  auto rvl_zero = make_codec("codec_rvl");
  auto rvl_ros = make_codec("codec_rvl", "framing: ros");
  auto rvl_scalar = make_codec("codec_rvl", "invalid_value: 65535\nkernel: scalar");
  std::vector<double> ratio_max, ratio_zero;
  for (size_t i = 0; i < frames.size(); ++i) {
    const Image raw = png->decode(read_encoded_file(frames[i], "png"));
    ASSERT_EQ(raw.format, PixelFormat::kDepth16) << frames[i];
    const Image a = rvl_max->encode(raw), b = rvl_zero->encode(raw);
    ASSERT_EQ(*rvl_max->decode(a).data, *raw.data) << frames[i];
    ASSERT_EQ(*rvl_zero->decode(b).data, *raw.data) << frames[i];
    const Image c = rvl_scalar->encode(raw);
    ASSERT_EQ(*c.data, *a.data) << frames[i] << ": the kernels disagree";
    ASSERT_EQ(*rvl_scalar->decode(a).data, *raw.data) << frames[i];
    if (i % 10 == 0) ASSERT_EQ(*rvl_ros->decode(rvl_ros->encode(raw)).data, *raw.data);
    if (frames[i].find("7scenes") == std::string::npos) continue;
    ratio_max.push_back(static_cast<double>(raw.raw_size()) / a.data->size());
    ratio_zero.push_back(static_cast<double>(raw.raw_size()) / b.data->size());
  }
  if (ratio_max.empty()) return;
  std::cout << "RVL median ratio on " << ratio_max.size()
            << " 7-Scenes frames: invalid_value 65535 " << median(ratio_max)
            << ", invalid_value 0 " << median(ratio_zero) << "\n";
  EXPECT_GE(median(ratio_max), 3.5);
  EXPECT_GE(median(ratio_zero), 3.5);
}

// invalid_value 65535 on a frame with more zeros than 65535s: no swap, flag bit 1 set, the
// payload is plain RVL; with more 65535s than zeros: swapped, flag clear. Both bit-exact, and a
// stream without the flag (as written before it existed) still decodes with the swap.
TEST(CodecRvl, InvalidValueIsSwappedOnlyWhenItPaysOffAndTheFlagSaysSo) {
  auto max = make_codec("codec_rvl", "invalid_value: 65535");
  auto zero = make_codec("codec_rvl");
  std::vector<uint16_t> holes_zero(64 * 8), holes_max(64 * 8);
  for (size_t i = 0; i < holes_zero.size(); ++i) {
    const uint16_t d = static_cast<uint16_t>(900 + i % 64);
    holes_zero[i] = i % 64 < 20 ? 0 : i == 100 ? 65535 : d;
    holes_max[i] = i % 64 < 20 ? 65535 : i == 100 ? 0 : d;
  }
  const Image a = max->encode(depth_image(64, 8, holes_zero));
  const Image plain = zero->encode(depth_image(64, 8, holes_zero));
  EXPECT_EQ((*a.data)[5], 2) << "flags: swap skipped";
  EXPECT_EQ((*a.data)[6] | (*a.data)[7] << 8, 65535);
  EXPECT_EQ(std::vector<uint8_t>(a.data->begin() + 32, a.data->end()),
            std::vector<uint8_t>(plain.data->begin() + 32, plain.data->end()));
  EXPECT_EQ(pixels_of(zero->decode(a)), holes_zero);

  const Image b = max->encode(depth_image(64, 8, holes_max));
  EXPECT_EQ((*b.data)[5], 0) << "flags: swapped";
  EXPECT_EQ(b.data->size(), a.data->size()) << "the swap mirrors the zero-marked frame";
  EXPECT_EQ(pixels_of(zero->decode(b)), holes_max);
  // Without the swap the 65535 holes cost long deltas.
  EXPECT_LT(b.data->size(), zero->encode(depth_image(64, 8, holes_max)).data->size());
}

// The scalar and SSE4.1 kernels: the same bytes for every worst case, the same pixels, and the
// same errors (message and byte offset) for corrupt and truncated streams.
TEST(CodecRvl, ScalarAndSseKernelsAgreeOnBytesPixelsAndErrors) {
  std::unique_ptr<PluginHandle<Codec>> sse;
  try {
    sse = std::make_unique<PluginHandle<Codec>>(make_codec("codec_rvl", "kernel: sse4.1"));
  } catch (const ConfigError& e) {
    GTEST_SKIP() << e.what();
  }
  auto scalar = make_codec("codec_rvl", "kernel: scalar");
  std::mt19937 rng(5);
  for (int w : {1, 7, 16, 17, 64, 301}) {
    for (const auto& [name, px] : synthetic_depth(static_cast<size_t>(w) * 5, 9)) {
      const Image a = scalar->encode(depth_image(w, 5, px)), b = (*sse)->encode(depth_image(w, 5, px));
      ASSERT_EQ(*a.data, *b.data) << name << " " << w;
      ASSERT_EQ(pixels_of((*sse)->decode(a)), px) << name << " " << w;
    }
  }
  // Smooth depth with holes and jumps, then random edits of its stream.
  std::vector<uint16_t> px(61 * 23);
  for (size_t i = 0; i < px.size(); ++i)
    px[i] = (i / 5) % 7 == 0 ? 0 : static_cast<uint16_t>(1500 + (i % 61) * 2 + rng() % 5 +
                                                          ((i / 61) % 9 == 0 ? 3000 : 0));
  auto ros_scalar = make_codec("codec_rvl", "framing: ros\nkernel: scalar");
  auto ros_sse = make_codec("codec_rvl", "framing: ros\nkernel: sse4.1");
  const std::vector<uint8_t> good = bytes_of(ros_scalar->encode(depth_image(61, 23, px)));
  ASSERT_EQ(good, bytes_of(ros_sse->encode(depth_image(61, 23, px))));
  auto outcome = [](const Codec& c, const std::vector<uint8_t>& bytes) {
    try {
      return std::make_pair(std::string(), pixels_of(c.decode(encoded_bytes(bytes, "rvl"))));
    } catch (const DataError& e) {
      return std::make_pair(std::string(e.what()), std::vector<uint16_t>());
    }
  };
  size_t errors = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    std::vector<uint8_t> c = good;
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits; ++e) {
      const size_t at = 20 + rng() % (c.size() - 20);
      switch (rng() % 4) {
        case 0: c[at] ^= static_cast<uint8_t>(1u << (rng() % 8)); break;
        case 1: c[at] = static_cast<uint8_t>(rng()); break;
        case 2: c.resize(at); break;
        default: c.insert(c.begin() + static_cast<long>(at), static_cast<uint8_t>(rng())); break;
      }
      if (c.size() <= 20) break;
    }
    const auto x = outcome(*ros_scalar, c), y = outcome(*ros_sse, c);
    ASSERT_EQ(x.first, y.first) << "edit " << iter;
    ASSERT_EQ(x.second, y.second) << "edit " << iter;
    errors += !x.first.empty();
  }
  EXPECT_GT(errors, 1000u);
}

void expect_data_error_with_offset(const Codec& codec, const std::vector<uint8_t>& bytes,
                                   const std::string& needle = "") {
  try {
    codec.decode(encoded_bytes(bytes, "rvl"));
    ADD_FAILURE() << "expected a DataError" << (needle.empty() ? "" : " about " + needle);
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("byte offset"), std::string::npos) << what;
    if (!needle.empty()) EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(CodecRvl, TruncatedStreamsAreDataErrorsWithTheOffset) {
  for (const char* cfg : {"framing: ros", ""}) {
    auto codec = make_codec("codec_rvl", cfg);
    std::vector<uint16_t> px(200);
    for (size_t i = 0; i < px.size(); ++i) px[i] = i % 17 < 3 ? 0 : static_cast<uint16_t>(i * 37);
    const std::vector<uint8_t> full = bytes_of(codec->encode(depth_image(20, 10, px)));
    for (size_t n = 0; n < full.size(); ++n)
      expect_data_error_with_offset(*codec,
                                    std::vector<uint8_t>(full.begin(), full.begin() + n));
  }
}

TEST(CodecRvl, CorruptStreamsNameWhatIsWrongAndWhere) {
  auto ros = make_codec("codec_rvl", "framing: ros");
  std::vector<uint8_t> b = bytes_of(ros->encode(depth_image(5, 1, {0, 0, 5, 7, 0})));
  // A zero run of 7 (nibble 7) in a 5-pixel image.
  std::vector<uint8_t> c = b;
  c[23] = 0x72;
  expect_data_error_with_offset(*ros, c, "run of 7 zeros but only 5 pixels left at byte offset 23");
  // Run pair (0, 0).
  c = b;
  c[23] = 0x00;
  c[22] = 0x00;
  expect_data_error_with_offset(*ros, c, "zero length");
  // A header larger than the limit.
  c = b;
  c[15] = 0x7F;
  expect_data_error_with_offset(*ros, c, "pixels");
  // A value chain with no end.
  c = bytes_of(ros->encode(depth_image(1, 1, {1000})));
  c[20] = c[21] = c[22] = 0xFF;
  c[23] = 0x01;
  expect_data_error_with_offset(*ros, c);
  // wisp framing: a flipped payload bit is caught by the CRC.
  auto wisp = make_codec("codec_rvl");
  c = bytes_of(wisp->encode(depth_image(5, 1, {0, 0, 5, 7, 0})));
  c.back() ^= 0x10;
  expect_data_error_with_offset(*wisp, c, "CRC-32 mismatch");
  // Trailing garbage.
  c = b;
  c.insert(c.end(), {1, 2, 3, 4});
  expect_data_error_with_offset(*ros, c, "after the end");
}

TEST(CodecRvl, RandomCorruptionNeverCrashes) {
  auto ros = make_codec("codec_rvl", "framing: ros");
  auto wisp = make_codec("codec_rvl", "invalid_value: 65535");
  std::mt19937 rng(11);
  std::vector<uint16_t> px(32 * 24);
  for (size_t i = 0; i < px.size(); ++i)
    px[i] = (i / 7) % 5 == 0 ? 0 : static_cast<uint16_t>(800 + (i % 32) * 3 + (rng() % 9));
  const std::vector<uint8_t> ros_bytes = bytes_of(ros->encode(depth_image(32, 24, px)));
  const std::vector<uint8_t> wisp_bytes = bytes_of(wisp->encode(depth_image(32, 24, px)));
  size_t errors = 0, decoded = 0;
  for (int iter = 0; iter < 4000; ++iter) {
    std::vector<uint8_t> c = iter % 4 == 3 ? wisp_bytes : ros_bytes;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % c.size();
      switch (rng() % 4) {
        case 0: c[at] ^= static_cast<uint8_t>(1u << (rng() % 8)); break;
        case 1: c[at] = static_cast<uint8_t>(rng()); break;
        case 2: c.resize(at); break;
        default: c.insert(c.begin() + static_cast<long>(at), static_cast<uint8_t>(rng())); break;
      }
      if (c.empty()) break;
    }
    try {
      Image in = encoded_bytes(c, "rvl");
      in.width = 32;  // as the runtime hands them: a header announcing another size is caught
      in.height = 24;
      const Image out = (iter % 4 == 3 ? *wisp : *ros).decode(in);
      ASSERT_EQ(out.data->size(), out.raw_size());
      ++decoded;
    } catch (const DataError& e) {
      ASSERT_NE(std::string(e.what()).find("byte offset"), std::string::npos) << e.what();
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000u);
  EXPECT_GT(decoded + errors, 3999u);
}

}  // namespace
}  // namespace wisp::test
