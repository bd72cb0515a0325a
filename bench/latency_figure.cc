#include "bench/latency_figure.h"

#include <cstdint>
#include <utility>

namespace gymrpc::bench {

Figure LatencyFigure(std::string name, InterleavedSamples samples, std::string baseline,
                     std::optional<double> target_ratio_p50) {
  const int64_t count = static_cast<int64_t>(samples.subject_us.size());
  return Figure{
      .name = std::move(name),
      .unit = "us",
      .value = ComputePercentiles(std::move(samples.subject_us)),
      .baseline = std::move(baseline),
      .baseline_value = ComputePercentiles(std::move(samples.baseline_us)),
      .samples = count,
      .target_ratio_p50 = target_ratio_p50,
  };
}

}  // namespace gymrpc::bench
