#include "datalog.hpp"

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::herolab {
namespace {

const char* const kLayout =
    "temp_step, temp_sec, temp_nsec, robot_pos_x, robot_pos_y, robot_w_x, robot_w_y, "
    "robot_w_z, robot_w_w, theta_p, UL/UR/LL/LR/C_level, UL/UR/LL/LR/C_level_a";
const char* const kFiltered[kAntennas] = {"UL_level", "UR_level", "LL_level", "LR_level",
                                          "C_level"};
const char* const kRaw[kAntennas] = {"UL_level_a", "UR_level_a", "LL_level_a", "LR_level_a",
                                     "C_level_a"};
constexpr size_t kColumns = 20;

DatalogRow parse_row(const LineFields& f) {
  f.expect_at_least(kColumns, kLayout);
  DatalogRow r;
  const int64_t sec = f.integer(1, "temp_sec");
  const int64_t nsec = f.integer(2, "temp_nsec");
  if (nsec < 0 || nsec >= 1000000000)
    f.fail(2, "temp_nsec", "expected 0..999999999 ns, found " + std::to_string(nsec));
  r.t = static_cast<double>(sec) + static_cast<double>(nsec) * 1e-9;
  const double x = f.number(3, "robot_pos_x"), y = f.number(4, "robot_pos_y");
  const Eigen::Quaterniond q(f.number(8, "robot_w_w"), f.number(5, "robot_w_x"),
                             f.number(6, "robot_w_y"), f.number(7, "robot_w_z"));
  if (q.norm() < 1e-6) f.fail(5, "robot_w_x", "expected a unit quaternion, found all zeros");
  r.pose = Pose3(Eigen::Vector3d(x, y, 0), q);
  for (size_t k = 0; k < kAntennas; ++k) {
    r.filtered[k] = f.number(10 + k, kFiltered[k]);
    r.raw[k] = f.number(15 + k, kRaw[k]);
  }
  return r;
}

}  // namespace

std::vector<DatalogRow> read_datalog(const std::string& path) {
  TextReader reader(path);
  std::string line;
  if (!reader.next(line))
    throw DataError(path + ": empty file, expected a herolab datalog header 'temp_step ...'");
  const auto header = split_whitespace(line);
  if (header.empty() || header[0] != "temp_step")
    reader.fail("expected the header line 'temp_step temp_sec temp_nsec ...', found '" +
                line.substr(0, 60) + "'");
  std::vector<DatalogRow> rows;
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    DatalogRow r = parse_row(LineFields(reader, split_whitespace(line)));
    if (!rows.empty() && r.t < rows.back().t)
      reader.fail("columns 2-3 (temp_sec, temp_nsec): time goes backwards: " +
                  std::to_string(r.t) + " s after " + std::to_string(rows.back().t) + " s");
    rows.push_back(r);
  }
  return rows;
}

}  // namespace wisp::herolab
