// wisp_train_vocabulary: trains the ORB vocabulary of vision_orb's loop detector.
//
//   wisp_train_vocabulary --out FILE --seed N [--branching K] [--depth L] [--every N]
//                         IMAGE_DIR [IMAGE_DIR | --every N ...]
//
// Every *.png / *.jpg / *.jpeg in each IMAGE_DIR (sorted by name; names containing "depth"
// are skipped, so a 7-Scenes folder or a `wisp simulate` output folder can be given as is;
// a folder with an rgb/ subfolder is read from there) is read as 8-bit grey, ORB features are
// extracted with vision_orb's own OrbExtractor and its default options, and every image is a
// document of the vocabulary. `--every N` keeps every N-th image of the folders after it
// (default 1). Deterministic: the same images and seed give the same file byte for byte.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "orb_extractor.hpp"
#include "vocabulary.hpp"
#include "wisp/error.hpp"

namespace fs = std::filesystem;
using wisp::vision::OrbExtractor;
using wisp::vision::OrbOptions;
using wisp::vision::Vocabulary;
using wisp::vision::VocabularyOptions;

namespace {

int usage(const std::string& why) {
  std::cerr << "wisp_train_vocabulary: " << why << "\n"
            << "usage: wisp_train_vocabulary --out FILE --seed N [--branching K] [--depth L] "
               "[--every N] IMAGE_DIR [IMAGE_DIR | --every N ...]\n";
  return 2;
}

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  const std::string name = p.filename().string();
  return (ext == ".png" || ext == ".jpg" || ext == ".jpeg") && name.find("depth") == std::string::npos;
}

bool parse_int(const std::string& s, long& v) {
  char* end = nullptr;
  v = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && end && *end == '\0';
}

struct Args {
  std::string out;
  long seed = -1, branching = 10, depth = 3;
  std::vector<std::pair<fs::path, long>> dirs;  ///< each folder with its --every
};

// The command line into `args`; a non-empty message when it is not a valid one ("help" for -h).
std::string parse_args(int argc, char** argv, Args& args) {
  long every = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](long& v) {
      if (i + 1 >= argc || !parse_int(argv[i + 1], v)) return false;
      ++i;
      return true;
    };
    if (a == "--out") {
      if (i + 1 >= argc) return "--out needs a file";
      args.out = argv[++i];
    } else if (a == "--seed") {
      if (!value(args.seed) || args.seed < 0) return "--seed needs a non-negative integer";
    } else if (a == "--branching") {
      if (!value(args.branching)) return "--branching needs an integer";
    } else if (a == "--depth") {
      if (!value(args.depth)) return "--depth needs an integer";
    } else if (a == "--every") {
      if (!value(every) || every < 1) return "--every needs a positive integer";
    } else if (a == "-h" || a == "--help") {
      return "help";
    } else if (!a.empty() && a[0] == '-') {
      return "unknown option " + a;
    } else {
      args.dirs.emplace_back(a, every);
    }
  }
  if (args.out.empty()) return "--out is required";
  if (args.seed < 0) return "--seed is required";
  if (args.dirs.empty()) return "no IMAGE_DIR given";
  return "";
}

// Every `step`-th image of `dir` (its rgb/ subfolder when there is one) as a document: its ORB
// descriptors. Returns the number of descriptors added.
size_t add_documents(fs::path dir, long step, const OrbExtractor& orb, std::vector<cv::Mat>& docs) {
  if (fs::is_directory(dir / "rgb")) dir /= "rgb";
  if (!fs::is_directory(dir)) throw wisp::DataError(dir.string() + ": not a folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && is_image(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  size_t used = 0, descriptors = 0;
  for (size_t k = 0; k < files.size(); k += static_cast<size_t>(step)) {
    const cv::Mat gray = cv::imread(files[k].string(), cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw wisp::DataError(files[k].string() + ": cannot read the image");
    std::vector<cv::KeyPoint> kps;
    cv::Mat d;
    orb.extract(gray, kps, d);
    if (d.empty()) continue;
    descriptors += static_cast<size_t>(d.rows);
    docs.push_back(d);
    ++used;
  }
  std::cerr << dir.string() << ": " << used << " of " << files.size() << " images (every " << step
            << ")\n";
  return descriptors;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  const std::string problem = parse_args(argc, argv, args);
  if (problem == "help") {
    usage("trains the ORB vocabulary of vision_orb's loop detector");
    return 0;
  }
  if (!problem.empty()) return usage(problem);
  try {
    const OrbExtractor orb{OrbOptions{}};
    std::vector<cv::Mat> docs;
    size_t descriptors = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& [dir, step] : args.dirs) descriptors += add_documents(dir, step, orb, docs);
    const auto t1 = std::chrono::steady_clock::now();
    std::cerr << docs.size() << " images, " << descriptors << " descriptors, ORB "
              << std::chrono::duration<double>(t1 - t0).count() << " s\n";
    VocabularyOptions vo;
    vo.branching = static_cast<int>(args.branching);
    vo.depth = static_cast<int>(args.depth);
    const Vocabulary v = Vocabulary::train(docs, vo, static_cast<uint64_t>(args.seed));
    const auto t2 = std::chrono::steady_clock::now();
    v.save(args.out);
    std::cerr << args.out << ": " << v.size() << " words, " << v.nodes() << " nodes (k "
              << v.branching() << ", depth " << v.depth() << "), trained in "
              << std::chrono::duration<double>(t2 - t1).count() << " s, "
              << fs::file_size(args.out) << " bytes\n";
  } catch (const wisp::Error& e) {
    std::cerr << "wisp_train_vocabulary: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "wisp_train_vocabulary: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
