#include "outputs/ate_errors_csv.hpp"

#include <sstream>

#include "outputs/number_format.hpp"
#include "wisp/text_reader.hpp"

namespace wisp {
namespace {

constexpr const char* kHeader = "time_s,error_m,ref_x_m,ref_y_m,ref_z_m,est_x_m,est_y_m,est_z_m";
// 17 significant digits: a double read back is the double written.
constexpr int kDigits = 17;

}  // namespace

std::string ate_errors_csv(const AteResult& ate) {
  std::ostringstream out;
  out << kHeader << "\n";
  for (size_t i = 0; i < ate.errors.size(); ++i) {
    const Eigen::Vector3d& r = ate.reference[i].pose.t;
    const Eigen::Vector3d& e = ate.aligned_estimate[i].pose.t;
    out << format_general(ate.times[i], kDigits) << ',' << format_general(ate.errors[i], kDigits);
    for (const Eigen::Vector3d* p : {&r, &e})
      for (int k = 0; k < 3; ++k) out << ',' << format_general((*p)[k], kDigits);
    out << '\n';
  }
  return out.str();
}

AteErrorSeries read_ate_errors_csv(const std::string& path) {
  TextReader reader(path);
  std::string line;
  if (!reader.next(line) || trim(line) != kHeader)
    reader.fail(std::string("expected the header '") + kHeader + "'");
  AteErrorSeries series;
  static const char* kNames[] = {"time_s",  "error_m", "ref_x_m", "ref_y_m",
                                 "ref_z_m", "est_x_m", "est_y_m", "est_z_m"};
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    const LineFields fields(reader, split_fields(line, ','));
    if (fields.size() != 8) reader.fail("expected 8 fields (" + std::string(kHeader) + "), found " +
                                        std::to_string(fields.size()));
    double v[8];
    for (size_t i = 0; i < 8; ++i) v[i] = fields.number(i, kNames[i]);
    series.times.push_back(v[0]);
    series.errors.push_back(v[1]);
    series.reference.emplace_back(v[2], v[3], v[4]);
    series.aligned_estimate.emplace_back(v[5], v[6], v[7]);
  }
  return series;
}

}  // namespace wisp
