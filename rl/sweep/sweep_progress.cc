#include "rl/sweep/sweep_progress.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gymrpc::sweep {

std::string FormatDuration(double seconds) {
  const auto total = static_cast<int64_t>(std::llround(std::max(seconds, 0.0)));
  const int64_t hours = total / 3600;
  const int64_t minutes = total / 60 % 60;
  if (hours > 0) return absl::StrFormat("%dh%02dm%02ds", hours, minutes, total % 60);
  if (minutes > 0) return absl::StrFormat("%dm%02ds", minutes, total % 60);
  return absl::StrFormat("%ds", total);
}

SweepProgress::SweepProgress(int64_t runs, bool enabled, std::FILE* out)
    : runs_(runs), enabled_(enabled), out_(out) {}

SweepProgress::~SweepProgress() {
  std::lock_guard<std::mutex> lock(mu_);
  if (drawn_) std::fputc('\n', out_);
}

void SweepProgress::RunStarted() {
  std::lock_guard<std::mutex> lock(mu_);
  ++running_;
  Draw();
}

void SweepProgress::RunEnded(bool ok, const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  --running_;
  ++done_;
  if (!ok) ++failed_;
  Clear();
  std::fprintf(out_, "%s\n", line.c_str());
  Draw();
}

void SweepProgress::Log(const std::string& line) {
  std::lock_guard<std::mutex> lock(mu_);
  Clear();
  std::fprintf(out_, "%s\n", line.c_str());
  Draw();
}

void SweepProgress::Tick() {
  std::lock_guard<std::mutex> lock(mu_);
  Draw();
}

void SweepProgress::Clear() {
  if (drawn_) std::fputs("\r\033[K", out_);
  drawn_ = false;
}

void SweepProgress::Draw() {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  std::string line = absl::StrCat("sweep: ", done_, "/", runs_, " runs done");
  if (failed_ > 0) absl::StrAppend(&line, " (", failed_, " failed)");
  absl::StrAppend(&line, ", ", running_, " running, ", FormatDuration(elapsed), " elapsed");
  if (done_ > 0 && done_ < runs_) {
    // The runs left take about their share of the time so far, at the pace so far.
    const double left = elapsed / static_cast<double>(done_) * static_cast<double>(runs_ - done_);
    absl::StrAppend(&line, ", about ", FormatDuration(left), " left");
  }
  std::fprintf(out_, "\r\033[K%s", line.c_str());
  std::fflush(out_);
  drawn_ = true;
}

}  // namespace gymrpc::sweep
