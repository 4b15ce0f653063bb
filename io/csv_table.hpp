// rockcut: a CSV file of named columns, read whole (disc and bond files, the outputs the
// verification suite measures). Errors name the file, the line and the column.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rockcut {

class CsvTable {
 public:
  // Reads path: a header line of column names, then data lines; blank lines and lines
  // starting with '#' are skipped. With `known` non-empty, other columns are refused.
  explicit CsvTable(const std::string& path, const std::vector<std::string>& known = {});

  size_t rows() const { return rows_.size(); }
  bool has(const std::string& column) const { return col_.count(column) > 0; }
  const std::string& text(size_t row, const std::string& column) const;
  double number(size_t row, const std::string& column) const;  // a finite number
  uint32_t id(size_t row, const std::string& column) const;    // an integer in [0, 2^32)
  // A whole column of numbers.
  std::vector<double> column(const std::string& name) const;
  // Throws std::runtime_error naming the file, the row's line and the column.
  [[noreturn]] void fail(size_t row, const std::string& column, const std::string& why) const;
  const std::string& path() const { return path_; }

 private:
  size_t index(const std::string& column) const;
  std::string path_;
  std::map<std::string, size_t> col_;
  std::vector<int> line_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace rockcut
