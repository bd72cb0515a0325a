// wire/ is the one place where core types (common/) and gymrpc.v1 messages meet. The server
// converts a request once on the way in and a result once on the way out; the client does the
// reverse. Everything coming from the wire is checked here, so the rest of the code can trust
// it. This file holds the vocabulary every message uses: tensors, spaces, values and structs,
// the transition model, and statuses; spec_convert.h holds environment specs, results_convert.h
// what reset, step and render return, packed_infos.h a vector environment's infos.
#ifndef GYMRPC_WIRE_CONVERT_H_
#define GYMRPC_WIRE_CONVERT_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "common/tensor.h"
#include "common/value.h"
#include "google/protobuf/struct.pb.h"
#include "gymrpc/v1/env_service.pb.h"
#include "gymrpc/v1/spaces.pb.h"
#include "gymrpc/v1/tensor.pb.h"

namespace gymrpc::wire {

// InvalidArgument, naming `what` ("action"), when the dtype is unset or unknown, a dimension is
// negative, the value count does not match the shape, or values sit in another dtype's field.
absl::StatusOr<Tensor> TensorFromProto(const v1::Tensor& proto, absl::string_view what);
void TensorToProto(const Tensor& tensor, v1::Tensor* proto);

// InvalidArgument when no space is set or the bounds do not match the shape.
absl::StatusOr<Space> SpaceFromProto(const v1::Space& proto);
void SpaceToProto(const Space& space, v1::Space* proto);

Value ValueFromProto(const google::protobuf::Value& proto);
void ValueToProto(const Value& value, google::protobuf::Value* proto);
Struct StructFromProto(const google::protobuf::Struct& proto);
void StructToProto(const Struct& value, google::protobuf::Struct* proto);

// The model as the flat, state-then-action ordered list of the wire; and back, refusing
// outcomes whose state, action or next state is out of range.
void TransitionModelToProto(const TransitionModel& model, v1::GetTransitionModelResponse* proto);
absl::StatusOr<TransitionModel> TransitionModelFromProto(
    const v1::GetTransitionModelResponse& proto);

// absl and gRPC share their code numbers; these keep code and message.
grpc::Status ToGrpcStatus(const absl::Status& status);
absl::Status FromGrpcStatus(const grpc::Status& status);

// A refused Session request as SessionResponse.error carries it: the code and message its unary
// call would have failed with. `status` is not OK. Back, an error whose code is 0 (OK, which
// no server sends) reads as UNKNOWN, so that a refusal never passes for an answer.
void StatusToProto(const absl::Status& status, v1::SessionError* proto);
absl::Status StatusFromProto(const v1::SessionError& proto);

}  // namespace gymrpc::wire

#endif  // GYMRPC_WIRE_CONVERT_H_
