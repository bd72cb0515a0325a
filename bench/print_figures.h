// The main loop every figure bench shares: compute the figures in turn and print each as one
// JSON line (figure.h) as soon as it is known, so a late failure keeps the earlier lines.
#ifndef GYMRPC_BENCH_PRINT_FIGURES_H_
#define GYMRPC_BENCH_PRINT_FIGURES_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "bench/figure.h"

namespace gymrpc::bench {

using FigureFunction = std::function<absl::StatusOr<Figure>()>;

// Prints on stdout; returns 0, or 1 at the first error, which goes to stderr after `program`.
int PrintFigures(const std::string& program, const std::vector<FigureFunction>& figures);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_PRINT_FIGURES_H_
