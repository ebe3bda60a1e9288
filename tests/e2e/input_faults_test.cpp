// Hostile input files given to the `wisp` command: devices, overlong lines, bad numbers. Each
// fails with its exit code and names the file, instead of reading forever.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <zlib.h>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

bool has(const CliResult& r, const std::string& part) {
  return r.output.find(part) != std::string::npos;
}

TEST(InputFaultsE2E, EvalOfDevZeroIsAnInputDataError) {
  const CliResult r = run_wisp("eval --ref /dev/zero --est x");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "'/dev/zero': expected a regular file, found a character device"))
      << r.output;
}

TEST(InputFaultsE2E, EvalOfAnEstimateOnDevZeroIsAnInputDataError) {
  TempDir dir;
  const std::string ref = dir.write("ref.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n");
  const CliResult r = run_wisp("eval --ref " + ref + " --est /dev/zero");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "/dev/zero")) << r.output;
}

TEST(InputFaultsE2E, EvalOfATrajectoryWithAnOverlongLineNamesFileAndLine) {
  TempDir dir;
  const std::string ref = dir.write("ref.txt", "# t x y z qx qy qz qw\n" + std::string(2 << 20, '1'));
  const CliResult r = run_wisp("eval --ref " + ref + " --est " + ref);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, ref + ":2: the line is longer than 1 MiB")) << r.output;
  EXPECT_FALSE(has(r, "line 2")) << r.output;  // named once, as file:line
}

TEST(InputFaultsE2E, FileNamesThatAreNotUtf8StillGiveWholeJsonResults) {
  TempDir dir;
  // Latin-1 file names: 0xE9 alone is no UTF-8 character.
  const std::string ref = dir.write("r\xe9f.txt", "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n");
  const std::string saved = dir.file("r\xe9sultats.json");
  const CliResult r = run_wisp("eval --ref " + ref + " --est " + ref + " --json --save_results " + saved);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "\"rmse\"")) << r.output;
  std::ifstream in(saved);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"rmse\""), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');  // written whole
  // `wisp results` names each file in its JSON: U+FFFD for the byte.
  const CliResult table = run_wisp("results " + saved + " --json");
  EXPECT_EQ(table.exit_code, 0) << table.output;
  EXPECT_TRUE(has(table, "r\xef\xbf\xbd" "sultats.json")) << table.output;
}

TEST(InputFaultsE2E, CodecDecodeOfDevZeroIsRefused) {
  TempDir dir;
  const CliResult r = run_wisp("codec decode --codec rvl /dev/zero " + dir.file("out.raw"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "'/dev/zero': expected a regular file")) << r.output;
}

TEST(InputFaultsE2E, CodecEncodeRefusesADepthUnitThatIsNotAFiniteNumber) {
  TempDir dir;
  const std::string raw = dir.write("d.raw", std::string(8, '\0'));
  for (const std::string unit : {"nan", "inf", "-0.001", "0"}) {
    const CliResult r =
        run_wisp("codec encode --codec rvl --width 2 --height 2 --format depth16 --depth-unit " +
                 unit + " " + raw + " " + dir.file("d.rvl"));
    EXPECT_EQ(r.exit_code, 2) << unit << ": " << r.output;
    EXPECT_TRUE(has(r, "--depth-unit: expected a finite number of metres per unit above 0, found '" +
                           unit + "'"))
        << r.output;
  }
}

TEST(InputFaultsE2E, CodecErrorsInAFileNameTheFile) {
  TempDir dir;
  const std::string bad = dir.write("broken.png", "\x89PNG\r\n\x1a\nnot really");
  const CliResult encode =
      run_wisp("codec encode --codec rvl " + bad + " " + dir.file("out.rvl"));
  EXPECT_EQ(encode.exit_code, 3) << encode.output;
  EXPECT_TRUE(has(encode, "'" + bad + "': ")) << encode.output;
  const CliResult bench = run_wisp("codec bench " + dir.str());
  EXPECT_EQ(bench.exit_code, 3) << bench.output;
  EXPECT_TRUE(has(bench, "'" + bad + "': ")) << bench.output;
  const std::string stream = dir.write("frame.rvl", "garbage, not an RVL stream");
  const CliResult decode = run_wisp("codec decode --codec rvl " + stream + " " + dir.file("o.raw"));
  EXPECT_EQ(decode.exit_code, 3) << decode.output;
  EXPECT_TRUE(has(decode, "'" + stream + "': ")) << decode.output;
}

TEST(InputFaultsE2E, AWifiMapOrAResultsFileOnADeviceIsRefusedNamingIt) {
  TempDir dir;
  // A stored WiFi map whose aps.csv is /dev/zero: refused at once, never read.
  std::filesystem::create_directories(dir.file("map"));
  std::filesystem::create_symlink("/dev/zero", dir.file("map/aps.csv"));
  const std::string cfg = dir.write(
      "run.yaml", "sources: [{type: sim, robot: {laps: 1}}]\n"
                  "sensors: [{type: odometry, inputs: [odom]}, {type: wifi_rssi, load_map: " +
                      dir.file("map") + "}]\nestimator: {type: graph}\n");
  const CliResult map = run_wisp("run " + cfg + " --quiet --output " + dir.file("out"));
  EXPECT_EQ(map.exit_code, 3) << map.output;
  EXPECT_NE(map.output.find(dir.file("map/aps.csv")), std::string::npos) << map.output;
  EXPECT_NE(map.output.find("expected a regular file"), std::string::npos) << map.output;
  const CliResult results = run_wisp("results /dev/zero");
  EXPECT_EQ(results.exit_code, 3) << results.output;
  EXPECT_NE(results.output.find("expected a regular file"), std::string::npos) << results.output;
  const CliResult simulate = run_wisp("simulate config/sim_range.yaml --output ''");
  EXPECT_EQ(simulate.exit_code, 2) << simulate.output;
}

// A run whose vision_orb reads `vocabulary` as its loop-closure vocabulary (read at start).
CliResult run_with_vocabulary(const TempDir& dir, const std::string& vocabulary) {
  const std::string cfg = dir.write(
      "vision.yaml", "sources: [{type: sim, camera: {enabled: true}, robot: {laps: 1}}]\n"
                     "sensors: [{type: vision_orb, inputs: [rgbd], loop: {enabled: true, "
                     "vocabulary: " + vocabulary + "}}]\nestimator: {type: graph}\n");
  return run_wisp("run " + cfg + " --quiet --output " + dir.file("out"));
}

TEST(InputFaultsE2E, AVocabularyOnADeviceIsRefusedNamingIt) {
  TempDir dir;
  const CliResult r = run_with_vocabulary(dir, "/dev/zero");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "/dev/zero: expected a regular file, found a character device (the ORB "
                     "vocabulary)"))
      << r.output;
}

TEST(InputFaultsE2E, AHugeVocabularyIsRefusedByItsSizeUnread) {
  TempDir dir;
  // 8 GiB, sparse: read whole (as it once was) it would exhaust memory; its size refuses it.
  const std::string huge = dir.file("huge.bin");
  std::ofstream(huge).put('W');
  std::filesystem::resize_file(huge, 8ull << 30);
  const CliResult r = run_with_vocabulary(dir, huge);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, huge + ": the file holds 8589934592 bytes, more than the limit of 64 MiB "
                            "(largest input file) (the ORB vocabulary)"))
      << r.output;
}

TEST(InputFaultsE2E, ATextureImageOnADeviceIsRefusedNamingIt) {
  TempDir dir;
  const std::string world = dir.write(
      "world.yaml", "textures: [{name: pic, kind: image, file: /dev/zero}]\n"
                    "walls: [{points: [[0, 0], [10, 0]], texture: pic}]\n");
  const std::string cfg = dir.write(
      "run.yaml", "sources: [{type: sim, world: {file: " + world + "}, camera: {enabled: true}, "
                  "robot: {laps: 1}}]\nsensors: [{type: odometry, inputs: [odom]}]\n"
                  "estimator: {type: graph}\n");
  const CliResult r = run_wisp("run " + cfg + " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "/dev/zero: expected a regular file, found a character device (the image "
                     "of texture 'pic')"))
      << r.output;
}

// A PNG of a few dozen bytes whose header declares 20000 x 20000 pixels (400 million, under
// OpenCV's own default cap of 2^30): refused before it is decoded, not allocated (1.2 GB as
// colour), even with only 1 GB of address space.
std::string png_declaring(uint32_t width, uint32_t height) {
  auto be32 = [](std::string& s, uint32_t v) {
    for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
  };
  auto chunk = [&](std::string& png, const std::string& type, const std::string& data) {
    be32(png, static_cast<uint32_t>(data.size()));
    const std::string body = type + data;
    png += body;
    be32(png, static_cast<uint32_t>(
                  crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
  };
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  be32(ihdr, width);
  be32(ihdr, height);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit grey, deflate, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8));
  chunk(png, "IEND", "");
  return png;
}

TEST(InputFaultsE2E, AnImageWhoseHeaderDeclaresHundredsOfMegapixelsIsRefusedNotAllocated) {
  TempDir dir;
  const std::string image = dir.write("bomb.png", png_declaring(20000, 20000));
  ASSERT_LT(fs::file_size(image), 100u);
  const std::string world = dir.write(
      "world.yaml", "textures: [{name: pic, kind: image, file: " + image + "}]\n"
                    "walls: [{points: [[0, 0], [10, 0]], texture: pic}]\n");
  const std::string cfg = dir.write(
      "run.yaml", "sources: [{type: sim, world: {file: " + world + "}, camera: {enabled: true}, "
                  "robot: {laps: 1}}]\nsensors: [{type: odometry, inputs: [odom]}]\n"
                  "estimator: {type: graph}\n");
  const CliResult r = run_shell("ulimit -v 1000000; " + std::string(WISP_EXE) + " run " + cfg +
                                " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(has(r, "bomb.png")) << r.output;
  EXPECT_FALSE(has(r, "Insufficient memory")) << r.output;  // refused, not tried
  EXPECT_FALSE(has(r, "Failed to allocate")) << r.output;
}

}  // namespace
}  // namespace wisp::test
