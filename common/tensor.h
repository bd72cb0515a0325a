// Tensor: a typed, shaped array of values (observations, actions, rendered frames). It travels
// as gymrpc.v1.Tensor; this is the protobuf-free core form.
#ifndef GYMRPC_COMMON_TENSOR_H_
#define GYMRPC_COMMON_TENSOR_H_

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc {

enum class DType { kFloat32, kFloat64, kInt32, kInt64, kUint8, kBool };

// numpy's name of the dtype ("float32", "int64", ...).
const char* DTypeName(DType dtype);
bool IsIntegerDType(DType dtype);
bool IsFloatDType(DType dtype);

// Row-major values with a shape; a scalar has shape {} and one value. Booleans are stored as
// uint8 (0 or 1) under DType::kBool.
class Tensor {
 public:
  using Storage = std::variant<std::vector<float>, std::vector<double>, std::vector<int32_t>,
                               std::vector<int64_t>, std::vector<uint8_t>>;

  // An empty float64 tensor of shape {0}.
  Tensor() : Tensor(DType::kFloat64, {0}, std::vector<double>{}) {}
  // `values.size()` must equal the product of `shape`, and the storage type must be the one of
  // `dtype` (uint8 for kBool); Make() checks this for data from outside.
  Tensor(DType dtype, std::vector<int64_t> shape, Storage values);

  static Tensor Scalar(int64_t value) { return Tensor(DType::kInt64, {}, std::vector{value}); }
  static Tensor Scalar(int value) { return Scalar(int64_t{value}); }
  static Tensor Scalar(double value) { return Tensor(DType::kFloat64, {}, std::vector{value}); }
  static Tensor Vector(std::vector<double> values);
  static Tensor Vector(std::vector<float> values);
  static Tensor Vector(std::vector<int64_t> values);

  DType dtype() const { return dtype_; }
  const std::vector<int64_t>& shape() const { return shape_; }
  int64_t size() const;
  const Storage& storage() const { return values_; }

  // The typed values; T must be the storage type of dtype().
  template <typename T>
  const std::vector<T>& values() const {
    return std::get<std::vector<T>>(values_);
  }

  // Element i converted to double / int64 (truncating), whatever the dtype.
  double AsDouble(int64_t i) const;
  int64_t AsInt64(int64_t i) const;
  std::vector<double> ToDoubles() const;

  // "int64 scalar 3", "float32 [4] {0.1, ...}" — short, for error messages.
  std::string DebugString() const;

  friend bool operator==(const Tensor& a, const Tensor& b) {
    return a.dtype_ == b.dtype_ && a.shape_ == b.shape_ && a.values_ == b.values_;
  }

 private:
  DType dtype_;
  std::vector<int64_t> shape_;
  Storage values_;
};

// Row i of `stacked` (shape (N, *rest)): the tensor of shape `rest` at index i; i < N.
Tensor TensorRow(const Tensor& stacked, int64_t i);
// `rows` (one dtype and shape, at least one) stacked along a new first dimension.
absl::StatusOr<Tensor> StackTensors(const std::vector<Tensor>& rows);
// Rows [begin, end) of `stacked` (shape (N, *rest)), as a tensor of shape (end - begin, *rest);
// 0 <= begin <= end <= N.
Tensor TensorRows(const Tensor& stacked, int64_t begin, int64_t end);
// `blocks` (one dtype, shapes (N_k, *rest) with one rest, at least one) joined along their
// first dimension, into shape (sum of N_k, *rest).
absl::StatusOr<Tensor> ConcatTensors(const std::vector<Tensor>& blocks);
// Zeros (false for kBool) of `dtype` and `shape`.
Tensor ZeroTensor(DType dtype, std::vector<int64_t> shape);

// The number of elements of `shape` ({} -> 1).
int64_t NumElements(const std::vector<int64_t>& shape);
// "(4,)", "(2, 3)", "()" as numpy prints shapes.
std::string ShapeString(const std::vector<int64_t>& shape);

}  // namespace gymrpc

#endif  // GYMRPC_COMMON_TENSOR_H_
