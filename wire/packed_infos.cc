#include "wire/packed_infos.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "common/status_macros.h"
#include "common/tensor.h"
#include "wire/convert.h"

namespace gymrpc::wire {
namespace {

// The most dimensions of a packed tensor, the copies' included: numpy's limit before numpy 2,
// so that every client can make the array.
constexpr size_t kMaxRank = 32;

// What the leaves of a value are; kNone for an empty list, which has none.
enum class Leaves { kNone, kBool, kNumber };

// The shape and leaves of a value that packs.
struct Layout {
  std::vector<int64_t> shape;
  Leaves leaves = Leaves::kNone;
  // Every number leaf travels as an int64 and comes back the same double.
  bool exact_ints = true;
};

// Whole, not -0 (an int64 would bring back +0), and within 2^53, where every integer is a
// double exactly.
bool IsExactInt64(double x) {
  constexpr double kTwoToThe53 = 9007199254740992.0;
  return std::trunc(x) == x && std::abs(x) <= kTwoToThe53 && !(x == 0 && std::signbit(x));
}

// Whether `value` fits `layout` from `depth` down: lists of the extents of layout.shape, leaves
// of layout.leaves. Clears layout.exact_ints at a number that is no exact int64.
bool Fits(const Value& value, size_t depth, Layout& layout) {
  if (depth == layout.shape.size()) {
    if (layout.leaves == Leaves::kBool) return value.is_bool();
    if (!value.is_number()) return false;
    if (layout.exact_ints && !IsExactInt64(value.number_value())) layout.exact_ints = false;
    return true;
  }
  if (!value.is_list()) return false;
  const List& list = value.list_value();
  if (static_cast<int64_t>(list.size()) != layout.shape[depth]) return false;
  for (const Value& item : list) {
    if (!Fits(item, depth + 1, layout)) return false;
  }
  return true;
}

// The layout of `value` into `layout` (reusing its storage); false when the value does not
// pack: not a bool, number or list of them, ragged, mixed, nested too deep, or holding empty
// lists below its top level (which a reader would have to rebuild from no data at all).
bool Describe(const Value& value, Layout& layout) {
  layout.shape.clear();
  layout.exact_ints = true;
  // The first element at each depth gives the shape; Fits checks every other against it.
  const Value* first = &value;
  while (first->is_list() && !first->list_value().empty()) {
    if (layout.shape.size() + 1 == kMaxRank) return false;
    layout.shape.push_back(static_cast<int64_t>(first->list_value().size()));
    first = &first->list_value().front();
  }
  if (first->is_list()) {
    if (!layout.shape.empty()) return false;
    layout.shape.push_back(0);
    layout.leaves = Leaves::kNone;
    return true;
  }
  if (first->is_bool()) {
    layout.leaves = Leaves::kBool;
  } else if (first->is_number()) {
    layout.leaves = Leaves::kNumber;
  } else {
    return false;
  }
  return Fits(value, 0, layout);
}

// One key over all the copies: whether it packs, and how, from the copies seen so far.
struct KeyPlan {
  bool packs = true;
  Layout layout;  // the common layout of its values, when it packs
  int copies = 0;
};

// Takes one copy's value of the key into its plan; `scratch` is storage to reuse.
void Plan(const Value& value, KeyPlan& plan, Layout& scratch) {
  if (!plan.packs) return;
  if (!Describe(value, scratch)) {
    plan.packs = false;
  } else if (plan.copies == 0) {
    plan.layout = scratch;
  } else if (scratch.shape != plan.layout.shape || scratch.leaves != plan.layout.leaves) {
    plan.packs = false;
  } else {
    plan.layout.exact_ints = plan.layout.exact_ints && scratch.exact_ints;
  }
  ++plan.copies;
}

v1::DType PackedDType(const Layout& layout) {
  if (layout.leaves == Leaves::kBool) return v1::DTYPE_BOOL;
  return layout.exact_ints ? v1::DTYPE_INT64 : v1::DTYPE_FLOAT64;
}

// Appends the leaves of `value` (which fits the key's layout) to `tensor`, row-major.
void AppendLeaves(const Value& value, v1::Tensor* tensor) {
  if (value.is_list()) {
    for (const Value& item : value.list_value()) AppendLeaves(item, tensor);
  } else if (tensor->dtype() == v1::DTYPE_BOOL) {
    tensor->add_bool_values(value.bool_value());
  } else if (tensor->dtype() == v1::DTYPE_INT64) {
    tensor->add_int64_values(static_cast<int64_t>(value.number_value()));
  } else {
    tensor->add_float64_values(value.number_value());
  }
}

// Makes room in `tensor`, of its dtype, for `count` values.
void Reserve(int64_t count, v1::Tensor* tensor) {
  const auto n = static_cast<int>(count);
  if (tensor->dtype() == v1::DTYPE_BOOL) {
    tensor->mutable_bool_values()->Reserve(n);
  } else if (tensor->dtype() == v1::DTYPE_INT64) {
    tensor->mutable_int64_values()->Reserve(n);
  } else {
    tensor->mutable_float64_values()->Reserve(n);
  }
}

// Appends `count` zeros (false) to `tensor`: the row of a copy without the key.
void AppendZeros(int64_t count, v1::Tensor* tensor) {
  const auto n = static_cast<int>(count);
  if (tensor->dtype() == v1::DTYPE_BOOL) {
    tensor->mutable_bool_values()->Resize(tensor->bool_values_size() + n, false);
  } else if (tensor->dtype() == v1::DTYPE_INT64) {
    tensor->mutable_int64_values()->Resize(tensor->int64_values_size() + n, 0);
  } else {
    tensor->mutable_float64_values()->Resize(tensor->float64_values_size() + n, 0.0);
  }
}

void PackKey(const std::string& key, const KeyPlan& plan, const std::vector<Struct>& infos,
             v1::PackedInfo* packed) {
  packed->set_key(key);
  v1::Tensor* tensor = packed->mutable_values();
  tensor->set_dtype(PackedDType(plan.layout));
  tensor->add_shape(static_cast<int64_t>(infos.size()));
  tensor->mutable_shape()->Add(plan.layout.shape.begin(), plan.layout.shape.end());
  const int64_t row_size = NumElements(plan.layout.shape);
  Reserve(static_cast<int64_t>(infos.size()) * row_size, tensor);
  const bool everyone = plan.copies == static_cast<int>(infos.size());
  for (const Struct& info : infos) {
    const auto it = info.find(key);
    const bool present = it != info.end();
    if (present) {
      AppendLeaves(it->second, tensor);
    } else {
      AppendZeros(row_size, tensor);
    }
    if (!everyone) packed->add_present_flags(present);
  }
}

// One leaf of a packed tensor as the double or bool a Struct carries.
Value LeafValue(const Tensor& values, int64_t index) {
  switch (values.dtype()) {
    case DType::kBool:
      return Value(values.values<uint8_t>()[index] != 0);
    case DType::kInt64:
      return Value(static_cast<double>(values.values<int64_t>()[index]));
    default:
      return Value(values.values<double>()[index]);
  }
}

// The value of the leaves from `next` on, in `shape`: a leaf, or nested lists.
Value RowValue(const Tensor& values, absl::Span<const int64_t> shape, int64_t& next) {
  if (shape.empty()) return LeafValue(values, next++);
  List list;
  list.reserve(static_cast<size_t>(shape[0]));
  for (int64_t j = 0; j < shape[0]; ++j) list.push_back(RowValue(values, shape.subspan(1), next));
  return Value(std::move(list));
}

absl::Status UnpackKey(const v1::PackedInfo& packed, std::vector<Struct>& infos) {
  const std::string what = absl::StrCat("packed info \"", packed.key(), "\"");
  ASSIGN_OR_RETURN(Tensor values, TensorFromProto(packed.values(), what));
  const int64_t copies = static_cast<int64_t>(infos.size());
  const std::vector<int64_t>& shape = values.shape();
  if (shape.empty() || shape[0] != copies) {
    return absl::InvalidArgumentError(absl::StrCat(what, " has shape ", ShapeString(shape),
                                                   ", not (", copies, ", ...): one row per copy"));
  }
  if (values.dtype() != DType::kBool && values.dtype() != DType::kInt64 &&
      values.dtype() != DType::kFloat64) {
    return absl::InvalidArgumentError(absl::StrCat(what, " is ", DTypeName(values.dtype()),
                                                   "; packed infos are bool, int64 or float64"));
  }
  const absl::Span<const int64_t> row_shape = absl::MakeConstSpan(shape).subspan(1);
  // Lists out of no data (a zero extent below the top), or nested deeper than the stack should
  // go: PackInfos sends neither.
  const bool empty_below_top =
      row_shape.size() > 1 && std::find(row_shape.begin(), row_shape.end(), 0) != row_shape.end();
  if (empty_below_top || shape.size() > kMaxRank) {
    return absl::InvalidArgumentError(absl::StrCat(what, " has shape ", ShapeString(shape),
                                                   ", not a shape of packed lists of values"));
  }
  if (packed.present_flags_size() != 0 && packed.present_flags_size() != copies) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, " marks ", packed.present_flags_size(), " copies, not ", copies));
  }
  const int64_t row_size = copies == 0 ? 0 : values.size() / copies;
  for (int64_t i = 0; i < copies; ++i) {
    if (packed.present_flags_size() != 0 && !packed.present_flags(static_cast<int>(i))) continue;
    int64_t next = i * row_size;
    if (!infos[i].try_emplace(packed.key(), RowValue(values, row_shape, next)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " gives copy ", i, " a key it has already, packed or in its Struct"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

void PackInfos(const std::vector<Struct>& infos, PackedInfoList* packed, StructList* per_copy) {
  std::map<std::string, KeyPlan, std::less<>> plans;
  Layout scratch;
  for (const Struct& info : infos) {
    for (const auto& [key, value] : info) Plan(value, plans[key], scratch);
  }
  bool any_left_over = false;
  for (const auto& [key, plan] : plans) {
    if (plan.packs) {
      PackKey(key, plan, infos, packed->Add());
    } else {
      any_left_over = true;
    }
  }
  if (!any_left_over) return;
  for (const Struct& info : infos) {
    google::protobuf::Struct* out = per_copy->Add();
    for (const auto& [key, value] : info) {
      if (!plans.find(key)->second.packs) ValueToProto(value, &(*out->mutable_fields())[key]);
    }
  }
}

absl::StatusOr<std::vector<Struct>> UnpackInfos(const PackedInfoList& packed,
                                                const StructList& per_copy, int num_envs) {
  if (num_envs < 0 || (!per_copy.empty() && per_copy.size() != num_envs)) {
    return absl::InvalidArgumentError(absl::StrCat("the answer has ", per_copy.size(),
                                                   " info Structs for ", num_envs, " copies"));
  }
  std::vector<Struct> infos(static_cast<size_t>(num_envs));
  for (int i = 0; i < per_copy.size(); ++i) infos[i] = StructFromProto(per_copy[i]);
  for (const v1::PackedInfo& key : packed) RETURN_IF_ERROR(UnpackKey(key, infos));
  return infos;
}

}  // namespace gymrpc::wire
