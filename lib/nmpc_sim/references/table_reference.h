#pragma once
// A tabulated reference: columns of states and/or controls against time,
// linearly interpolated, clamped to the first/last row outside the table
// (like numpy/jax interp; spec section 6).

#include <cstddef>
#include <string>
#include <vector>

#include "nmpc_sim/references/reference.h"

namespace nmpc {

/// Piecewise-linear interpolation of the rows of `values` on strictly
/// increasing `times`, clamped at the ends.
void InterpolateRows(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double t,
                     Eigen::VectorXd* out);

class TableReference final : public Reference {
 public:
  /// `states` is K x nx (or 0 x 0 if absent), `controls` K x nu (or empty).
  TableReference(int nx, int nu, Eigen::VectorXd times, Eigen::MatrixXd states,
                 Eigen::MatrixXd controls);
  int num_states() const override { return nx_; }
  int num_controls() const override { return nu_; }
  bool has_state() const override { return states_.size() > 0; }
  bool has_control() const override { return controls_.size() > 0; }
  void State(double t, Eigen::VectorXd* x) const override;
  void Control(double t, Eigen::VectorXd* u) const override;
  const Eigen::VectorXd& times() const { return times_; }

 private:
  int nx_, nu_;
  Eigen::VectorXd times_;
  Eigen::MatrixXd states_;
  Eigen::MatrixXd controls_;
};

struct CsvTable {
  std::vector<std::string> header;
  Eigen::MatrixXd rows;
};

/// Limits of ReadCsvTable, checked before the data are kept.
struct CsvTableLimits {
  static constexpr std::size_t kMaxBytes = std::size_t{32} << 20;  ///< file size: 32 MiB
  static constexpr long kMaxRows = 1000000;                        ///< data rows
  static constexpr long kMaxColumns = 1000;
};

/// Reads a numeric CSV with one header line (blank lines and lines starting
/// with '#' are skipped). Throws std::runtime_error with "file:line: message"
/// on a malformed file: not a regular file (a FIFO, a device, a directory are
/// refused before reading), larger than the limits, a NUL byte, a column name
/// that is empty, not printable or repeated, a row of another width, or a cell
/// that is not a finite number.
CsvTable ReadCsvTable(const std::string& path);

}  // namespace nmpc
