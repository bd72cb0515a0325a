// SweepProgress: how far a sweep is. One log line per run that ends (always, on stderr), and a
// live progress line over the whole sweep when enabled (runs done and failed, running, elapsed
// time and an estimate of the time left from the mean time of the runs done so far), which the
// log lines scroll above.
#ifndef GYMRPC_RL_SWEEP_SWEEP_PROGRESS_H_
#define GYMRPC_RL_SWEEP_SWEEP_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace gymrpc::sweep {

class SweepProgress {
 public:
  // `runs` will run in this process.
  SweepProgress(int64_t runs, bool enabled, std::FILE* out = stderr);
  // Ends the progress line.
  ~SweepProgress();

  void RunStarted();
  // Prints `line` and counts the run; thread-safe.
  void RunEnded(bool ok, const std::string& line);
  // A line for something else that happened (a lost server); thread-safe.
  void Log(const std::string& line);
  // Redraws the progress line (the elapsed time moves on).
  void Tick();

  int64_t done() const { return done_; }
  int64_t failed() const { return failed_; }

 private:
  using Clock = std::chrono::steady_clock;
  // Requires mu_.
  void Draw();
  void Clear();

  const int64_t runs_;
  const bool enabled_;
  std::FILE* out_;
  const Clock::time_point start_ = Clock::now();
  std::mutex mu_;
  int64_t running_ = 0;
  int64_t done_ = 0;
  int64_t failed_ = 0;
  bool drawn_ = false;
};

// 75 s as "1m15s", 3725 s as "1h02m05s".
std::string FormatDuration(double seconds);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_SWEEP_PROGRESS_H_
