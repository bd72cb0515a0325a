#include "common/tensor.h"

#include <algorithm>
#include <cassert>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace gymrpc {

const char* DTypeName(DType dtype) {
  switch (dtype) {
    case DType::kFloat32:
      return "float32";
    case DType::kFloat64:
      return "float64";
    case DType::kInt32:
      return "int32";
    case DType::kInt64:
      return "int64";
    case DType::kUint8:
      return "uint8";
    case DType::kBool:
      return "bool";
  }
  return "unknown";
}

bool IsIntegerDType(DType dtype) {
  return dtype == DType::kInt32 || dtype == DType::kInt64 || dtype == DType::kUint8;
}

bool IsFloatDType(DType dtype) { return dtype == DType::kFloat32 || dtype == DType::kFloat64; }

Tensor TensorRow(const Tensor& stacked, int64_t i) {
  const std::vector<int64_t> shape(stacked.shape().begin() + 1, stacked.shape().end());
  const int64_t k = NumElements(shape);
  return std::visit(
      [&](const auto& values) {
        using Values = std::decay_t<decltype(values)>;
        return Tensor(stacked.dtype(), shape,
                      Values(values.begin() + i * k, values.begin() + (i + 1) * k));
      },
      stacked.storage());
}

absl::StatusOr<Tensor> StackTensors(const std::vector<Tensor>& rows) {
  if (rows.empty()) return absl::InvalidArgumentError("nothing to stack");
  const Tensor& first = rows.front();
  std::vector<int64_t> shape = {static_cast<int64_t>(rows.size())};
  shape.insert(shape.end(), first.shape().begin(), first.shape().end());
  for (const Tensor& row : rows) {
    if (row.dtype() != first.dtype() || row.shape() != first.shape()) {
      return absl::InvalidArgumentError(
          absl::StrCat("cannot stack ", row.DebugString(), " with ", first.DebugString()));
    }
  }
  return std::visit(
      [&](const auto& first_values) {
        using Values = std::decay_t<decltype(first_values)>;
        Values values;
        values.reserve(rows.size() * first_values.size());
        for (const Tensor& row : rows) {
          const Values& v = std::get<Values>(row.storage());
          values.insert(values.end(), v.begin(), v.end());
        }
        return Tensor(first.dtype(), shape, std::move(values));
      },
      first.storage());
}

Tensor TensorRows(const Tensor& stacked, int64_t begin, int64_t end) {
  std::vector<int64_t> shape = stacked.shape();
  shape[0] = end - begin;
  const int64_t k = NumElements({stacked.shape().begin() + 1, stacked.shape().end()});
  return std::visit(
      [&](const auto& values) {
        using Values = std::decay_t<decltype(values)>;
        return Tensor(stacked.dtype(), shape,
                      Values(values.begin() + begin * k, values.begin() + end * k));
      },
      stacked.storage());
}

absl::StatusOr<Tensor> ConcatTensors(const std::vector<Tensor>& blocks) {
  if (blocks.empty()) return absl::InvalidArgumentError("nothing to join");
  const Tensor& first = blocks.front();
  std::vector<int64_t> shape = first.shape();
  if (shape.empty()) return absl::InvalidArgumentError("cannot join scalars: stack them");
  shape[0] = 0;
  for (const Tensor& block : blocks) {
    if (block.dtype() != first.dtype() || block.shape().empty() ||
        !std::equal(block.shape().begin() + 1, block.shape().end(), first.shape().begin() + 1,
                    first.shape().end())) {
      return absl::InvalidArgumentError(
          absl::StrCat("cannot join ", block.DebugString(), " to ", first.DebugString()));
    }
    shape[0] += block.shape()[0];
  }
  return std::visit(
      [&](const auto& first_values) {
        using Values = std::decay_t<decltype(first_values)>;
        Values values;
        values.reserve(static_cast<size_t>(NumElements(shape)));
        for (const Tensor& block : blocks) {
          const Values& v = std::get<Values>(block.storage());
          values.insert(values.end(), v.begin(), v.end());
        }
        return Tensor(first.dtype(), shape, std::move(values));
      },
      first.storage());
}

Tensor ZeroTensor(DType dtype, std::vector<int64_t> shape) {
  const auto n = static_cast<size_t>(NumElements(shape));
  switch (dtype) {
    case DType::kFloat32:
      return Tensor(dtype, std::move(shape), std::vector<float>(n));
    case DType::kFloat64:
      return Tensor(dtype, std::move(shape), std::vector<double>(n));
    case DType::kInt32:
      return Tensor(dtype, std::move(shape), std::vector<int32_t>(n));
    case DType::kInt64:
      return Tensor(dtype, std::move(shape), std::vector<int64_t>(n));
    case DType::kUint8:
    case DType::kBool:
      break;
  }
  return Tensor(dtype, std::move(shape), std::vector<uint8_t>(n));
}

int64_t NumElements(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string ShapeString(const std::vector<int64_t>& shape) {
  if (shape.size() == 1) return absl::StrCat("(", shape[0], ",)");
  return absl::StrCat("(", absl::StrJoin(shape, ", "), ")");
}

Tensor::Tensor(DType dtype, std::vector<int64_t> shape, Storage values)
    : dtype_(dtype), shape_(std::move(shape)), values_(std::move(values)) {
  assert(size() == NumElements(shape_));
}

Tensor Tensor::Vector(std::vector<double> values) {
  const auto n = static_cast<int64_t>(values.size());
  return Tensor(DType::kFloat64, {n}, std::move(values));
}

Tensor Tensor::Vector(std::vector<float> values) {
  const auto n = static_cast<int64_t>(values.size());
  return Tensor(DType::kFloat32, {n}, std::move(values));
}

Tensor Tensor::Vector(std::vector<int64_t> values) {
  const auto n = static_cast<int64_t>(values.size());
  return Tensor(DType::kInt64, {n}, std::move(values));
}

int64_t Tensor::size() const {
  return std::visit([](const auto& v) { return static_cast<int64_t>(v.size()); }, values_);
}

double Tensor::AsDouble(int64_t i) const {
  return std::visit([i](const auto& v) { return static_cast<double>(v[i]); }, values_);
}

int64_t Tensor::AsInt64(int64_t i) const {
  return std::visit([i](const auto& v) { return static_cast<int64_t>(v[i]); }, values_);
}

std::vector<double> Tensor::ToDoubles() const {
  return std::visit([](const auto& v) { return std::vector<double>(v.begin(), v.end()); }, values_);
}

std::string Tensor::DebugString() const {
  constexpr int64_t kMaxShown = 8;
  std::vector<std::string> shown;
  for (int64_t i = 0; i < size() && i < kMaxShown; ++i) {
    shown.push_back(IsFloatDType(dtype_) ? absl::StrCat(AsDouble(i)) : absl::StrCat(AsInt64(i)));
  }
  if (size() > kMaxShown) shown.push_back("...");
  if (shape_.empty() && size() == 1) return absl::StrCat(DTypeName(dtype_), " scalar ", shown[0]);
  return absl::StrCat(DTypeName(dtype_), " ", ShapeString(shape_), " [", absl::StrJoin(shown, ", "),
                      "]");
}

}  // namespace gymrpc
