// A Tensor as a Value: nested lists of numbers, as numpy's ndarray.tolist() gives them. This is
// how a tensor travels inside an info Struct (a vector environment's "final_obs"), since a
// Value holds no tensors; the dtype and shape come back from the space it belongs to.
#ifndef GYMRPC_COMMON_TENSOR_VALUE_H_
#define GYMRPC_COMMON_TENSOR_VALUE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "common/tensor.h"
#include "common/value.h"

namespace gymrpc {

// A scalar becomes a number, shape (k,) a list of k numbers, (m, k) a list of m such lists, and
// so on; kBool elements become bools. Numbers are doubles, exact for every float32 and for
// integers up to 2^53.
Value TensorToValue(const Tensor& tensor);

// The inverse, for a tensor of `dtype` and `shape`: InvalidArgument when `value` is not nested
// lists of that shape, or an element is not a number (a bool for kBool) or, for an integer
// dtype, not an integer in its range.
absl::StatusOr<Tensor> TensorFromValue(const Value& value, DType dtype,
                                       const std::vector<int64_t>& shape);

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_TENSOR_VALUE_H_
