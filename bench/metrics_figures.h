// What the server's Prometheus metrics (--metrics_address) cost a step: the same step against
// two servers of the same run, one counting (metrics on) and one not, interleaved in blocks so
// that the machine's drift falls on both alike. Counting is an atomic increment per step (the
// environment's counters are found once, at Make) and a latency observation per call, so the
// target is no visible difference: p50 at most 1.05x. Nothing scrapes the server during the
// figure: a scrape runs on the endpoint's own threads, every 15 s or so in practice.
#ifndef GYMRPC_BENCH_METRICS_FIGURES_H_
#define GYMRPC_BENCH_METRICS_FIGURES_H_

#include <string>

#include "absl/status/statusor.h"
#include "bench/figure.h"
#include "bench/interleave.h"

namespace gymrpc::bench {

// The two servers, "127.0.0.1:PORT" each, and how to interleave.
struct MetricsBench {
  std::string metrics_on_target;
  std::string metrics_off_target;
  InterleaveOptions options;
};

// Streaming Step through RemoteEnv (one Session stream each), named
// "streaming_step_metrics_on_vs_off/<env_id>".
absl::StatusOr<Figure> StreamingStepMetricsFigure(const MetricsBench& bench,
                                                  const std::string& env_id);

// RemoteVectorEnv::Step of `num_envs` copies (autoreset next-step), named
// "vector_step_metrics_on_vs_off/<env_id>_x<num_envs>".
absl::StatusOr<Figure> VectorStepMetricsFigure(const MetricsBench& bench, const std::string& env_id,
                                               int num_envs, const InterleaveOptions& options);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_METRICS_FIGURES_H_
