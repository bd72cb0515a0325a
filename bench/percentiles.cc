#include "bench/percentiles.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace gymrpc::bench {
namespace {

// `samples` sorted and not empty; 0 < p <= 100.
double NearestRank(const std::vector<double>& samples, double p) {
  const double n = static_cast<double>(samples.size());
  const size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * n));
  return samples[std::clamp<size_t>(rank, 1, samples.size()) - 1];
}

}  // namespace

Percentiles ComputePercentiles(std::vector<double> samples) {
  if (samples.empty()) return {};
  std::sort(samples.begin(), samples.end());
  return {.p50 = NearestRank(samples, 50), .p99 = NearestRank(samples, 99)};
}

}  // namespace gymrpc::bench
