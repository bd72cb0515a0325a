// A latency figure: the interleaved call times of a subject and its baseline (interleave.h) as
// a Figure of their percentiles, in microseconds.
#ifndef GYMRPC_BENCH_LATENCY_FIGURE_H_
#define GYMRPC_BENCH_LATENCY_FIGURE_H_

#include <optional>
#include <string>

#include "bench/figure.h"
#include "bench/interleave.h"

namespace gymrpc::bench {

// `samples` counts the subject's timed calls (the baseline has as many).
Figure LatencyFigure(std::string name, InterleavedSamples samples, std::string baseline,
                     std::optional<double> target_ratio_p50);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_LATENCY_FIGURE_H_
