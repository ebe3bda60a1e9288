#include "pose_file.hpp"

#include <cmath>
#include <cstdio>

#include <Eigen/SVD>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::sevenscenes {
namespace {

// Largest |R^T R - I| entry of a pose's rotation block.
constexpr double kMaxRotationDefect = 1e-3;

}  // namespace

// Reads `rows` lines of 4 (or 3) numbers: the matrices of pose.txt and camera-intrinsics.txt.
Eigen::MatrixXd read_matrix(const std::string& path, int rows, int cols) {
  TextReader in(path);
  Eigen::MatrixXd m(rows, cols);
  std::string line;
  int r = 0;
  while (r < rows && in.next(line)) {
    if (trim(line).empty()) continue;
    const auto f = split_whitespace(line);
    if (static_cast<int>(f.size()) != cols)
      in.fail("expected " + std::to_string(cols) + " numbers, found " + std::to_string(f.size()) +
              " fields");
    for (int c = 0; c < cols; ++c) {
      const auto v = parse_double(f[c]);
      if (!v) in.fail("column " + std::to_string(c + 1) + ": expected a number, found '" +
                      std::string(f[c]) + "'");
      m(r, c) = *v;
    }
    ++r;
  }
  if (r < rows)
    throw DataError(path + ": expected " + std::to_string(rows) + " rows of numbers, found " +
                     std::to_string(r));
  return m;
}

Pose3 read_pose(const std::string& path) {
  const Eigen::MatrixXd m = read_matrix(path, 4, 4);
  Eigen::Matrix3d R = m.block<3, 3>(0, 0);
  // Rounding leaves the rotations slightly non-orthogonal; a scaled, sheared or garbled block
  // is far off, and re-orthonormalising it would invent a pose.
  const double defect = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(defect < kMaxRotationDefect) || !(R.determinant() > 0)) {
    char found[96];
    std::snprintf(found, sizeof found, "|R^T R - I| up to %.3g, det %.3g", defect,
                  R.determinant());
    throw DataError(path + ":1-3: expected a rotation in the upper-left 3x3 block (|R^T R - I| < " +
                    "1e-3, det > 0), found " + found);
  }
  // Re-orthonormalise: the files carry 8 digits and slightly non-orthogonal rotations.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0 || !m.allFinite() || std::abs(m(3, 3) - 1) > 1e-6)
    throw DataError(path + ": expected a rigid 4x4 camera-to-world transform");
  return {m.block<3, 1>(0, 3), Eigen::Quaterniond(R)};
}

}  // namespace wisp::sevenscenes
