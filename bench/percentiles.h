// Percentiles of a latency sample. Computed by hand, by the nearest-rank method: the p-th
// percentile of n samples is the ceil(p/100 * n)-th smallest, so it is always a time that was
// actually measured, and p99 of fewer than 100 samples is the largest.
#ifndef GYMRPC_BENCH_PERCENTILES_H_
#define GYMRPC_BENCH_PERCENTILES_H_

#include <vector>

namespace gymrpc::bench {

struct Percentiles {
  double p50 = 0.0;
  double p99 = 0.0;
};

// Zeros for an empty sample.
Percentiles ComputePercentiles(std::vector<double> samples);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_PERCENTILES_H_
