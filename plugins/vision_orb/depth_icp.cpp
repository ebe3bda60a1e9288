#include "depth_icp.hpp"

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <algorithm>
#include <vector>

namespace wisp::vision {
namespace {

// Points and normals of one depth image on a grid of every stride-th pixel, in the camera
// frame. A cell without depth, too far, or on a depth edge has no point.
struct PointGrid {
  cv::Mat depth;  ///< the (smoothed) full-resolution depth the grid was taken from
  int cols = 0, rows = 0, stride = 1;
  std::vector<Eigen::Vector3d> point, normal;
  std::vector<char> valid;
};

double depth_at(const cv::Mat& d, int u, int v) {
  if (u < 0 || v < 0 || u >= d.cols || v >= d.rows) return 0;
  const float z = d.at<float>(v, u);
  return std::isfinite(z) && z > 0 ? z : 0;
}

Eigen::Vector3d backproject(const CameraIntrinsics& k, double u, double v, double z) {
  return {(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z};
}

// The depth averaged over a Gaussian window, holes left out (normalised convolution): normals
// from raw neighbours carry the depth noise as a spurious tilt along every axis, which would
// read as information about motion along a plain corridor.
cv::Mat smoothed(const cv::Mat& d, double sigma_px) {
  cv::Mat valid = d > 0;
  valid.convertTo(valid, CV_32F, 1.0 / 255);
  cv::Mat clean;
  d.copyTo(clean);
  cv::patchNaNs(clean, 0);
  cv::Mat num, den;
  const int size = 2 * static_cast<int>(std::ceil(2.5 * sigma_px)) + 1;
  cv::GaussianBlur(clean, num, cv::Size(size, size), sigma_px);
  cv::GaussianBlur(valid, den, cv::Size(size, size), sigma_px);
  cv::Mat out = num / cv::max(den, 1e-6);
  out.setTo(0, den < 0.5);  // mostly holes around: no depth
  out.setTo(0, clean <= 0);
  return out;
}

PointGrid point_grid(const cv::Mat& raw, const CameraIntrinsics& k, const DepthIcpOptions& o) {
  const cv::Mat d = o.smooth_sigma_px > 0 ? smoothed(raw, o.smooth_sigma_px) : raw;
  PointGrid g;
  g.depth = d;
  g.stride = o.stride;
  g.cols = d.cols / o.stride;
  g.rows = d.rows / o.stride;
  const size_t n = static_cast<size_t>(g.cols) * g.rows;
  g.point.resize(n);
  g.normal.resize(n);
  g.valid.assign(n, 0);
  const int s = o.stride, h = o.stride / 2;
  for (int gy = 0; gy < g.rows; ++gy) {
    for (int gx = 0; gx < g.cols; ++gx) {
      const int u = gx * s + h, v = gy * s + h;
      const double z = depth_at(d, u, v);
      if (z <= 0 || z > o.max_depth_m) continue;
      // Normal from the neighbours a stride away on each side; none across a depth edge.
      const double zl = depth_at(d, u - s, v), zr = depth_at(d, u + s, v);
      const double zu = depth_at(d, u, v - s), zd = depth_at(d, u, v + s);
      const double edge = 0.05 + 0.05 * z;
      if (zl <= 0 || zr <= 0 || zu <= 0 || zd <= 0) continue;
      if (std::abs(zl - z) > edge || std::abs(zr - z) > edge || std::abs(zu - z) > edge ||
          std::abs(zd - z) > edge)
        continue;
      const Eigen::Vector3d p = backproject(k, u, v, z);
      const Eigen::Vector3d pl = backproject(k, u - s, v, zl), pr = backproject(k, u + s, v, zr);
      const Eigen::Vector3d pu = backproject(k, u, v - s, zu), pd = backproject(k, u, v + s, zd);
      const Eigen::Vector3d du = pr - pl, dv = pd - pu;
      // Not on a crease (wall meets floor): there the neighbours lie on two planes, the
      // normal on neither, and it would tie motion along both to the residual.
      // Depth noise bends a plane too: up to 4 sigma of it is allowed on top.
      const double noise = 4 * (o.sigma_a_m + o.sigma_b * z * z);
      if ((pr + pl - 2 * p).norm() > o.max_bend * du.norm() + noise ||
          (pd + pu - 2 * p).norm() > o.max_bend * dv.norm() + noise)
        continue;
      Eigen::Vector3d nrm = du.cross(dv);
      if (!(nrm.norm() > 1e-12)) continue;
      nrm.normalize();
      if (nrm.dot(p) > 0) nrm = -nrm;  // facing the camera
      const size_t i = static_cast<size_t>(gy) * g.cols + gx;
      g.point[i] = p;
      g.normal[i] = nrm;
      g.valid[i] = 1;
    }
  }
  return g;
}

// The depth at sub-pixel (u, v) by bilinear interpolation; 0 when a corner has none or they
// straddle a depth edge.
double depth_bilinear(const cv::Mat& d, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= d.cols || v0 + 1 >= d.rows) return 0;
  const double z00 = d.at<float>(v0, u0), z10 = d.at<float>(v0, u0 + 1);
  const double z01 = d.at<float>(v0 + 1, u0), z11 = d.at<float>(v0 + 1, u0 + 1);
  const double lo = std::min({z00, z10, z01, z11}), hi = std::max({z00, z10, z01, z11});
  if (!(lo > 0) || hi - lo > 0.05 + 0.05 * lo) return 0;
  const double a = u - u0, b = v - v0;
  return (1 - b) * ((1 - a) * z00 + a * z10) + b * ((1 - a) * z01 + a * z11);
}

// Rotations counted as the displacement they cause at the points' mean depth `length_m`, so
// that metres and radians weigh alike: H's coordinates scaled by this.
Vector6d length_scale(double length_m) {
  Vector6d scale;
  scale << 1, 1, 1, 1 / length_m, 1 / length_m, 1 / length_m;
  return scale;
}

// Keeps the directions the geometry constrains (eigenvalues of H at least `ratio` of the
// largest) and drops the rest, whose information is only the depth noise tilting the
// normals ("solution remapping", Zhang et al., ICRA 2016): along a plain corridor the
// motion stays the prior's instead of following noise.
void drop_degenerate(Matrix6d& H, Vector6d& g, double ratio, double length_m) {
  const Vector6d scale = length_scale(length_m);
  const Matrix6d Hs = scale.asDiagonal() * H * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(Hs);
  const Vector6d lambda = es.eigenvalues();
  Matrix6d kept = Matrix6d::Zero(), projector = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (!(lambda(i) >= ratio * lambda(5))) continue;
    const Vector6d v = es.eigenvectors().col(i);
    kept += lambda(i) * v * v.transpose();
    projector += v * v.transpose();
  }
  const Vector6d unscale = scale.cwiseInverse();
  H = unscale.asDiagonal() * kept * unscale.asDiagonal();
  g = unscale.asDiagonal() * projector * scale.asDiagonal() * g;
}

// The bin of an eigenvector v (IcpInflation), -1 when weaker than the last decade.
int bin_of(double lambda, double lambda_max, const Vector6d& v) {
  if (!(lambda > 0) || !(lambda_max > 0)) return -1;
  const int d = static_cast<int>(std::floor(-std::log10(std::min(1.0, lambda / lambda_max))));
  if (d < 0 || d >= IcpInflation::kDecades) return -1;
  int axis = 0;
  v.cwiseAbs().maxCoeff(&axis);
  return IcpInflation::bin(axis, d);
}

}  // namespace

void IcpInflation::apply(Matrix6d& H, double length_m) const {
  const Vector6d scale = length_scale(length_m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(scale.asDiagonal() * H * scale.asDiagonal());
  const Vector6d lambda = es.eigenvalues();
  Matrix6d kept = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = es.eigenvectors().col(i);
    const int b = bin_of(lambda(i), lambda(5), v);
    if (b < 0 || !(k[static_cast<size_t>(b)] > 0)) continue;
    kept += lambda(i) / k[static_cast<size_t>(b)] * v * v.transpose();
  }
  const Vector6d unscale = scale.cwiseInverse();
  H = unscale.asDiagonal() * kept * unscale.asDiagonal();
}

void IcpCalibration::add(const DepthIcpResult& icp, const Eigen::Isometry3d& reference_motion,
                         const Matrix6d& reference_covariance) {
  if (!icp.ok || !(icp.mean_depth_m > 0) || !icp.information.allFinite()) return;
  const Vector6d scale = length_scale(icp.mean_depth_m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(scale.asDiagonal() * icp.information * scale.asDiagonal());
  const Vector6d unscale = scale.cwiseInverse();
  const Vector6d es_error = unscale.asDiagonal() * right_difference(reference_motion, icp.motion);
  const Matrix6d Cs = unscale.asDiagonal() * reference_covariance * unscale.asDiagonal();
  const Vector6d lambda = es.eigenvalues();
  for (int i = 0; i < 6; ++i) {
    const Vector6d v = es.eigenvectors().col(i);
    const int b = bin_of(lambda(i), lambda(5), v);
    if (b < 0) continue;
    const double e = v.dot(es_error);
    const Sample s{lambda(i) * e * e, lambda(i) * v.dot(Cs * v)};
    if (std::isfinite(s.z2) && std::isfinite(s.reference) && s.reference > 0)
      bins_[static_cast<size_t>(b)].push_back(s);
  }
}

IcpInflation IcpCalibration::inflation() const {
  IcpInflation out;
  std::vector<double> ratio;
  for (size_t b = 0; b < bins_.size(); ++b) {
    const std::vector<Sample>& s = bins_[b];
    if (s.size() < min_samples_ || s.empty()) continue;
    const auto median_at = [&](double k) {
      ratio.resize(s.size());
      for (size_t i = 0; i < s.size(); ++i) ratio[i] = s[i].z2 / (k + s[i].reference);
      return median_in_place(ratio);
    };
    ratio.resize(s.size());
    for (size_t i = 0; i < s.size(); ++i) ratio[i] = s[i].reference;
    const double floor_k = median_in_place(ratio);  // no better than the reference can check
    double lo = std::log(floor_k), hi = std::log(floor_k) + 80;
    if (median_at(floor_k) > kChi2MedianOneDof) {
      for (int it = 0; it < 100; ++it) {  // the median ratio falls as k grows
        const double mid = 0.5 * (lo + hi);
        (median_at(std::exp(mid)) > kChi2MedianOneDof ? lo : hi) = mid;
      }
    }
    out.k[b] = std::exp(lo);
  }
  return out;
}

DepthIcpResult align_depth(const cv::Mat& previous_depth_m, const cv::Mat& current_depth_m,
                           const CameraIntrinsics& k, const Eigen::Isometry3d& guess,
                           const Matrix6d& prior_information, const DepthIcpOptions& o,
                           const IcpInflation* inflation) {
  DepthIcpResult res;
  if (previous_depth_m.type() != CV_32F || current_depth_m.type() != CV_32F ||
      previous_depth_m.size() != current_depth_m.size() || o.stride < 1)
    return res;
  const PointGrid ref = point_grid(previous_depth_m, k, o);
  const PointGrid cur = point_grid(current_depth_m, k, o);
  Eigen::Isometry3d T = guess;
  Matrix6d H = Matrix6d::Zero();
  int used = 0;
  double depth_m = 0;
  for (int it = 0; it < o.iterations; ++it) {
    H.setZero();
    Vector6d g = Vector6d::Zero();
    used = 0;
    double depth_sum = 0;
    const Eigen::Matrix3d R = T.rotation();
    // The first iterations accept associations up to 4x further apart: a turn of 2 degrees
    // moves a wall 4 m away by 14 cm, and a tight gate there keeps only the points that
    // happened to move little (a biased start).
    const double gate = o.max_distance_m * std::max(1.0, 4.0 - it);
    for (size_t i = 0; i < cur.valid.size(); ++i) {
      if (!cur.valid[i]) continue;
      const Eigen::Vector3d& q = cur.point[i];
      const Eigen::Vector3d p = T * q;
      if (p.z() <= 0) continue;
      // Projective association: the previous surface where p projects, interpolated there
      // (so p and its match share a ray and a noisy normal cannot turn an offset along the
      // surface into a residual), with the normal of the nearest grid point.
      const double uf = k.fx * p.x() / p.z() + k.cx, vf = k.fy * p.y() / p.z() + k.cy;
      const int gx = static_cast<int>(std::floor(uf / ref.stride));
      const int gy = static_cast<int>(std::floor(vf / ref.stride));
      if (gx < 0 || gy < 0 || gx >= ref.cols || gy >= ref.rows) continue;
      const size_t j = static_cast<size_t>(gy) * ref.cols + gx;
      if (!ref.valid[j]) continue;
      const double z = depth_bilinear(ref.depth, uf, vf);
      if (z <= 0) continue;
      const Eigen::Vector3d diff = p - backproject(k, uf, vf, z);
      const Eigen::Vector3d& n = ref.normal[j];
      if (diff.norm() > gate || n.dot(R * cur.normal[i]) < o.min_normal_dot) continue;
      const double r = n.dot(diff);
      const double sigma = o.sigma_a_m + o.sigma_b * z * z;
      const double huber = std::abs(r) <= o.huber_m ? 1.0 : o.huber_m / std::abs(r);
      const double w = huber / (sigma * sigma);
      const Eigen::Vector3d m = R.transpose() * n;  // d r / d t, right perturbation
      Vector6d J;
      J << m, q.cross(m);
      H.noalias() += w * J * J.transpose();
      g.noalias() += w * r * J;
      ++used;
      depth_sum += z;
    }
    if (used < o.min_points) return res;
    depth_m = depth_sum / used;
    drop_degenerate(H, g, o.degenerate_ratio, depth_m);
    const Vector6d x = right_difference(guess, T);
    const Vector6d step = -(H + prior_information).ldlt().solve(g + prior_information * x);
    if (!step.allFinite()) return res;
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    D.translation() = step.head<3>();
    if (step.tail<3>().norm() > 0)
      D.linear() = Eigen::AngleAxisd(step.tail<3>().norm(), step.tail<3>().normalized()).toRotationMatrix();
    T = T * D;
    if (step.norm() < 1e-7) break;
  }
  // The solve weighs the geometry by JᵀJ (the inflation's floor, what the reference can check,
  // is not ICP's precision: against a tight prior it would miss a turn); what goes out is
  // calibrated.
  if (inflation && inflation->ready()) inflation->apply(H, depth_m);
  res.ok = true;
  res.motion = T;
  res.information = H;
  res.points = used;
  res.mean_depth_m = depth_m;
  res.min_eigenvalue = Eigen::SelfAdjointEigenSolver<Matrix6d>(H, Eigen::EigenvaluesOnly).eigenvalues()(0);
  return res;
}

}  // namespace wisp::vision
