#include "common/tensor_value.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"

namespace gymrpc {
namespace {

Value ElementValue(const Tensor& tensor, int64_t i) {
  if (tensor.dtype() == DType::kBool) return Value(tensor.AsInt64(i) != 0);
  return Value(tensor.AsDouble(i));
}

// Element `flat` onwards, as nested lists over the dimensions from `dim` on.
Value Nest(const Tensor& tensor, size_t dim, int64_t& flat) {
  if (dim == tensor.shape().size()) return ElementValue(tensor, flat++);
  List list;
  list.reserve(static_cast<size_t>(tensor.shape()[dim]));
  for (int64_t k = 0; k < tensor.shape()[dim]; ++k) list.push_back(Nest(tensor, dim + 1, flat));
  return Value(std::move(list));
}

// The range of an integer dtype, as doubles.
std::pair<double, double> IntegerRange(DType dtype) {
  switch (dtype) {
    case DType::kInt32:
      return {-2147483648.0, 2147483647.0};
    case DType::kUint8:
      return {0.0, 255.0};
    default:
      return {-9223372036854775808.0, 9223372036854775807.0};
  }
}

absl::Status CheckElement(const Value& value, DType dtype, const std::string& path) {
  if (dtype == DType::kBool) {
    if (value.is_bool()) return absl::OkStatus();
    return absl::InvalidArgumentError(
        absl::StrCat(path, " is a ", value.kind_name(), ", but a bool tensor needs bools"));
  }
  if (!value.is_number()) {
    return absl::InvalidArgumentError(absl::StrCat(path, " is a ", value.kind_name(), ", but a ",
                                                   DTypeName(dtype), " tensor needs numbers"));
  }
  if (!IsIntegerDType(dtype)) return absl::OkStatus();
  const double x = value.number_value();
  const auto [low, high] = IntegerRange(dtype);
  // `high` of int64 rounds up to 2^63, which is outside: hence x < high for it.
  const bool in_range = x >= low && (dtype == DType::kInt64 ? x < high : x <= high);
  if (std::trunc(x) == x && in_range) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(path, " = ", x, " is not a ", DTypeName(dtype), " integer"));
}

absl::Status Flatten(const Value& value, DType dtype, const std::vector<int64_t>& shape, size_t dim,
                     const std::string& path, std::vector<double>& out) {
  if (dim == shape.size()) {
    if (absl::Status s = CheckElement(value, dtype, path); !s.ok()) return s;
    out.push_back(value.is_bool() ? (value.bool_value() ? 1.0 : 0.0) : value.number_value());
    return absl::OkStatus();
  }
  if (!value.is_list() || static_cast<int64_t>(value.list_value().size()) != shape[dim]) {
    return absl::InvalidArgumentError(absl::StrCat(path, " must be a list of ", shape[dim],
                                                   " for shape ", ShapeString(shape), "; it is ",
                                                   value.DebugString()));
  }
  for (size_t k = 0; k < value.list_value().size(); ++k) {
    if (absl::Status s = Flatten(value.list_value()[k], dtype, shape, dim + 1,
                                 absl::StrCat(path, "[", k, "]"), out);
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

template <typename T>
Tensor::Storage Cast(const std::vector<double>& values) {
  return std::vector<T>(values.begin(), values.end());
}

}  // namespace

Value TensorToValue(const Tensor& tensor) {
  int64_t flat = 0;
  return Nest(tensor, 0, flat);
}

absl::StatusOr<Tensor> TensorFromValue(const Value& value, DType dtype,
                                       const std::vector<int64_t>& shape) {
  std::vector<double> values;
  values.reserve(static_cast<size_t>(NumElements(shape)));
  if (absl::Status s = Flatten(value, dtype, shape, 0, "value", values); !s.ok()) return s;
  switch (dtype) {
    case DType::kFloat32:
      return Tensor(dtype, shape, Cast<float>(values));
    case DType::kFloat64:
      return Tensor(dtype, shape, std::move(values));
    case DType::kInt32:
      return Tensor(dtype, shape, Cast<int32_t>(values));
    case DType::kInt64:
      return Tensor(dtype, shape, Cast<int64_t>(values));
    case DType::kUint8:
    case DType::kBool:
      return Tensor(dtype, shape, Cast<uint8_t>(values));
  }
  return absl::InternalError("unknown dtype");
}

}  // namespace gymrpc
