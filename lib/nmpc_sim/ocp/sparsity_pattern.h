#pragma once
// SparsityPattern: a fixed (row, col) triplet pattern assembled from dense
// local blocks, with a precomputed scatter map per block.
//
// Transcriptions evaluate their derivatives block by block (one interval's
// dense Jacobian or Hessian of a few stage variables) and scatter-add the
// local block into the solver's value array. The pattern is built once, at
// construction; Add() never allocates.
//
// In lower-triangle mode (Lagrangian Hessians) a block is symmetric over one
// list of global variables and only entries with global row >= col are kept;
// blocks may overlap, overlapping entries share one slot and accumulate.

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace nmpc {

class SparsityPattern {
 public:
  explicit SparsityPattern(bool lower_triangle) : lower_triangle_(lower_triangle) {}

  /// Registers the dense block rows x cols (global indices). `mask`, when
  /// non-empty, has size rows.size() x cols.size() and keeps only its true
  /// entries. In lower-triangle mode rows must equal cols. Returns a block id.
  int AddBlock(const std::vector<int>& rows, const std::vector<int>& cols,
               const Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>& mask = {});

  /// Assigns value slots (in order of first appearance). Call once.
  void Finalize();

  int num_nonzeros() const { return static_cast<int>(rows_.size()); }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }

  /// values[slot(a, b)] += scale * local(a, b) for every kept entry of `block`.
  void Add(int block, const Eigen::Ref<const Eigen::MatrixXd>& local, double scale,
           double* values) const;

 private:
  struct Block {
    int num_rows = 0, num_cols = 0;
    std::vector<int> global_rows, global_cols;
    std::vector<char> keep;  // row-major num_rows x num_cols
    std::vector<int> slot;   // row-major, -1 where not kept
  };
  bool lower_triangle_;
  bool finalized_ = false;
  std::vector<Block> blocks_;
  std::vector<int> rows_, cols_;
};

}  // namespace nmpc
