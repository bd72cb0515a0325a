// Packed infos: a vector environment's per-copy infos as the wire carries them when the client
// asks at Make (MakeRequest.pack_infos): each key whose values are bools, numbers or
// equal-shape lists of them becomes one typed tensor over the copies with a presence mask
// (v1::PackedInfo, Gymnasium's info[key] and info["_key"]), and only the rest stays in one
// google.protobuf.Struct per copy. Why: a Struct per copy is a protobuf map of Values, built,
// serialized, parsed and converted back key by key and copy by copy (Taxi's two keys at 256
// copies: 27 KB, and about ten times the time of packing them into 1.8 KB and back).
#ifndef GYMRPC_WIRE_PACKED_INFOS_H_
#define GYMRPC_WIRE_PACKED_INFOS_H_

#include <vector>

#include "absl/status/statusor.h"
#include "common/value.h"
#include "google/protobuf/repeated_ptr_field.h"
#include "google/protobuf/struct.pb.h"
#include "gymrpc/v1/env_service.pb.h"

namespace gymrpc::wire {

using PackedInfoList = google::protobuf::RepeatedPtrField<v1::PackedInfo>;
using StructList = google::protobuf::RepeatedPtrField<google::protobuf::Struct>;

// Appends the keys of `infos` (one per copy) that pack to `packed`, ordered by key, and the
// copies' other keys to `per_copy`: one Struct per copy, or none at all when no copy has a key
// left over. Numbers travel as int64 when every number of the key is a whole number that a
// double holds exactly as an int64 (|x| <= 2^53, not -0), as float64 otherwise.
void PackInfos(const std::vector<Struct>& infos, PackedInfoList* packed, StructList* per_copy);

// The `num_envs` per-copy infos that PackInfos was given, exactly: `per_copy` (num_envs Structs,
// or none) with every packed key added to the copies its mask marks. Also takes what a server
// that does not pack sends (everything in `per_copy`, `packed` empty). InvalidArgument for
// answers no server sends: a per-copy count other than num_envs or 0, a packed tensor that is
// not (num_envs, ...) of bool, int64 or float64 or whose shape PackInfos never makes, a mask of
// another length, a key both packed and in a copy's Struct (or packed twice).
absl::StatusOr<std::vector<Struct>> UnpackInfos(const PackedInfoList& packed,
                                                const StructList& per_copy, int num_envs);

}  // namespace gymrpc::wire

#endif  // GYMRPC_WIRE_PACKED_INFOS_H_
