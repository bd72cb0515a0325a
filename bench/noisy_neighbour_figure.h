// The fairness figure: what a noisy neighbour (noisy_neighbour.h) does to another client's
// steps. The subject is a unary CartPole-v1 step while the neighbour runs, the baseline the
// same step, on the same environment, while it is paused, interleaved in blocks (interleave.h)
// on one server on the default flags. The p99 ratio is the figure: cheap calls keep their
// latency when it stays near 1.
#ifndef GYMRPC_BENCH_NOISY_NEIGHBOUR_FIGURE_H_
#define GYMRPC_BENCH_NOISY_NEIGHBOUR_FIGURE_H_

#include <string>

#include "absl/status/statusor.h"
#include "bench/figure.h"
#include "bench/interleave.h"

namespace gymrpc::bench {

// "noisy_neighbour_step/CartPole-v1" against `target`'s server.
absl::StatusOr<Figure> NoisyNeighbourFigure(const std::string& target,
                                            const InterleaveOptions& options);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_NOISY_NEIGHBOUR_FIGURE_H_
