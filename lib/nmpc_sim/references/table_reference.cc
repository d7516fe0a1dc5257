#include "nmpc_sim/references/table_reference.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nmpc_sim/common/regular_file.h"

namespace nmpc {

void InterpolateRows(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double t,
                     Eigen::VectorXd* out) {
  const int K = static_cast<int>(times.size());
  if (K == 0) throw std::logic_error("InterpolateRows: empty table");
  if (t <= times(0) || K == 1) {
    *out = values.row(0).transpose();
    return;
  }
  if (t >= times(K - 1)) {
    *out = values.row(K - 1).transpose();
    return;
  }
  const double* begin = times.data();
  const int hi = static_cast<int>(std::upper_bound(begin, begin + K, t) - begin);
  const int lo = hi - 1;
  const double w = (t - times(lo)) / (times(hi) - times(lo));
  *out = ((1.0 - w) * values.row(lo) + w * values.row(hi)).transpose();
}

TableReference::TableReference(int nx, int nu, Eigen::VectorXd times, Eigen::MatrixXd states,
                               Eigen::MatrixXd controls)
    : nx_(nx),
      nu_(nu),
      times_(std::move(times)),
      states_(std::move(states)),
      controls_(std::move(controls)) {}

void TableReference::State(double t, Eigen::VectorXd* x) const {
  if (states_.size() == 0) {
    *x = Eigen::VectorXd::Zero(nx_);
    return;
  }
  InterpolateRows(times_, states_, t, x);
}

void TableReference::Control(double t, Eigen::VectorXd* u) const {
  if (controls_.size() == 0) {
    *u = Eigen::VectorXd::Zero(nu_);
    return;
  }
  InterpolateRows(times_, controls_, t, u);
}

CsvTable ReadCsvTable(const std::string& path) {
  const std::string text = ReadRegularFile(path, CsvTableLimits::kMaxBytes);
  auto fail = [&](int line_number, const std::string& message) {
    throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + message);
  };
  CsvTable table;
  int line_number = 0;
  std::vector<double> values;  // row-major
  long num_rows = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (!s.empty() && s.back() == ',') cells.push_back("");  // a trailing empty cell
    return cells;
  };
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find('\0') != std::string::npos) fail(line_number, "a NUL byte in the table");
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[line.find_first_not_of(" \t")] == '#') continue;
    auto cells = split(line);
    if (table.header.empty()) {
      if (static_cast<long>(cells.size()) > CsvTableLimits::kMaxColumns)
        fail(line_number, "more than " + std::to_string(CsvTableLimits::kMaxColumns) + " columns");
      for (size_t c = 0; c < cells.size(); ++c) {
        const std::string& name = cells[c];
        if (name.empty()) fail(line_number, "column " + std::to_string(c + 1) + " has no name");
        for (unsigned char ch : name)
          if (ch < 0x20 || ch == 0x7f || ch >= 0x80)
            fail(line_number, "column " + std::to_string(c + 1) +
                                  ": expected a name of printable ASCII characters");
        for (size_t p = 0; p < c; ++p)
          if (cells[p] == name)
            fail(line_number, "column '" + name + "' appears twice (columns " +
                                  std::to_string(p + 1) + " and " + std::to_string(c + 1) + ")");
      }
      table.header = cells;
      continue;
    }
    if (cells.size() != table.header.size())
      fail(line_number, "expected " + std::to_string(table.header.size()) + " columns, found " +
                            std::to_string(cells.size()));
    if (num_rows == CsvTableLimits::kMaxRows)
      fail(line_number, "more than " + std::to_string(CsvTableLimits::kMaxRows) + " data rows");
    for (size_t c = 0; c < cells.size(); ++c) {
      size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cells[c].size() || cells[c].empty() || !std::isfinite(v)) {
        std::string shown = cells[c].size() > 40 ? cells[c].substr(0, 40) + "..." : cells[c];
        for (char& ch : shown)
          if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f)
            ch = '?';
        fail(line_number,
             "column '" + table.header[c] + "': expected a finite number, found '" + shown + "'");
      }
      values.push_back(v);
    }
    ++num_rows;
  }
  if (table.header.empty()) throw std::runtime_error(path + ": empty file (expected a header)");
  const Eigen::Index cols = static_cast<Eigen::Index>(table.header.size());
  table.rows =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          values.data(), num_rows, cols);
  return table;
}

}  // namespace nmpc
