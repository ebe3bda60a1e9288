#pragma once
// The text files of a 7-Scenes sequence: frame-NNNNNN.pose.txt (a 4x4 camera-to-world
// transform) and camera-intrinsics.txt (3x3). Every malformed file is a DataError naming it.
#include <string>

#include <Eigen/Core>

#include "wisp/geometry.hpp"

namespace wisp::sevenscenes {

/// `rows` lines of `cols` whitespace-separated numbers (blank lines skipped).
Eigen::MatrixXd read_matrix(const std::string& path, int rows, int cols);

/// A pose file: its upper-left 3x3 block must be a rotation (|RᵀR − I| < 1e-3, det > 0, then
/// re-orthonormalised), its last row [0 0 0 1].
Pose3 read_pose(const std::string& path);

}  // namespace wisp::sevenscenes
