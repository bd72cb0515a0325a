// Space: Gymnasium's Discrete, Box and MultiDiscrete spaces, with the membership test that
// guards every action and the sampling a random agent uses.
#ifndef GYMRPC_COMMON_SPACE_H_
#define GYMRPC_COMMON_SPACE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "common/rng.h"
#include "common/tensor.h"

namespace gymrpc {

class Space {
 public:
  enum class Kind { kDiscrete, kBox, kMultiDiscrete };

  // {start, ..., start + n - 1}; elements are int64 scalars.
  static Space Discrete(int64_t n, int64_t start = 0);
  // The box low <= x <= high (elementwise) of the given shape and float dtype. Bounds may be
  // infinite. With float32, the bounds are rounded to float32 as Gymnasium does.
  static Space Box(std::vector<double> low, std::vector<double> high, std::vector<int64_t> shape,
                   DType dtype = DType::kFloat32);
  // Scalar bounds broadcast to `shape`.
  static Space Box(double low, double high, std::vector<int64_t> shape,
                   DType dtype = DType::kFloat32);
  // Element i in {start[i], ..., start[i] + nvec[i] - 1}; elements are int64 vectors.
  static Space MultiDiscrete(std::vector<int64_t> nvec, std::vector<int64_t> start = {});

  Kind kind() const { return kind_; }
  // Discrete: n and start.
  int64_t n() const { return n_; }
  int64_t start() const { return start_; }
  // Box: bounds (one per element), shape and dtype. MultiDiscrete: shape {nvec.size()}.
  const std::vector<double>& low() const { return low_; }
  const std::vector<double>& high() const { return high_; }
  const std::vector<int64_t>& shape() const { return shape_; }
  DType dtype() const { return dtype_; }
  // MultiDiscrete: sizes and starts, one per element.
  const std::vector<int64_t>& nvec() const { return nvec_; }
  const std::vector<int64_t>& starts() const { return starts_; }

  // OK when `x` is an element of the space; otherwise InvalidArgument with a message that
  // names `what` ("action"), the problem and what is allowed. Integer spaces accept any integer
  // dtype; Box accepts float32 and float64. NaN and infinities are never accepted.
  absl::Status Validate(const Tensor& x, absl::string_view what = "value") const;
  bool Contains(const Tensor& x) const { return Validate(x).ok(); }

  // A random element, drawn as Gymnasium draws it: integers uniformly; Box dimensions uniformly
  // when bounded, normally when unbounded, exponentially when bounded on one side.
  Tensor Sample(Rng& rng) const;

  // "Discrete(6)", "Box(-1, 1, (1,), float32)", "MultiDiscrete([3 2])".
  std::string ToString() const;

  friend bool operator==(const Space& a, const Space& b);

 private:
  Space() = default;

  Kind kind_ = Kind::kDiscrete;
  int64_t n_ = 0;
  int64_t start_ = 0;
  std::vector<double> low_;
  std::vector<double> high_;
  std::vector<int64_t> shape_;
  DType dtype_ = DType::kInt64;
  std::vector<int64_t> nvec_;
  std::vector<int64_t> starts_;
};

// The space of n stacked elements of `space`, as gymnasium.vector.utils.batch_space makes it
// for a vector environment's batched spaces: Box(low, high, shape) gives the Box of shape
// (n, *shape) with the bounds repeated; Discrete(k, start) gives MultiDiscrete of n times k
// (and start). Gymnasium batches a MultiDiscrete into an integer Box, which Space does not
// have: Unimplemented. InvalidArgument for n < 1.
absl::StatusOr<Space> BatchSpace(const Space& space, int64_t n);

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_SPACE_H_
