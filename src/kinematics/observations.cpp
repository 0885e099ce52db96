// Observation CSV files of the camera-to-robot calibration.
#include "vqgrasp/kinematics/observations.hpp"

#include <fstream>
#include <iomanip>

#include "csv_table.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics {
namespace {
const std::vector<std::string> kHeader{"cx", "cy", "cz", "cqx", "cqy", "cqz", "cqw",
                                       "rx", "ry", "rz", "rqx", "rqy", "rqz", "rqw"};
}

std::vector<Observation> read_observations(const std::string& path) {
  const detail::CsvTable table(path, kHeader);
  std::vector<Observation> out;
  for (const detail::CsvRow& row : table.rows()) {
    Observation o;
    for (int i = 0; i < 7; ++i) {
      o.camera(i) = table.number(row, i);
      o.robot(i) = table.number(row, 7 + i);
    }
    if (o.camera.tail<4>().norm() < 1e-9 || o.robot.tail<4>().norm() < 1e-9)
      throw FileError(path, "quaternion is zero", row.line);
    out.push_back(o);
  }
  if (out.empty()) throw FileError(path, "no observations");
  return out;
}

void write_observations(const std::vector<Observation>& observations, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open for writing");
  for (std::size_t i = 0; i < kHeader.size(); ++i) out << (i ? "," : "") << kHeader[i];
  out << "\n" << std::setprecision(12);
  for (const Observation& o : observations) {
    for (int i = 0; i < 7; ++i) out << o.camera(i) << ",";
    for (int i = 0; i < 7; ++i) out << o.robot(i) << (i < 6 ? "," : "\n");
  }
  if (!out) throw FileError(path, "write failed");
}

}  // namespace vqgrasp::kinematics
