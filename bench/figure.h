// Figure: one result of the benchmark suite, a measured value next to a baseline measured in the
// same run. The machine is shared and noisy, so absolute times drift from run to run; the ratio
// to a baseline taken under the same conditions is the number to compare across runs. Each
// figure is computed by a function returning a Figure, and printed by FigureToJson (the suite's
// Markdown table is bench/report.py's, from these lines).
//
// JSON, one object per line (the schema scripts/bench and bench/report.py read):
//   {"name": "unary_step/CartPole-v1", "unit": "us", "p50": 95.711, "p99": 284.649,
//    "baseline_p50": 13.626, "baseline_p99": 761.211, "ratio_p50": 7.024145,
//    "ratio_p99": 0.3739423, "samples": 20000,
//    "baseline": "raw TCP round trip on loopback, 41 B out, 36 B back",
//    "target_ratio_p50": 2, "target_note": null, "higher_is_better": false,
//    "single_value": false}
// "samples" counts the timed calls of each side (or what the figure's function says it counts);
// "target_ratio_p50" is null when the figure has no target, and "target_note" then says, when
// not null, what the figure is for instead (a floor to compare against, not a goal to meet). A
// figure with higher_is_better (a rate) meets its target when ratio_p50 is at least the target,
// not at most; a single_value figure is one measurement a side (a memory size), so p50 and p99
// are both that measurement.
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
  // The figure meets its target when ratio_p50 is at most this (at least, for higher_is_better).
  std::optional<double> target_ratio_p50;
  // For a figure without a target: what it is for, in a few words ("gRPC's floor"), shown in the
  // table's target column. Empty: nothing to say.
  std::string target_note;
  // A rate (steps per second) rather than a cost (time, memory).
  bool higher_is_better = false;
  // One measurement a side: value.p50 == value.p99, and the table shows one row.
  bool single_value = false;
};

// A single_value figure's percentiles: `value` as both.
Percentiles SingleValue(double value);

// value / baseline_value (0 when the baseline is 0).
double RatioP50(const Figure& figure);
double RatioP99(const Figure& figure);

// One line of JSON, without the newline.
std::string FigureToJson(const Figure& figure);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_FIGURE_H_
