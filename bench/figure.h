// Figure: one result of the benchmark suite, a measured value next to a baseline measured in the
// same run. The machine is shared and noisy, so absolute times drift from run to run; the ratio
// to a baseline taken under the same conditions is the number to compare across runs. Each
// figure is computed by a function returning a Figure, and printed by FigureToJson (the suite's
// Markdown table is bench/report.py's, from these lines).
//
// JSON, one object per line (the schema scripts/bench and bench/report.py read):
//   {"name": "unary_step/CartPole-v1", "unit": "us", "p50": 88.528, "p99": 2436.762,
//    "baseline_p50": 13.265, "baseline_p99": 66.285, "ratio_p50": 6.674, "ratio_p99": 36.762,
//    "samples": 20000, "baseline": "raw TCP round trip on loopback, 41 B out, 36 B back",
//    "target_ratio_p50": 2.000}
// "samples" counts the timed calls of each side; "target_ratio_p50" is null when the figure has
// no target.
#ifndef GYMRPC_BENCH_FIGURE_H_
#define GYMRPC_BENCH_FIGURE_H_

#include <cstdint>
#include <optional>
#include <string>

#include "bench/percentiles.h"

namespace gymrpc::bench {

struct Figure {
  // A stable identifier: what is measured, then its parameters, separated by '/'.
  std::string name;
  // Of the value and the baseline alike.
  std::string unit;
  Percentiles value;
  // What the baseline is, in words (sizes included), for the reader of the table.
  std::string baseline;
  Percentiles baseline_value;
  int64_t samples = 0;
  // The figure meets its target when ratio_p50 is at most this.
  std::optional<double> target_ratio_p50;
};

// value / baseline_value (0 when the baseline is 0).
double RatioP50(const Figure& figure);
double RatioP99(const Figure& figure);

// One line of JSON, without the newline.
std::string FigureToJson(const Figure& figure);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_FIGURE_H_
