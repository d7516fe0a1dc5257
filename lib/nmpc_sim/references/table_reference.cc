#include "nmpc_sim/references/table_reference.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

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
    : nx_(nx), nu_(nu), times_(std::move(times)), states_(std::move(states)),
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
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  CsvTable table;
  std::string line;
  int line_number = 0;
  std::vector<std::vector<double>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    return cells;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line[line.find_first_not_of(" \t")] == '#') continue;
    auto cells = split(line);
    if (table.header.empty()) {
      table.header = cells;
      continue;
    }
    if (cells.size() != table.header.size())
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": expected " +
                               std::to_string(table.header.size()) + " columns, found " +
                               std::to_string(cells.size()));
    std::vector<double> row;
    for (size_t c = 0; c < cells.size(); ++c) {
      size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cells[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != cells[c].size() || cells[c].empty() || !std::isfinite(v))
        throw std::runtime_error(path + ":" + std::to_string(line_number) + ": column '" +
                                 table.header[c] + "': expected a finite number, found '" +
                                 cells[c] + "'");
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (table.header.empty()) throw std::runtime_error(path + ": empty file (expected a header)");
  table.rows.resize(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(table.header.size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) table.rows(r, c) = rows[r][c];
  return table;
}

}  // namespace nmpc
