#include "csv_table.hpp"

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace mrac::report {

Result<CsvTable> CsvTable::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return fail(path + ": cannot open the recording file");
  }
  CsvTable table;
  table.path_ = path;
  std::string line;
  if (!std::getline(in, line)) {
    return fail(path + ": empty file (no header row)");
  }
  std::stringstream header(line);
  std::string cell;
  for (std::size_t i = 0; std::getline(header, cell, ','); ++i) {
    table.columns_[cell] = i;
  }
  while (std::getline(in, line)) {
    std::vector<double> row;
    row.reserve(table.columns_.size());
    std::stringstream cells(line);
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(end != cell.c_str() ? v : std::numeric_limits<double>::quiet_NaN());
    }
    if (row.size() >= table.columns_.size()) {
      table.rows_.push_back(std::move(row));
    }
  }
  return table;
}

Result<std::size_t> CsvTable::column(const std::string& name) const {
  const auto it = columns_.find(name);
  if (it == columns_.end()) {
    return fail(path_ + ": no column '" + name + "'");
  }
  return it->second;
}

}  // namespace mrac::report
