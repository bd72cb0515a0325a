// The network file format: a BasicMlp (mlp.h) as bytes, to a string (the agents' files embed
// one per network, agents/agent_file.h) or to a file of its own, and back.
//
// Format (all integers little-endian, scalars IEEE-754 little-endian):
//   offset  size      field
//   0       8         magic "GYMRPCNN"
//   8       4         u32 format version, 1
//   12      4         u32 scalar size in bytes: 4 (float32) or 8 (float64)
//   16      4         u32 hidden activation (Activation's value: 0 identity, 1 relu, 2 tanh)
//   20      4         u32 output activation
//   24      4         u32 K, the number of layer sizes (2 <= K <= 64)
//   28      4 K       u32 layer sizes: input, hidden..., output (each 1 .. 2^20)
//   28+4K   8         u64 parameter count, sum over layers of size[l+1] * (size[l] + 1)
//   36+4K   s N       the N parameters, in BasicMlp::Parameters() order
//   end-8   8         u64 FNV-1a 64-bit hash of every byte before it
// Loading checks each field, the total length (a truncated file or trailing bytes are errors),
// the hash (a flipped bit is an error) and, when loading into an existing network, that layer
// sizes, activations and scalar type match; every problem is an absl::Status naming it, and a
// failed load leaves the network unchanged.
#ifndef GYMRPC_RL_NN_MLP_FILE_H_
#define GYMRPC_RL_NN_MLP_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "rl/nn/mlp.h"

namespace gymrpc::nn {

// `net` in the format above.
template <typename T>
std::string SerializeMlp(const BasicMlp<T>& net);

// `net`'s parameters <- those of a serialized network of the same shape and scalar type.
// DataLoss for damaged bytes (bad magic, truncated, trailing bytes, hash mismatch),
// InvalidArgument for a well-formed network of another shape, scalar type or format version.
template <typename T>
absl::Status DeserializeMlp(absl::string_view bytes, BasicMlp<T>* net);

// A network of the shape, activations and parameters that serialized bytes hold (they must
// hold T parameters): MlpFromBytes<float>(bytes).
template <typename T>
absl::StatusOr<BasicMlp<T>> MlpFromBytes(absl::string_view bytes);

// SerializeMlp to a file, written atomically (common/atomic_file.h), so that an interrupted
// save never leaves a half-written file under the name.
template <typename T>
absl::Status SaveMlp(const BasicMlp<T>& net, const std::string& path);

// DeserializeMlp and MlpFromBytes from a file; errors name the path (NotFound for a file that
// cannot be opened).
template <typename T>
absl::Status LoadMlp(const std::string& path, BasicMlp<T>* net);
template <typename T>
absl::StatusOr<BasicMlp<T>> MlpFromFile(const std::string& path);

}  // namespace gymrpc::nn

#endif  // GYMRPC_RL_NN_MLP_FILE_H_
