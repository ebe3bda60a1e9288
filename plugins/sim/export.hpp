#pragma once
// Writes what the simulator yields to a folder, in formats other tools read:
//   rgb/<t>.png, depth/<t>.png (16-bit, millimetres), rgb.txt, depth.txt, groundtruth.txt
//     — the TUM RGB-D layout ("timestamp filename", "timestamp tx ty tz qx qy qz qw"),
//     except that depth is in mm (factor 1000, not TUM's 5000); depth.txt says so.
//   odometry.csv  t,x,y,z,qx,qy,qz,qw          (the odometry frame)
//   wifi.csv      t,bssid,ssid,rssi_dbm,frequency_mhz,age_s   (one row a reading)
//   range.csv     t,target,range_m
//   aps.csv       bssid,ssid,x,y,z,p0_dbm,eta,frequency_mhz   (the true APs)
//   world.yaml    the world, self-contained;  world.svg  plan, APs, path, hard stretches
//   contact_sheet.png  evenly spaced frames, colour above depth
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "wisp/sample.hpp"
#include "world.hpp"

namespace wisp::sim {

struct ExportOptions {
  std::string dir;
  int png_compression = 1;  ///< zlib level; 1 keeps export near render speed
  int contact_frames = 12;
};

class Exporter {
 public:
  /// Writes the static files (aps.csv, world.yaml, world.svg) at once. `frame_count` is the
  /// number of frames to come, to choose the contact sheet's.
  Exporter(const ExportOptions& options, const World& world, const std::vector<Pose2>& truth,
           const std::vector<Eigen::Vector2d>& beacons, size_t frame_count);
  ~Exporter();
  void write(const Sample& sample);
  /// Flushes the streams and writes the contact sheet; later calls do nothing.
  void finish();

 private:
  struct Files;
  ExportOptions options_;
  std::unique_ptr<Files> files_;
  size_t frame_count_, frame_index_ = 0;
  bool finished_ = false;
};

}  // namespace wisp::sim
