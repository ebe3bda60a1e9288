// Data files read line by line (TextReader, wisp/limits.hpp read_line) and whole
// (read_input_file) are bounded: devices, FIFOs and overlong lines are refused by name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "e2e/wisp_cli.hpp"
#include "wisp/error.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/limits.hpp"
#include "wisp/text_reader.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Each test in a fresh folder of its own (removed after it).
class InputLimits : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    return dir_.write(name, text);
  }
  test::TempDir dir_;
};

template <typename F>
std::string data_error(F&& f) {
  try {
    f();
  } catch (const DataError& e) {
    EXPECT_EQ(e.exit_code(), kExitInputData);
    return e.what();
  }
  ADD_FAILURE() << "expected a DataError";
  return "";
}

void read_all(const std::string& path) {
  TextReader reader(path);
  std::string line;
  while (reader.next(line)) {
  }
}

TEST_F(InputLimits, TextReaderRefusesALineLongerThanTheLimit) {
  const std::string path = write("long.csv", "a,b\n" + std::string(2 << 20, 'x') + "\n");
  const std::string message = data_error([&] { read_all(path); });
  // file:line once, then what is wrong (the line number used to be repeated after it).
  EXPECT_EQ(message, path + ":2: the line is longer than 1 MiB (the limit on a line of a data "
                            "file; not a text file?)");
}

TEST_F(InputLimits, TrajectoryReaderNamesTheOverlongLineOnce) {
  const std::string path =
      write("long.tum", "# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n" + std::string(2 << 20, '1'));
  const std::string message = data_error([&] { (void)read_tum(path); });
  EXPECT_EQ(message, path + ":3: the line is longer than 1 MiB (the limit on a line of a "
                            "trajectory file)");
}

TEST_F(InputLimits, TextReaderReadsALineAtTheLimitAndCrlf) {
  const std::string path =
      write("ok.csv", std::string(kMaxLineBytes, 'x') + "\r\nlast line without newline");
  TextReader reader(path);
  std::string line;
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line.size(), kMaxLineBytes);
  ASSERT_TRUE(reader.next(line));
  EXPECT_EQ(line, "last line without newline");
  EXPECT_FALSE(reader.next(line));
}

TEST_F(InputLimits, TextReaderRefusesDevZero) {
  EXPECT_THAT(data_error([] { TextReader reader("/dev/zero"); }),
              HasSubstr("/dev/zero: expected a regular file, found a character device"));
}

TEST_F(InputLimits, TextReaderRefusesAFifoAndADirectory) {
  const std::string fifo = dir_.file("pipe.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(data_error([&] { TextReader reader(fifo); }),
              HasSubstr(fifo + ": expected a regular file, found a FIFO"));
  EXPECT_THAT(data_error([&] { TextReader reader(dir_.str()); }),
              HasSubstr("expected a regular file, found a directory"));
}

TEST_F(InputLimits, TextReaderStillNamesAMissingFile) {
  const std::string path = dir_.file("missing.csv");
  EXPECT_THAT(data_error([&] { TextReader reader(path); }),
              HasSubstr(path + ": cannot open data file"));
}

TEST_F(InputLimits, ReadLineStopsAtTheLimitWithoutReadingTheRest) {
  std::istringstream in(std::string(100, 'x') + "\nnext\n");
  std::string line;
  EXPECT_EQ(read_line(in, line, 10), LineRead::kTooLong);
  EXPECT_LE(line.size(), 11u);
}

TEST_F(InputLimits, ReadInputFileRefusesAFileOverItsLimit) {
  const std::string path = write("big.bin", std::string(2000, 'x'));
  std::string text;
  EXPECT_THAT(read_input_file(path, &text, 1024), HasSubstr("more than the limit of 1 KiB"));
  EXPECT_EQ(read_input_file(path, &text, 4096), "");
  EXPECT_EQ(text.size(), 2000u);
}

}  // namespace
}  // namespace wisp
