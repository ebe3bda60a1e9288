#include "outputs/aps_csv.hpp"

#include <cctype>
#include <limits>
#include <sstream>

#include "outputs/number_format.hpp"

namespace wisp {
namespace {

// RFC 4180: quote a field holding a comma, quote or line break, doubling inner quotes.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string num(double value) { return format_general(value, 10); }

void write_row(const LandmarkComparison& row, bool truth_columns, std::ostream& out) {
  const LandmarkEstimate& e = row.estimate;
  out << csv_field(e.id) << ',' << num(e.position.x()) << ',' << num(e.position.y()) << ','
      << num(e.position.z()) << ',' << num(e.p0_dbm) << ',' << num(e.eta) << ','
      << num(e.sigma_db) << ',' << num(e.covariance(0, 0)) << ',' << num(e.covariance(0, 1))
      << ',' << num(e.covariance(1, 1)) << ',' << e.observations;
  if (truth_columns) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Eigen::Vector3d truth = row.has_truth ? row.truth : Eigen::Vector3d::Constant(nan);
    out << ',' << num(truth.x()) << ',' << num(truth.y()) << ',' << num(truth.z()) << ','
        << num(row.error_m);
  }
  out << '\n';
}

}  // namespace

std::string aps_csv(const RunRecord& record, const std::vector<LandmarkComparison>& landmarks) {
  // The columns depend on whether truth exists at all, not per row, so a file has one schema.
  const bool truth_columns = !record.groundtruth_landmarks.empty();
  std::ostringstream out;
  out << "id,x,y,z,p0_dbm,eta,sigma_db,cov_xx,cov_xy,cov_yy,observations";
  if (truth_columns) out << ",gt_x,gt_y,gt_z,error_m";
  out << '\n';
  for (const LandmarkComparison& row : landmarks) write_row(row, truth_columns, out);
  return out.str();
}

std::string aps_csv(const RunRecord& record, const RunEvaluation& evaluation) {
  return aps_csv(record, evaluation.landmarks);
}

std::string sensor_landmarks_file(const std::string& instance) {
  std::string name = "landmarks_";
  for (char c : instance)
    name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ? c : '_';
  return name + ".csv";
}

}  // namespace wisp
