// Times a subject and its baseline in alternating blocks, so that whatever else the (shared,
// noisy) machine does during the run slows both alike and their ratio stays meaningful even when
// the absolute times drift.
#ifndef GYMRPC_BENCH_INTERLEAVE_H_
#define GYMRPC_BENCH_INTERLEAVE_H_

#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gymrpc::bench {

// One operation to time. `run` is timed; `prepare`, when set, runs untimed before each `run`
// (e.g. a reset once the episode has ended).
struct Probe {
  std::function<absl::Status()> prepare;
  std::function<absl::Status()> run;
};

struct InterleaveOptions {
  // Untimed calls of each probe before any is timed (connections, caches, lazy allocations).
  int warmup = 1000;
  // Timed calls of each probe.
  int samples = 20000;
  // Calls in a row of one probe before switching to the other.
  int block = 500;
};

// Wall-clock times of each timed call, in microseconds, in the order they were taken.
struct InterleavedSamples {
  std::vector<double> subject_us;
  std::vector<double> baseline_us;
};

// Blocks alternate subject-first and baseline-first, so neither always runs right after the
// other's cache and scheduler footprint. The first error of either probe ends the measurement.
absl::StatusOr<InterleavedSamples> MeasureInterleaved(const Probe& subject, const Probe& baseline,
                                                      const InterleaveOptions& options);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_INTERLEAVE_H_
