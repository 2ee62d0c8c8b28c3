#pragma once
/// A numeric CSV file (as mrac-record writes): a header row, then rows of numbers.
#include <map>
#include <string>
#include <vector>

#include "mrac/common/error.hpp"

namespace mrac::report {

class CsvTable {
 public:
  /// Loads `path`; non-numeric cells read as NaN. A missing file is an error naming it.
  static Result<CsvTable> load(const std::string& path);

  /// The index of `column`, or an error naming the file and the column.
  Result<std::size_t> column(const std::string& name) const;
  const std::vector<std::vector<double>>& rows() const { return rows_; }

 private:
  std::string path_;
  std::map<std::string, std::size_t> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace mrac::report
