#include "rl/train/progress_line.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gymrpc::train {

ProgressLine::ProgressLine(bool enabled, std::FILE* out) : enabled_(enabled), out_(out) {}

ProgressLine::~ProgressLine() {
  if (enabled_ && drawn_) std::fputc('\n', out_);
}

void ProgressLine::Update(int64_t episode, int64_t steps, double recent_mean_return,
                          const std::map<std::string, double>& metrics, bool force) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  drawn_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  std::string line = absl::StrFormat("episode %d  steps %d  mean return(100) %.2f", episode, steps,
                                     recent_mean_return);
  for (const auto& [name, value] : metrics) absl::StrAppendFormat(&line, "  %s %.4g", name, value);
  if (latest_evaluation_) {
    absl::StrAppendFormat(&line, "  eval %.2f (best %.2f)", *latest_evaluation_, best_evaluation_);
  }
  absl::StrAppendFormat(&line, "  %.0f steps/s", seconds > 0 ? steps / seconds : 0.0);
  // "\r" returns to the line's start, "\x1b[K" clears what a longer line left behind.
  std::fprintf(out_, "\r%s\x1b[K", line.c_str());
  std::fflush(out_);
}

void ProgressLine::ShowEvaluations(double latest_mean_return, double best_mean_return) {
  latest_evaluation_ = latest_mean_return;
  best_evaluation_ = best_mean_return;
}

}  // namespace gymrpc::train
