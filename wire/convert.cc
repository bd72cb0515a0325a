#include "wire/convert.h"

#include <limits>

#include "absl/strings/str_cat.h"

namespace gymrpc::wire {
namespace {

template <typename T, typename Repeated>
std::vector<T> ToVector(const Repeated& values) {
  return std::vector<T>(values.begin(), values.end());
}

// The number of values a tensor proto carries in each field, to find stray ones.
struct FieldCounts {
  int64_t float32, float64, int32, int64, uint8, boolean;
  int64_t Total() const { return float32 + float64 + int32 + int64 + uint8 + boolean; }
};

}  // namespace

absl::StatusOr<Tensor> TensorFromProto(const v1::Tensor& proto, absl::string_view what) {
  int64_t expected = 1;
  for (int64_t d : proto.shape()) {
    if (d < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat(what, " has a negative dimension (", d, ") in its shape"));
    }
    // The product cannot exceed the message size anyway; refuse before it overflows.
    if (d != 0 && expected > std::numeric_limits<int32_t>::max() / d) {
      return absl::InvalidArgumentError(absl::StrCat(what, " has a shape that is far too large"));
    }
    expected *= d;
  }
  const FieldCounts counts{proto.float32_values_size(),
                           proto.float64_values_size(),
                           proto.int32_values_size(),
                           proto.int64_values_size(),
                           static_cast<int64_t>(proto.uint8_values().size()),
                           proto.bool_values_size()};
  std::vector<int64_t> shape(proto.shape().begin(), proto.shape().end());
  auto make = [&](DType dtype, int64_t count, Tensor::Storage values) -> absl::StatusOr<Tensor> {
    if (count != counts.Total()) {
      return absl::InvalidArgumentError(absl::StrCat(
          what, " is a ", DTypeName(dtype), " tensor but carries values in another dtype's field"));
    }
    if (count != expected) {
      return absl::InvalidArgumentError(absl::StrCat(what, " has shape ", ShapeString(shape), " (",
                                                     expected, " values) but carries ", count,
                                                     " values"));
    }
    return Tensor(dtype, std::move(shape), std::move(values));
  };
  switch (proto.dtype()) {
    case v1::DTYPE_FLOAT32:
      return make(DType::kFloat32, counts.float32, ToVector<float>(proto.float32_values()));
    case v1::DTYPE_FLOAT64:
      return make(DType::kFloat64, counts.float64, ToVector<double>(proto.float64_values()));
    case v1::DTYPE_INT32:
      return make(DType::kInt32, counts.int32, ToVector<int32_t>(proto.int32_values()));
    case v1::DTYPE_INT64:
      return make(DType::kInt64, counts.int64, ToVector<int64_t>(proto.int64_values()));
    case v1::DTYPE_UINT8:
      return make(DType::kUint8, counts.uint8, ToVector<uint8_t>(proto.uint8_values()));
    case v1::DTYPE_BOOL:
      return make(DType::kBool, counts.boolean, ToVector<uint8_t>(proto.bool_values()));
    case v1::DTYPE_UNSPECIFIED:
      return absl::InvalidArgumentError(
          absl::StrCat(what, " has no dtype: set Tensor.dtype (e.g. DTYPE_INT64)"));
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(what, " has an unknown dtype (", static_cast<int>(proto.dtype()), ")"));
  }
}

void TensorToProto(const Tensor& tensor, v1::Tensor* proto) {
  proto->Clear();
  proto->mutable_shape()->Add(tensor.shape().begin(), tensor.shape().end());
  switch (tensor.dtype()) {
    case DType::kFloat32: {
      proto->set_dtype(v1::DTYPE_FLOAT32);
      const auto& v = tensor.values<float>();
      proto->mutable_float32_values()->Add(v.begin(), v.end());
      break;
    }
    case DType::kFloat64: {
      proto->set_dtype(v1::DTYPE_FLOAT64);
      const auto& v = tensor.values<double>();
      proto->mutable_float64_values()->Add(v.begin(), v.end());
      break;
    }
    case DType::kInt32: {
      proto->set_dtype(v1::DTYPE_INT32);
      const auto& v = tensor.values<int32_t>();
      proto->mutable_int32_values()->Add(v.begin(), v.end());
      break;
    }
    case DType::kInt64: {
      proto->set_dtype(v1::DTYPE_INT64);
      const auto& v = tensor.values<int64_t>();
      proto->mutable_int64_values()->Add(v.begin(), v.end());
      break;
    }
    case DType::kUint8: {
      proto->set_dtype(v1::DTYPE_UINT8);
      const auto& v = tensor.values<uint8_t>();
      proto->set_uint8_values(std::string(v.begin(), v.end()));
      break;
    }
    case DType::kBool: {
      proto->set_dtype(v1::DTYPE_BOOL);
      for (uint8_t b : tensor.values<uint8_t>()) proto->add_bool_values(b != 0);
      break;
    }
  }
}

absl::StatusOr<Space> SpaceFromProto(const v1::Space& proto) {
  switch (proto.space_case()) {
    case v1::Space::kDiscrete:
      return Space::Discrete(proto.discrete().n(), proto.discrete().start());
    case v1::Space::kMultiDiscrete:
      return Space::MultiDiscrete(ToVector<int64_t>(proto.multi_discrete().nvec()),
                                  ToVector<int64_t>(proto.multi_discrete().starts()));
    case v1::Space::kBox: {
      const v1::BoxSpace& box = proto.box();
      std::vector<int64_t> shape = ToVector<int64_t>(box.shape());
      if (box.low_size() != NumElements(shape) || box.high_size() != NumElements(shape)) {
        return absl::InvalidArgumentError("Box space bounds do not match its shape");
      }
      const DType dtype = box.dtype() == v1::DTYPE_FLOAT64 ? DType::kFloat64 : DType::kFloat32;
      return Space::Box(ToVector<double>(box.low()), ToVector<double>(box.high()), std::move(shape),
                        dtype);
    }
    case v1::Space::SPACE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("space is not set");
}

void SpaceToProto(const Space& space, v1::Space* proto) {
  proto->Clear();
  switch (space.kind()) {
    case Space::Kind::kDiscrete:
      proto->mutable_discrete()->set_n(space.n());
      proto->mutable_discrete()->set_start(space.start());
      break;
    case Space::Kind::kMultiDiscrete: {
      v1::MultiDiscreteSpace* md = proto->mutable_multi_discrete();
      md->mutable_nvec()->Add(space.nvec().begin(), space.nvec().end());
      md->mutable_starts()->Add(space.starts().begin(), space.starts().end());
      break;
    }
    case Space::Kind::kBox: {
      v1::BoxSpace* box = proto->mutable_box();
      box->mutable_low()->Add(space.low().begin(), space.low().end());
      box->mutable_high()->Add(space.high().begin(), space.high().end());
      box->mutable_shape()->Add(space.shape().begin(), space.shape().end());
      box->set_dtype(space.dtype() == DType::kFloat64 ? v1::DTYPE_FLOAT64 : v1::DTYPE_FLOAT32);
      break;
    }
  }
}

Value ValueFromProto(const google::protobuf::Value& proto) {
  switch (proto.kind_case()) {
    case google::protobuf::Value::kBoolValue:
      return Value(proto.bool_value());
    case google::protobuf::Value::kNumberValue:
      return Value(proto.number_value());
    case google::protobuf::Value::kStringValue:
      return Value(proto.string_value());
    case google::protobuf::Value::kListValue: {
      List list;
      for (const auto& v : proto.list_value().values()) list.push_back(ValueFromProto(v));
      return Value(std::move(list));
    }
    case google::protobuf::Value::kStructValue:
      return Value(StructFromProto(proto.struct_value()));
    case google::protobuf::Value::kNullValue:
    case google::protobuf::Value::KIND_NOT_SET:
      break;
  }
  return Value();
}

void ValueToProto(const Value& value, google::protobuf::Value* proto) {
  if (value.is_bool()) {
    proto->set_bool_value(value.bool_value());
  } else if (value.is_number()) {
    proto->set_number_value(value.number_value());
  } else if (value.is_string()) {
    proto->set_string_value(value.string_value());
  } else if (value.is_list()) {
    google::protobuf::ListValue* list = proto->mutable_list_value();
    for (const Value& v : value.list_value()) ValueToProto(v, list->add_values());
  } else if (value.is_struct()) {
    StructToProto(value.struct_value(), proto->mutable_struct_value());
  } else {
    proto->set_null_value(google::protobuf::NULL_VALUE);
  }
}

Struct StructFromProto(const google::protobuf::Struct& proto) {
  Struct out;
  for (const auto& [key, value] : proto.fields()) out.emplace(key, ValueFromProto(value));
  return out;
}

void StructToProto(const Struct& value, google::protobuf::Struct* proto) {
  proto->Clear();
  for (const auto& [key, v] : value) ValueToProto(v, &(*proto->mutable_fields())[key]);
}

void TransitionModelToProto(const TransitionModel& model, v1::GetTransitionModelResponse* proto) {
  proto->Clear();
  proto->set_num_states(model.num_states());
  proto->set_num_actions(model.num_actions());
  for (int64_t s = 0; s < model.num_states(); ++s) {
    for (int64_t a = 0; a < model.num_actions(); ++a) {
      for (const Transition& t : model.outcomes(s, a)) {
        v1::Transition* out = proto->add_transitions();
        out->set_state(s);
        out->set_action(a);
        out->set_probability(t.probability);
        out->set_next_state(t.next_state);
        out->set_reward(t.reward);
        out->set_terminated(t.terminated);
      }
    }
  }
}

absl::StatusOr<TransitionModel> TransitionModelFromProto(
    const v1::GetTransitionModelResponse& proto) {
  const int64_t states = proto.num_states();
  const int64_t actions = proto.num_actions();
  if (states <= 0 || actions <= 0 || states > (int64_t{1} << 31) / actions) {
    return absl::InvalidArgumentError(absl::StrCat("transition model has an invalid size: ", states,
                                                   " states x ", actions, " actions"));
  }
  TransitionModel model(states, actions);
  for (const v1::Transition& t : proto.transitions()) {
    if (t.state() < 0 || t.state() >= states || t.action() < 0 || t.action() >= actions ||
        t.next_state() < 0 || t.next_state() >= states) {
      return absl::InvalidArgumentError(absl::StrCat("transition (", t.state(), ", ", t.action(),
                                                     ") -> ", t.next_state(), " is out of range"));
    }
    model.mutable_outcomes(t.state(), t.action())
        .push_back({t.probability(), t.next_state(), t.reward(), t.terminated()});
  }
  return model;
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

void StatusToProto(const absl::Status& status, v1::SessionError* proto) {
  proto->set_code(static_cast<int>(status.code()));
  proto->set_message(std::string(status.message()));
}

absl::Status StatusFromProto(const v1::SessionError& proto) {
  if (proto.code() == 0) {
    return absl::UnknownError(
        absl::StrCat("the server refused the request with code 0 (OK): ", proto.message()));
  }
  return absl::Status(static_cast<absl::StatusCode>(proto.code()), proto.message());
}

}  // namespace gymrpc::wire
