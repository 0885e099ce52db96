// Private helper: a small CSV reader for the kinematics tables (comma-separated, a header row,
// '#' comment lines and blank lines skipped, CRLF tolerated) whose errors name file and line.
#pragma once

#include <string>
#include <vector>

namespace vqgrasp::kinematics::detail {

struct CsvRow {
  long line = 0;  ///< 1-based line number in the file
  std::vector<std::string> fields;
};

class CsvTable {
 public:
  /// Reads `path` and checks that its header is exactly `expected_header`.
  CsvTable(const std::string& path, const std::vector<std::string>& expected_header);

  const std::vector<CsvRow>& rows() const { return rows_; }
  const std::string& path() const { return path_; }
  /// The field of `column` as a finite number; FileError naming file, line and column otherwise.
  double number(const CsvRow& row, std::size_t column) const;
  const std::string& text(const CsvRow& row, std::size_t column) const {
    return row.fields[column];
  }

 private:
  std::string path_;
  std::vector<std::string> header_;
  std::vector<CsvRow> rows_;
};

}  // namespace vqgrasp::kinematics::detail
