#include "bench/interleave.h"

#include <algorithm>
#include <chrono>

#include "common/status_macros.h"

namespace gymrpc::bench {
namespace {

// Runs `probe` `count` times, appending each timed call's duration to `out` when it is set.
absl::Status RunBlock(const Probe& probe, int count, std::vector<double>* out) {
  for (int i = 0; i < count; ++i) {
    if (probe.prepare) RETURN_IF_ERROR(probe.prepare());
    const auto start = std::chrono::steady_clock::now();
    RETURN_IF_ERROR(probe.run());
    const auto end = std::chrono::steady_clock::now();
    if (out) out->push_back(std::chrono::duration<double, std::micro>(end - start).count());
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<InterleavedSamples> MeasureInterleaved(const Probe& subject, const Probe& baseline,
                                                      const InterleaveOptions& options) {
  if (options.samples < 1 || options.block < 1 || options.warmup < 0) {
    return absl::InvalidArgumentError("samples and block must be positive, warmup not negative");
  }
  RETURN_IF_ERROR(RunBlock(subject, options.warmup, nullptr));
  RETURN_IF_ERROR(RunBlock(baseline, options.warmup, nullptr));

  InterleavedSamples samples;
  samples.subject_us.reserve(options.samples);
  samples.baseline_us.reserve(options.samples);
  for (int done = 0, block = 0; done < options.samples; done += options.block, ++block) {
    const int count = std::min(options.block, options.samples - done);
    const bool subject_first = block % 2 == 0;
    const Probe& first = subject_first ? subject : baseline;
    const Probe& second = subject_first ? baseline : subject;
    RETURN_IF_ERROR(
        RunBlock(first, count, subject_first ? &samples.subject_us : &samples.baseline_us));
    RETURN_IF_ERROR(
        RunBlock(second, count, subject_first ? &samples.baseline_us : &samples.subject_us));
  }
  return samples;
}

}  // namespace gymrpc::bench
