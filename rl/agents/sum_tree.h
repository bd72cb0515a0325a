// SumTree: a binary tree over `capacity` non-negative values whose every node holds the sum of
// its leaves, so that changing a value and drawing an index with probability proportional to
// its value both take O(log capacity), the structure of proportional prioritized replay
// (Schaul et al. 2016, appendix B.2.1). Sums are kept in double and recomputed from the two
// children on every change, so they do not drift.
#ifndef GYMRPC_RL_AGENTS_SUM_TREE_H_
#define GYMRPC_RL_AGENTS_SUM_TREE_H_

#include <cstdint>
#include <vector>

namespace gymrpc::agents {

class SumTree {
 public:
  // `capacity` values, all 0.
  explicit SumTree(int64_t capacity);

  // value(index) <- value (>= 0), for 0 <= index < capacity().
  void Set(int64_t index, double value);
  double Get(int64_t index) const { return nodes_[leaves_ + index]; }
  // The sum of every value.
  double Total() const { return nodes_[1]; }
  // The index i whose value covers `mass`: sum(value(0 .. i-1)) <= mass < sum(value(0 .. i)),
  // for 0 <= mass < Total(). A mass at or beyond the total (rounding) gives the last index with
  // a positive value. Requires Total() > 0.
  int64_t Find(double mass) const;

  int64_t capacity() const { return capacity_; }

 private:
  int64_t capacity_;
  int64_t leaves_;             // a power of two >= capacity
  std::vector<double> nodes_;  // node 1 is the root, node i's children 2i and 2i + 1
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_SUM_TREE_H_
