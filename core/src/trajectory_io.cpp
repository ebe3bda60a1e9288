// TUM and KITTI trajectory files. Both are read line by line; every malformed line is a
// DataError that names file:line, what was expected and what was found, so a user can fix
// the file without guessing.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "wisp/error.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/limits.hpp"

namespace wisp {
namespace {

constexpr size_t kMaxQuotedChars = 80;  // long lines are cut in messages

std::string quoted(const std::string& text) {
  if (text.size() <= kMaxQuotedChars) return "'" + text + "'";
  return "'" + text.substr(0, kMaxQuotedChars) + "...'";
}

std::string location(const std::string& path, size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

std::vector<std::string> split_whitespace(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream stream(line);
  for (std::string field; stream >> field;) fields.push_back(field);
  return fields;
}

// A line is data unless it is blank or a '#' comment (leading whitespace allowed).
bool is_data_line(const std::string& line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first != std::string::npos && line[first] != '#';
}

// Parses `count` numbers named by `names`; the whole field must be a finite number.
std::vector<double> parse_numbers(const std::string& line, size_t count, const char* layout,
                                  const char* const* names, const std::string& where) {
  const std::vector<std::string> fields = split_whitespace(line);
  if (fields.size() != count) {
    // The one mix-up that is easy to name: a file of the other format.
    const std::string hint = count == 8 && fields.size() == 12
                                 ? " (a KITTI file? read it with --format kitti)"
                             : count == 12 && fields.size() == 8
                                 ? " (a TUM file? read it with --format tum)"
                                 : "";
    throw DataError(where + "expected " + std::to_string(count) + " numbers (" + layout +
                    "), found " + std::to_string(fields.size()) + " in " + quoted(line) + hint);
  }
  std::vector<double> values(count);
  for (size_t i = 0; i < count; ++i) {
    const char* begin = fields[i].c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (end == begin || *end != '\0') {
      throw DataError(where + "expected a number for " + names[i] + " (field " +
                      std::to_string(i + 1) + "), found " + quoted(fields[i]));
    }
    if (!std::isfinite(v)) {
      throw DataError(where + "expected a finite number for " + names[i] + " (field " +
                      std::to_string(i + 1) + "), found " + quoted(fields[i]));
    }
    values[i] = v;
  }
  return values;
}

// Calls `parse(line, where)` for every data line; a final line without '\n' counts too.
template <typename ParseLine>
void for_each_data_line(const std::string& path, ParseLine parse) {
  const std::string problem = input_file_problem(path, UINT64_MAX);  // read a line at a time
  if (!problem.empty() && problem.rfind("cannot open", 0) != 0)
    throw DataError("trajectory file '" + path + "': " + problem);
  std::ifstream file(path);
  if (!file) {
    throw DataError("cannot open trajectory file '" + path + "': " + std::strerror(errno));
  }
  std::string line;
  for (size_t number = 1;; ++number) {
    const LineRead read = read_line(file, line);  // drops the '\r' of CRLF files
    if (read == LineRead::kEnd) break;
    if (read == LineRead::kTooLong) {
      throw DataError(location(path, number) + "the line is longer than " +
                      byte_size_text(kMaxLineBytes) +
                      " (the limit on a line of a trajectory file)");
    }
    if (is_data_line(line)) parse(line, location(path, number));
  }
  if (file.bad()) throw DataError("error while reading trajectory file '" + path + "'");
}

void require_poses(const Trajectory& trajectory, const std::string& path, const char* layout) {
  if (trajectory.empty()) {
    throw DataError("trajectory file '" + path + "' has no poses (expected lines of '" + layout +
                    "')");
  }
}

constexpr const char* kTumLayout = "t tx ty tz qx qy qz qw";
constexpr const char* kTumNames[] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
constexpr const char* kKittiLayout = "r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz";
constexpr const char* kKittiNames[] = {"r11", "r12", "r13", "tx",  "r21", "r22",
                                       "r23", "ty",  "r31", "r32", "r33", "tz"};
// Quaternions are normalised on reading (as evo does); only a vanishing one has no direction.
constexpr double kMinQuaternionNorm = 1e-9;
// KITTI files print rotations with ~7 digits, so they are orthonormal only to ~1e-7; this
// catches a wrong layout (a 4x4 row, a transposed file with scale) rather than rounding.
constexpr double kMaxRotationDefect = 1e-2;

Pose3 tum_pose(const std::vector<double>& v, const std::string& where, const std::string& line) {
  const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // file order is x y z w
  if (q.norm() < kMinQuaternionNorm) {
    throw DataError(where + "expected a non-zero quaternion (qx qy qz qw), found " + quoted(line));
  }
  return Pose3(Eigen::Vector3d(v[1], v[2], v[3]), q);
}

Pose3 kitti_pose(const std::vector<double>& v, const std::string& where) {
  Eigen::Matrix3d R;
  R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  const double defect = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (defect > kMaxRotationDefect || R.determinant() <= 0) {
    std::ostringstream found;
    found << "R^T R - I up to " << defect << ", det " << R.determinant();
    throw DataError(where + "expected a rotation matrix in the 3x4 pose, found " + found.str());
  }
  // Eigen's quaternion of a nearly orthonormal matrix, normalised by Pose3.
  return Pose3(Eigen::Vector3d(v[3], v[7], v[11]), Eigen::Quaterniond(R));
}

constexpr const char* kEurocLayout = "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], "
                                     "q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], ...";
constexpr const char* kEurocNames[] = {"timestamp [ns]", "p_RS_R_x", "p_RS_R_y", "p_RS_R_z",
                                       "q_RS_w",         "q_RS_x",   "q_RS_y",   "q_RS_z"};
constexpr size_t kEurocFields = 8;  // further columns (velocities, biases) are not read

// Comma-separated fields, surrounding blanks removed.
std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) {
    const size_t a = field.find_first_not_of(" \t"), b = field.find_last_not_of(" \t");
    fields.push_back(a == std::string::npos ? "" : field.substr(a, b - a + 1));
  }
  return fields;
}

}  // namespace

Trajectory read_euroc(const std::string& path) {
  Trajectory trajectory;
  for_each_data_line(path, [&](const std::string& line, const std::string& where) {
    const std::vector<std::string> fields = split_commas(line);
    if (fields.size() < kEurocFields) {
      throw DataError(where + "expected at least 8 comma-separated numbers (" + kEurocLayout +
                      "), found " + std::to_string(fields.size()) + " in " + quoted(line));
    }
    std::string first8;
    for (size_t i = 0; i < kEurocFields; ++i) first8 += fields[i] + " ";
    const std::vector<double> v = parse_numbers(first8, kEurocFields, kEurocLayout, kEurocNames, where);
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);  // file order is w x y z
    if (q.norm() < kMinQuaternionNorm)
      throw DataError(where + "expected a non-zero quaternion (q_RS_w..z), found " + quoted(line));
    // Nanoseconds as a double divided by 1e9, exactly as evo reads them.
    trajectory.push_back({v[0] / 1e9, Pose3(Eigen::Vector3d(v[1], v[2], v[3]), q)});
  });
  require_poses(trajectory, path, kEurocLayout);
  return trajectory;
}

Trajectory read_tum(const std::string& path) {
  Trajectory trajectory;
  for_each_data_line(path, [&](const std::string& line, const std::string& where) {
    const std::vector<double> v = parse_numbers(line, 8, kTumLayout, kTumNames, where);
    trajectory.push_back({v[0], tum_pose(v, where, line)});
  });
  require_poses(trajectory, path, kTumLayout);
  return trajectory;
}

Trajectory read_kitti(const std::string& path) {
  Trajectory trajectory;
  for_each_data_line(path, [&](const std::string& line, const std::string& where) {
    const std::vector<double> v = parse_numbers(line, 12, kKittiLayout, kKittiNames, where);
    trajectory.push_back({static_cast<double>(trajectory.size()), kitti_pose(v, where)});
  });
  require_poses(trajectory, path, kKittiLayout);
  return trajectory;
}

namespace {

// Opens `path`, writes `header` and one line a pose through `line`, and reports any failure
// naming the file.
void write_poses(const Trajectory& trajectory, const std::string& path, const char* header,
                 const std::function<void(std::FILE*, const StampedPose&)>& line) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) {
    throw Error("cannot write trajectory file '" + path + "': " + std::strerror(errno),
                kExitFailure);
  }
  if (header) std::fputs(header, file);
  for (const StampedPose& s : trajectory) line(file, s);
  const bool failed = std::ferror(file) != 0;
  if (std::fclose(file) != 0 || failed) {
    throw Error("error while writing trajectory file '" + path + "'", kExitFailure);
  }
}

}  // namespace

void write_tum(const Trajectory& trajectory, const std::string& path) {
  write_poses(trajectory, path, nullptr, [](std::FILE* file, const StampedPose& s) {
    const Eigen::Vector3d& t = s.pose.t;
    const Eigen::Quaterniond& q = s.pose.q;
    std::fprintf(file, "%.9f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", s.t, t.x(), t.y(), t.z(), q.x(),
                 q.y(), q.z(), q.w());
  });
}

void write_kitti(const Trajectory& trajectory, const std::string& path) {
  write_poses(trajectory, path, nullptr, [](std::FILE* file, const StampedPose& s) {
    const Eigen::Matrix3d R = s.pose.q.normalized().toRotationMatrix();
    const Eigen::Vector3d& t = s.pose.t;
    for (int r = 0; r < 3; ++r)
      std::fprintf(file, "%s%.9g %.9g %.9g %.9g", r ? " " : "", R(r, 0), R(r, 1), R(r, 2), t[r]);
    std::fputc('\n', file);
  });
}

void write_euroc(const Trajectory& trajectory, const std::string& path) {
  const std::string header = std::string(kEurocLayout).substr(0, std::string(kEurocLayout).rfind(", ...")) + "\n";
  write_poses(trajectory, path, header.c_str(), [](std::FILE* file, const StampedPose& s) {
    const Eigen::Vector3d& t = s.pose.t;
    const Eigen::Quaterniond& q = s.pose.q;
    std::fprintf(file, "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                 static_cast<long long>(std::llround(s.t * 1e9)), t.x(), t.y(), t.z(), q.w(),
                 q.x(), q.y(), q.z());
  });
}

}  // namespace wisp
