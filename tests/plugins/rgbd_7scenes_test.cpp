// The 7-Scenes reader: streams, intrinsics, depth units and the 65535 no-depth value, ground
// truth, frame ranges, and DataErrors naming the file for missing or malformed images.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "datasets_support.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;
using test::data_error_of;
using test::drain;
using test::make_source;

TEST(Rgbd7Scenes, ReadsFramesIntrinsicsDepthAndGroundTruth) {
  WISP_REQUIRE_DATA(dir, "rgbd/7scenes");
  auto s = make_source("rgbd_7scenes", "path: " + dir + "\nfirst: 10\nlast: 12\n");
  const auto samples = drain(*s.source);
  ASSERT_EQ(samples.size(), 6u);
  EXPECT_EQ(samples[0].stream, "groundtruth");
  EXPECT_NEAR(samples[0].t, 10.0 / 30, 1e-12);
  const RgbdFrame* f = samples[1].as<RgbdFrame>();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->color.width, 640);
  EXPECT_EQ(f->color.height, 480);
  EXPECT_EQ(f->color.format, PixelFormat::kBgr8);
  EXPECT_EQ(f->depth.format, PixelFormat::kDepth16);
  EXPECT_DOUBLE_EQ(f->depth.depth_unit_m, 0.001);
  EXPECT_EQ(f->color.raw_size(), f->color.data->size());
  EXPECT_EQ(f->depth.raw_size(), f->depth.data->size());
  EXPECT_DOUBLE_EQ(f->intrinsics.fx, 585);
  EXPECT_DOUBLE_EQ(f->intrinsics.cy, 240);
  // Depth in millimetres, with 0 or 65535 where there is none.
  const uint16_t* d = reinterpret_cast<const uint16_t*>(f->depth.data->data());
  size_t valid = 0;
  for (size_t i = 0; i < 640 * 480; ++i) valid += d[i] != 0 && d[i] != 65535 && d[i] > 300 && d[i] < 8000;
  EXPECT_GT(valid, 640u * 480 / 2);
  const GroundTruthSample* g = samples[0].as<GroundTruthSample>();
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(g->pose.q.norm(), 1.0, 1e-9);
  EXPECT_EQ(s->streams().size(), 2u);
}

TEST(Rgbd7Scenes, DefaultRangeIsTheWholeFolder) {
  WISP_REQUIRE_DATA(dir, "rgbd/7scenes");
  auto s = make_source("rgbd_7scenes", "path: " + dir + "\ngroundtruth: false\nfirst: 595\n");
  EXPECT_EQ(drain(*s.source).size(), 5u);  // frames 595..599
}

TEST(Rgbd7Scenes, MissingOrBadImagesAreDataErrorsNamingTheFile) {
  WISP_REQUIRE_DATA(dir, "rgbd/7scenes");
  test::TempDir tmp;
  fs::copy_file(dir + "/camera-intrinsics.txt", tmp.file("camera-intrinsics.txt"));
  for (const char* suffix : {"color.jpg", "depth.png", "pose.txt"})
    fs::copy_file(dir + "/frame-000000." + std::string(suffix), tmp.file("frame-000000." + std::string(suffix)));
  // Frame 1: colour only (depth missing). Frame 2: a colour image as depth (wrong type).
  fs::copy_file(dir + "/frame-000001.color.jpg", tmp.file("frame-000001.color.jpg"));
  fs::copy_file(dir + "/frame-000001.pose.txt", tmp.file("frame-000001.pose.txt"));
  auto s = make_source("rgbd_7scenes", "path: " + tmp.str() + "\nlast: 1\n");
  EXPECT_TRUE(s->next() && s->next() && s->next());  // frame 0 and the pose of frame 1
  std::string msg = data_error_of([&] { s->next(); });
  EXPECT_NE(msg.find("frame-000001.depth.png"), std::string::npos) << msg;

  fs::copy_file(dir + "/frame-000002.color.jpg", tmp.file("frame-000002.color.jpg"));
  fs::copy_file(dir + "/frame-000002.color.jpg", tmp.file("frame-000002.depth.png"));
  auto s2 = make_source("rgbd_7scenes", "path: " + tmp.str() + "\nfirst: 2\nlast: 2\ngroundtruth: false\n");
  msg = data_error_of([&] { s2->next(); });
  EXPECT_NE(msg.find("frame-000002.depth.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("16-bit"), std::string::npos) << msg;

  std::ofstream(tmp.file("frame-000003.color.jpg")) << "not a jpeg";
  auto s3 = make_source("rgbd_7scenes", "path: " + tmp.str() + "\nfirst: 3\nlast: 3\ngroundtruth: false\n");
  msg = data_error_of([&] { s3->next(); });
  EXPECT_NE(msg.find("frame-000003.color.jpg"), std::string::npos) << msg;

  msg = data_error_of([&] { make_source("rgbd_7scenes", "path: " + tmp.str() + "/nowhere\n"); });
  EXPECT_NE(msg.find("nowhere"), std::string::npos) << msg;
}

// A pose file whose rotation block is `rotation` (three rows), with a translation and the last row.
std::string pose_text(const std::string& rotation_rows) {
  std::istringstream rows(rotation_rows);
  std::string text, row;
  for (int i = 0; std::getline(rows, row); ++i) text += row + " " + std::to_string(i) + "\n";
  return text + "0 0 0 1\n";
}

TEST(Rgbd7Scenes, APoseWhoseBlockIsNotARotationIsADataErrorNamingTheFile) {
  test::TempDir tmp;
  const std::string cases[] = {
      "2 0 0\n0 2 0\n0 0 2",      // scaled
      "1 0 0\n0 1 0\n0 0 -1",     // a reflection: orthonormal, det -1
      "1 0.1 0\n0 1 0\n0 0 1"};   // sheared
  for (const std::string& rotation : cases) {
    std::ofstream(tmp.file("frame-000000.pose.txt")) << pose_text(rotation);
    auto s = make_source("rgbd_7scenes", "path: " + tmp.str() +
                                             "\nlast: 0\nintrinsics: [585, 585, 320, 240]\n");
    const std::string msg = data_error_of([&] { s->next(); });
    EXPECT_NE(msg.find(tmp.file("frame-000000.pose.txt") + ":1-3: expected a rotation"),
              std::string::npos)
        << rotation << ": " << msg;
  }
  // Rounding in the last digits is what the real files carry: still accepted.
  std::ofstream(tmp.file("frame-000000.pose.txt")) << pose_text("1 0.00001 0\n0 1 0\n0 0 1");
  auto ok = make_source("rgbd_7scenes", "path: " + tmp.str() +
                                            "\nlast: 0\nintrinsics: [585, 585, 320, 240]\n");
  const auto sample = ok->next();
  ASSERT_TRUE(sample.has_value());
  EXPECT_EQ(sample->stream, "groundtruth");
}

TEST(Rgbd7Scenes, FirstAfterLastIsAConfigError) {
  test::TempDir tmp;
  try {
    make_source("rgbd_7scenes", "path: " + tmp.str() + "\nfirst: 5\nlast: 2\n");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.exit_code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("last: expected at least first (5), found 2"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wisp
