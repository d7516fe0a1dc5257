#include "nmpc_sim/ocp/sparsity_pattern.h"

#include <map>
#include <stdexcept>

namespace nmpc {

int SparsityPattern::AddBlock(const std::vector<int>& rows, const std::vector<int>& cols,
                              const Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>& mask) {
  if (finalized_) throw std::logic_error("SparsityPattern::AddBlock after Finalize");
  if (lower_triangle_ && rows != cols)
    throw std::logic_error("SparsityPattern: a symmetric block needs rows == cols");
  const int nr = static_cast<int>(rows.size()), nc = static_cast<int>(cols.size());
  if (mask.size() != 0 && (mask.rows() != nr || mask.cols() != nc))
    throw std::logic_error("SparsityPattern: mask size mismatch");
  Block b;
  b.num_rows = nr;
  b.num_cols = nc;
  b.global_rows = rows;
  b.global_cols = cols;
  b.keep.assign(static_cast<size_t>(nr) * nc, 1);
  for (int a = 0; a < nr; ++a)
    for (int c = 0; c < nc; ++c) {
      bool keep = mask.size() == 0 || mask(a, c);
      if (lower_triangle_ && rows[a] < cols[c]) keep = false;
      b.keep[static_cast<size_t>(a) * nc + c] = keep ? 1 : 0;
    }
  blocks_.push_back(std::move(b));
  return static_cast<int>(blocks_.size()) - 1;
}

void SparsityPattern::Finalize() {
  if (finalized_) return;
  std::map<std::pair<int, int>, int> slots;
  for (Block& b : blocks_) {
    b.slot.assign(b.keep.size(), -1);
    for (int a = 0; a < b.num_rows; ++a)
      for (int c = 0; c < b.num_cols; ++c) {
        const size_t i = static_cast<size_t>(a) * b.num_cols + c;
        if (!b.keep[i]) continue;
        const std::pair<int, int> key(b.global_rows[a], b.global_cols[c]);
        auto it = slots.find(key);
        if (it == slots.end()) {
          it = slots.emplace(key, static_cast<int>(rows_.size())).first;
          rows_.push_back(key.first);
          cols_.push_back(key.second);
        }
        b.slot[i] = it->second;
      }
  }
  finalized_ = true;
}

void SparsityPattern::Add(int block, const Eigen::Ref<const Eigen::MatrixXd>& local, double scale,
                          double* values) const {
  const Block& b = blocks_[block];
  for (int a = 0; a < b.num_rows; ++a) {
    const int* slot = b.slot.data() + static_cast<size_t>(a) * b.num_cols;
    for (int c = 0; c < b.num_cols; ++c)
      if (slot[c] >= 0) values[slot[c]] += scale * local(a, c);
  }
}

}  // namespace nmpc
