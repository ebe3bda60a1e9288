// libFuzzer: the dataset readers of the source plugins (ILC path files, UJIIndoorLoc CSV,
// herolab datalogs, wifi_csv logs and their TUM poses, 7-Scenes pose and intrinsics files). The input is written to a file and
// read by each; only DataError may escape, and nothing may crash or leak.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "datalog.hpp"
#include "csv_log.hpp"
#include "path_file.hpp"
#include "pose_file.hpp"
#include "uji_file.hpp"
#include "wisp/error.hpp"

namespace {

template <class Read>
void guarded(Read read) {
  try {
    read();
  } catch (const wisp::DataError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("wisp_fuzz_dataset_" + std::to_string(::getpid())))
          .string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data),
                                              static_cast<std::streamsize>(size));
  guarded([&] {
    wisp::WifiScanCounts counts;
    (void)wisp::ilc::read_path_file(path, wisp::ilc::PathFileOptions{}, counts);
  });
  guarded([&] {
    wisp::WifiScanCounts counts;
    (void)wisp::uji::read_uji_file(path, wisp::uji::RowFilter{}, counts);
  });
  guarded([&] { (void)wisp::herolab::read_datalog(path); });
  guarded([&] {
    wisp::WifiScanCounts counts;
    size_t empty_scans = 0;
    (void)wisp::wifi_csv::read_wifi_csv(path, counts, empty_scans);
  });
  guarded([&] { (void)wisp::wifi_csv::read_tum(path); });
  guarded([&] { (void)wisp::sevenscenes::read_pose(path); });
  guarded([&] { (void)wisp::sevenscenes::read_matrix(path, 3, 3); });
  return 0;
}
