// ProgressLine: one line on a terminal, rewritten in place a few times a second, with where a
// training run is (episode, steps, recent mean return, exploration, the latest and the best
// evaluation, speed).
#ifndef GYMRPC_RL_TRAIN_PROGRESS_LINE_H_
#define GYMRPC_RL_TRAIN_PROGRESS_LINE_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

namespace gymrpc::train {

class ProgressLine {
 public:
  // Writes to `out` (stderr by default) when `enabled`.
  explicit ProgressLine(bool enabled, std::FILE* out = stderr);
  // Ends the line.
  ~ProgressLine();

  // Redraws at most every 250 ms (always with `force`).
  void Update(int64_t episode, int64_t steps, double recent_mean_return,
              const std::map<std::string, double>& metrics, bool force = false);
  // The mean returns of the latest evaluation and of the best so far, shown from the next
  // Update on.
  void ShowEvaluations(double latest_mean_return, double best_mean_return);

 private:
  using Clock = std::chrono::steady_clock;

  bool enabled_;
  std::FILE* out_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
  bool drawn_ = false;
  std::optional<double> latest_evaluation_;
  double best_evaluation_ = 0.0;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_PROGRESS_LINE_H_
