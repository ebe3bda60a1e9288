// libFuzzer: the line readers of data files: TextReader with LineFields (as every dataset
// reader uses them) and the TUM, KITTI and EuRoC trajectory readers of `wisp eval`. The input
// is written to a file and read by each; only DataError may escape.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "wisp/error.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/text_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("wisp_fuzz_text_" + std::to_string(::getpid())))
          .string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data),
                                              static_cast<std::streamsize>(size));
  try {
    wisp::TextReader reader(path);
    std::string line;
    while (reader.next(line)) {
      const wisp::LineFields f(reader, wisp::split_fields(line, ','));
      if (f.size() >= 2) {
        (void)f.number(0, "a");
        (void)f.integer(1, "b");
      }
      (void)wisp::split_whitespace(line);
    }
  } catch (const wisp::DataError&) {
  }
  for (auto read : {&wisp::read_tum, &wisp::read_kitti, &wisp::read_euroc}) {
    try {
      (void)read(path);
    } catch (const wisp::DataError&) {
    }
  }
  return 0;
}
