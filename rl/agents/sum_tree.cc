#include "rl/agents/sum_tree.h"

#include <cassert>

namespace gymrpc::agents {

SumTree::SumTree(int64_t capacity) : capacity_(capacity), leaves_(1) {
  while (leaves_ < capacity) leaves_ *= 2;
  nodes_.assign(2 * leaves_, 0.0);
}

void SumTree::Set(int64_t index, double value) {
  assert(index >= 0 && index < capacity_ && value >= 0.0);
  int64_t node = leaves_ + index;
  nodes_[node] = value;
  for (node /= 2; node >= 1; node /= 2) nodes_[node] = nodes_[2 * node] + nodes_[2 * node + 1];
}

int64_t SumTree::Find(double mass) const {
  assert(Total() > 0.0);
  int64_t node = 1;
  while (node < leaves_) {
    const int64_t left = 2 * node;
    if (mass < nodes_[left] || nodes_[left + 1] <= 0.0) {
      node = left;
    } else {
      mass -= nodes_[left];
      node = left + 1;
    }
  }
  return node - leaves_;
}

}  // namespace gymrpc::agents
