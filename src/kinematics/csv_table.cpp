// Reading the kinematics CSV tables with file:line errors.
#include "csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp::kinematics::detail {
namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) {
    const auto first = field.find_first_not_of(" \t");
    const auto last = field.find_last_not_of(" \t");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string joined(const std::vector<std::string>& fields) {
  std::string out;
  for (const std::string& f : fields) out += (out.empty() ? "" : ",") + f;
  return out;
}
}  // namespace

CsvTable::CsvTable(const std::string& path, const std::vector<std::string>& expected_header)
    : path_(path), header_(expected_header) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "cannot open for reading");
  std::string line;
  long number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::vector<std::string> fields = split(line);
    if (!have_header) {
      if (fields != expected_header)
        throw FileError(path, "header '" + line + "' is not '" + joined(expected_header) + "'",
                        number);
      have_header = true;
      continue;
    }
    if (fields.size() != expected_header.size())
      throw FileError(path,
                      "expected " + std::to_string(expected_header.size()) + " fields, found " +
                          std::to_string(fields.size()),
                      number);
    rows_.push_back(CsvRow{number, std::move(fields)});
  }
  if (!have_header) throw FileError(path, "no header line '" + joined(expected_header) + "'");
}

double CsvTable::number(const CsvRow& row, std::size_t column) const {
  const std::string& field = row.fields[column];
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || *end != '\0' || !std::isfinite(value))
    throw FileError(path_, "column " + header_[column] + ": '" + field + "' is not a finite number",
                    row.line);
  return value;
}

}  // namespace vqgrasp::kinematics::detail
