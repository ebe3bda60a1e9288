// wisp's vision_orb tracker vs OpenCV contrib's RGB-D odometry (cv::rgbd::RgbdOdometry,
// photometric; cv::rgbd::FastICPOdometry, geometric) on the same 7-Scenes frames, in one
// process: ATE RMSE (SE(3)-aligned, wisp's compute_ate), failures, median / p90 ms a frame,
// and wisp's ORB extraction vs tracking time.
//
//   ./build/bench/bench_vision_7scenes [first last]          (default: frames 0-599)
// Measured on frames 0-599 (shared, loaded machine): wisp 0.0636 m, 0 lost, 32 / 65 ms
// median / p90 (ORB 17 ms + tracking 15 ms); RgbdOdometry 0.0575 m, 31 / 75 ms;
// FastICPOdometry 0.0829 m, 141 / 225 ms; no failures. Frames 0-99: 0.041 / 0.012 / 0.025 m.
//
// OpenCV is needed for the baselines. Without OpenCV's include path (the generic bench
// CMake), this file builds to a program that says so. CMake for the real one:
//   find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc rgbd)
//   target_link_libraries(bench_vision_7scenes PRIVATE ${OpenCV_LIBS})
//   target_include_directories(bench_vision_7scenes PRIVATE ${OpenCV_INCLUDE_DIRS})
// By hand (one line):
//   g++ -std=c++17 -O2 bench/vision_7scenes.cpp -Icore/include -Icore/src
//     -I/usr/include/eigen3 $(pkg-config --cflags --libs opencv4) -Lbuild/lib -lwisp_core
//     -Wl,-rpath,$PWD/build/lib -DWISP_DATA_DIR=\"$PWD/../shared/data\"
//     -DWISP_SOURCE_DIR=\"$PWD\" -o /tmp/bench_vision
#include <cstdio>

#if __has_include(<opencv2/rgbd.hpp>)
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "runtime.hpp"
#include "wisp/evaluation.hpp"

namespace {

const std::string kDir = std::string(WISP_DATA_DIR) + "/rgbd/7scenes";

std::string frame_path(int i, const char* what) {
  char b[64];
  std::snprintf(b, sizeof b, "/frame-%06d.%s", i, what);
  return kDir + b;
}

wisp::Pose3 to_pose(const Eigen::Matrix4d& T) {
  return wisp::Pose3(T.block<3, 1>(0, 3), Eigen::Quaterniond(Eigen::Matrix3d(T.block<3, 3>(0, 0))));
}

struct Timing {
  double median = 0, p90 = 0;
};
Timing timing(std::vector<double> ms) {
  Timing t;
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  t.median = ms[ms.size() / 2];
  t.p90 = ms[std::min(ms.size() - 1, static_cast<size_t>(0.9 * ms.size()))];
  return t;
}

struct Row {
  std::string name;
  double ate = 0;
  int failures = 0;
  Timing ms;
  std::string note;
};

double ate(const wisp::Trajectory& gt, const wisp::Trajectory& est) {
  wisp::AteOptions o;
  o.alignment = wisp::Alignment::kSE3;
  return wisp::compute_ate(gt, est, o).stats.rmse;
}

// OpenCV odometry frame to frame: compute(current, previous) gives T_prev_cur (the
// convention of OpenCV's odometry_evaluation sample); a failure keeps the last motion.
template <typename Odometry>
Row run_opencv(const char* name, cv::Ptr<Odometry> odo, int first, int last,
               const wisp::Trajectory& gt) {
  Row row;
  row.name = name;
  std::vector<double> ms;
  wisp::Trajectory est;
  Eigen::Matrix4d T_wc = Eigen::Matrix4d::Identity(), velocity = Eigen::Matrix4d::Identity();
  cv::Mat prev_image, prev_depth;
  for (int i = first; i <= last; ++i) {
    cv::Mat colour = cv::imread(frame_path(i, "color.jpg"), cv::IMREAD_GRAYSCALE);
    cv::Mat d16 = cv::imread(frame_path(i, "depth.png"), cv::IMREAD_ANYDEPTH);
    if (colour.empty() || d16.empty()) {
      std::fprintf(stderr, "cannot read frame %d in %s\n", i, kDir.c_str());
      std::exit(1);
    }
    d16.setTo(0, d16 == 65535);  // 7-Scenes' no-depth value
    cv::Mat depth;
    cv::rgbd::rescaleDepth(d16, CV_32F, depth, 1000.0);  // metres, 0 becomes NaN
    const auto t0 = std::chrono::steady_clock::now();
    if (!prev_image.empty()) {
      cv::Mat Rt;
      const bool ok = odo->compute(colour, depth, cv::Mat(), prev_image, prev_depth, cv::Mat(), Rt);
      Eigen::Matrix4d D;
      if (ok) {
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) D(r, c) = Rt.at<double>(r, c);
        velocity = D;
      } else {
        ++row.failures;
        D = velocity;
      }
      T_wc = T_wc * D;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    est.push_back({i / 30.0, to_pose(T_wc)});
    prev_image = colour, prev_depth = depth;
  }
  std::fprintf(stderr, "%s: %zu poses, %d failures\n", name, est.size(), row.failures);
  row.ate = row.failures + 1 >= static_cast<int>(est.size()) ? -1 : ate(gt, est);
  row.ms = timing(ms);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 2 ? std::atoi(argv[1]) : 0;
  const int last = argc > 2 ? std::atoi(argv[2]) : 599;

  // wisp: a run of config/vision_7scenes.yaml on the frames (the same reader and plugin).
  wisp::RunOptions ro;
  ro.config_path = std::string(WISP_SOURCE_DIR) + "/config/vision_7scenes.yaml";
  ro.overrides = {"sources.0.path=" + kDir, "sources.0.first=" + std::to_string(first),
                  "sources.0.last=" + std::to_string(last)};
  ro.output_dir = "/tmp/bench_vision_7scenes";
  ro.quiet = true;
  std::ostringstream log;
  wisp::Run run(ro);
  const wisp::RunRecord rec = run.execute(log);
  // The ground truth as the run reads it: pose.txt of frame i at t = i / 30 s, the clock the
  // baselines use too.
  const wisp::Trajectory& gt = rec.groundtruth;
  const wisp::Metrics& m = rec.plugin_metrics.at("vision_orb");
  auto metric = [&](const char* k) {
    auto it = m.find(k);
    return it == m.end() ? -1.0 : it->second;
  };
  Row w;
  w.name = "wisp vision_orb";
  std::fprintf(stderr, "wisp: %zu poses, %zu ground truth\n", rec.estimate.size(), gt.size());
  w.ate = ate(gt, rec.estimate);
  w.failures = static_cast<int>(metric("state.lost"));
  w.ms = {metric("time.frame_ms_median"), metric("time.frame_ms_p90")};
  char note[160];
  std::snprintf(note, sizeof note, "orb %.1f ms + track %.1f ms (medians); keyframe mapping %.1f ms",
                metric("time.orb_ms_median"), metric("time.track_ms_median"),
                metric("time.keyframe_mapping_ms_median"));
  w.note = note;

  // Baselines at their defaults (OpenCV 4.6), with 7-Scenes' intrinsics.
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 585, 0, 320, 0, 585, 240, 0, 0, 1);
  std::vector<Row> rows{w};
  rows.push_back(run_opencv("cv::rgbd::RgbdOdometry", cv::makePtr<cv::rgbd::RgbdOdometry>(K),
                            first, last, gt));
  rows.push_back(run_opencv("cv::rgbd::FastICPOdometry",
                            cv::makePtr<cv::rgbd::FastICPOdometry>(K), first, last, gt));

  std::printf("7-Scenes frames %d-%d (%d frames)\n\n", first, last, last - first + 1);
  std::printf("| method | ATE RMSE (m) | failures | median ms | p90 ms | note |\n|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %.4f | %d | %.1f | %.1f | %s |\n", r.name.c_str(), r.ate, r.failures,
                r.ms.median, r.ms.p90, r.note.c_str());
  return 0;
}

#else
int main() {
  std::printf(
      "bench_vision_7scenes was built without OpenCV's include path: it needs\n"
      "  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc rgbd)\n"
      "  target_link_libraries(bench_vision_7scenes PRIVATE ${OpenCV_LIBS})\n"
      "  target_include_directories(bench_vision_7scenes PRIVATE ${OpenCV_INCLUDE_DIRS})\n");
  return 0;
}
#endif
