// RecentMean: the mean of the last values added (a ring), for the agents' loss metrics.
#ifndef GYMRPC_RL_AGENTS_RECENT_MEAN_H_
#define GYMRPC_RL_AGENTS_RECENT_MEAN_H_

#include <vector>

namespace gymrpc::agents {

class RecentMean {
 public:
  // Keeps the last `capacity` (>= 1) values; reserves them at once, so Add never allocates.
  explicit RecentMean(int capacity = 100) : capacity_(capacity) { values_.reserve(capacity); }

  void Add(double value) {
    if (static_cast<int>(values_.size()) < capacity_) {
      values_.push_back(value);
    } else {
      values_[next_] = value;
    }
    next_ = (next_ + 1) % capacity_;
  }

  // 0 before the first Add.
  double Mean() const {
    if (values_.empty()) return 0.0;
    double sum = 0.0;
    for (double v : values_) sum += v;
    return sum / static_cast<double>(values_.size());
  }

 private:
  int capacity_;
  std::vector<double> values_;
  int next_ = 0;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_RECENT_MEAN_H_
