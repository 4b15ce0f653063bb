// rockcut: CSV files of named columns.
#include "io/csv_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rockcut {
namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

CsvTable::CsvTable(const std::string& p, const std::vector<std::string>& known) : path_(p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p + ": cannot open");
  std::string line;
  int ln = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++ln;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> f = split(t);
    const std::string where = p + ":" + std::to_string(ln) + ": ";
    if (!header) {
      for (size_t k = 0; k < f.size(); ++k) {
        if (!known.empty() && std::find(known.begin(), known.end(), f[k]) == known.end()) {
          std::string all;
          for (const auto& n : known) all += (all.empty() ? "" : ", ") + n;
          throw std::runtime_error(where + "unknown column '" + f[k] +
                                   "'; expected some of: " + all);
        }
        if (!col_.emplace(f[k], k).second)
          throw std::runtime_error(where + "column '" + f[k] + "' given twice");
      }
      header = true;
      continue;
    }
    if (f.size() != col_.size())
      throw std::runtime_error(where + std::to_string(f.size()) + " fields for " +
                               std::to_string(col_.size()) + " columns");
    rows_.push_back(std::move(f));
    line_.push_back(ln);
  }
  if (!header) throw std::runtime_error(p + ": no header line (column names)");
}

size_t CsvTable::index(const std::string& c) const {
  auto it = col_.find(c);
  if (it == col_.end()) throw std::runtime_error(path_ + ": no column '" + c + "'");
  return it->second;
}

void CsvTable::fail(size_t row, const std::string& c, const std::string& why) const {
  throw std::runtime_error(path_ + ":" + std::to_string(row < line_.size() ? line_[row] : 0) +
                           ": column '" + c + "': " + why);
}

const std::string& CsvTable::text(size_t row, const std::string& c) const {
  return rows_.at(row)[index(c)];
}

double CsvTable::number(size_t row, const std::string& c) const {
  const std::string& s = text(row, c);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end || !std::isfinite(v)) fail(row, c, "'" + s + "' is not a number");
  return v;
}

uint32_t CsvTable::id(size_t row, const std::string& c) const {
  const double v = number(row, c);
  if (v < 0 || v > 4294967295.0 || v != std::floor(v))
    fail(row, c, "'" + text(row, c) + "' is not a disc id (an integer >= 0)");
  return uint32_t(v);
}

std::vector<double> CsvTable::column(const std::string& name) const {
  std::vector<double> v(rows_.size());
  for (size_t r = 0; r < rows_.size(); ++r) v[r] = number(r, name);
  return v;
}

}  // namespace rockcut
