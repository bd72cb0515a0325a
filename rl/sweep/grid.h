// Grid: the hyperparameter values a sweep runs, from gymrpc-sweep's --grid flags, and their
// combinations.
//
//   --grid=NAME=VALUES      VALUES is a comma-separated list of items; an item is a value
//                           (0.5, linear, ...) or a range that stands for several:
//     log:A:B:N             N values from A to B evenly spaced on a log scale (A and B nonzero,
//                           of one sign): log:1e-3:1e-1:5 is 0.001,0.00316228,0.01,0.0316228,0.1
//     lin:A:B:N             N values from A to B evenly spaced: lin:0:1:5 is 0,0.25,0.5,0.75,1
//   A value that is itself a list (--hidden=64,64) needs ';' between the items instead:
//   --grid='hidden=64,64;128,128'. Range values are written with 6 significant digits, as the
//   agent then reads them.
//
// Combinations are enumerated like nested loops over the axes in the order of the flags, the
// first axis outermost; values keep the order given.
#ifndef GYMRPC_RL_SWEEP_GRID_H_
#define GYMRPC_RL_SWEEP_GRID_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::sweep {

struct GridAxis {
  std::string name;
  std::vector<std::string> values;
};

// One --grid flag's text (without "--grid="). InvalidArgument, naming the flag and the part, for
// a missing name or '=', an empty item, a malformed range (N not a whole number >= 1, A or B not
// a number, a log range through or at 0), or a value given twice.
absl::StatusOr<GridAxis> ParseGridFlag(const std::string& text);

class Grid {
 public:
  // InvalidArgument when two axes have one name.
  static absl::StatusOr<Grid> Make(std::vector<GridAxis> axes);

  const std::vector<GridAxis>& axes() const { return axes_; }
  // The number of combinations: the product of the axes' sizes (1 without axes).
  int64_t size() const;
  // Combination `index` (in [0, size())): one value per axis, in the axes' order.
  std::vector<std::string> Combination(int64_t index) const;

 private:
  explicit Grid(std::vector<GridAxis> axes) : axes_(std::move(axes)) {}
  std::vector<GridAxis> axes_;
};

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_GRID_H_
