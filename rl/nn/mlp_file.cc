#include "rl/nn/mlp_file.h"

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"

namespace gymrpc::nn {
namespace {

constexpr char kMagic[8] = {'G', 'Y', 'M', 'R', 'P', 'C', 'N', 'N'};
constexpr uint32_t kFormatVersion = 1;
// magic, version, scalar size, two activations, K; then K sizes, the count, the parameters.
constexpr size_t kFixedHeaderBytes = 8 + 4 * 5;
constexpr size_t kHashBytes = 8;
constexpr uint64_t kMaxFileBytes =
    kFixedHeaderBytes + 4 * kMaxLayerSizes + 8 + 8 * kMaxParameters + kHashBytes;

uint64_t Fnv1a64(absl::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

void AppendUint(std::string& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

uint64_t ReadUint(absl::string_view bytes, size_t offset, int width) {
  uint64_t value = 0;
  for (int i = 0; i < width; ++i) {
    value |= uint64_t{static_cast<unsigned char>(bytes[offset + i])} << (8 * i);
  }
  return value;
}

template <typename T>
using Bits = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;

// A serialized network, checked against the format but not yet against any network.
struct ParsedNetwork {
  uint32_t scalar_bytes = 0;
  Activation hidden_activation = Activation::kRelu;
  Activation output_activation = Activation::kIdentity;
  std::vector<int> sizes;
  absl::string_view parameters;  // count * scalar_bytes bytes
};

absl::StatusOr<ParsedNetwork> Parse(absl::string_view bytes) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return absl::DataLossError("not a gymrpc network (the file does not start with GYMRPCNN)");
  }
  if (bytes.size() < kFixedHeaderBytes) {
    return absl::DataLossError(absl::StrCat(
        "truncated: ", bytes.size(), " bytes, shorter than the header's ", kFixedHeaderBytes));
  }
  ParsedNetwork parsed;
  const uint64_t version = ReadUint(bytes, 8, 4);
  if (version != kFormatVersion) {
    return absl::InvalidArgumentError(
        absl::StrCat("format version ", version, "; this build reads version ", kFormatVersion));
  }
  parsed.scalar_bytes = static_cast<uint32_t>(ReadUint(bytes, 12, 4));
  if (parsed.scalar_bytes != 4 && parsed.scalar_bytes != 8) {
    return absl::DataLossError(
        absl::StrCat("scalar size ", parsed.scalar_bytes, " bytes; allowed: 4 or 8"));
  }
  const uint32_t activations[2] = {static_cast<uint32_t>(ReadUint(bytes, 16, 4)),
                                   static_cast<uint32_t>(ReadUint(bytes, 20, 4))};
  for (int i = 0; i < 2; ++i) {
    if (!IsValidActivation(activations[i])) {
      return absl::DataLossError(absl::StrCat(i == 0 ? "hidden" : "output", " activation code ",
                                              activations[i], "; allowed: 0, 1, 2"));
    }
  }
  parsed.hidden_activation = static_cast<Activation>(activations[0]);
  parsed.output_activation = static_cast<Activation>(activations[1]);
  const uint64_t num_sizes = ReadUint(bytes, 24, 4);
  if (num_sizes < 2 || num_sizes > kMaxLayerSizes) {
    return absl::DataLossError(
        absl::StrCat(num_sizes, " layer sizes; allowed: 2 to ", kMaxLayerSizes));
  }
  const size_t count_offset = kFixedHeaderBytes + 4 * num_sizes;
  const size_t parameters_offset = count_offset + 8;
  if (bytes.size() < parameters_offset) {
    return absl::DataLossError(absl::StrCat(
        "truncated: ", bytes.size(), " bytes, shorter than the header's ", parameters_offset));
  }
  for (uint64_t i = 0; i < num_sizes; ++i) {
    const uint64_t size = ReadUint(bytes, kFixedHeaderBytes + 4 * i, 4);
    if (size < 1 || size > kMaxLayerSize) {
      return absl::DataLossError(
          absl::StrCat("layer size ", i, " is ", size, "; allowed: 1 to ", kMaxLayerSize));
    }
    parsed.sizes.push_back(static_cast<int>(size));
  }
  const uint64_t count = ReadUint(bytes, count_offset, 8);
  const uint64_t expected_count = CountParameters(parsed.sizes);
  if (count != expected_count || count > kMaxParameters) {
    return absl::DataLossError(
        absl::StrCat("parameter count ", count, " does not match layer sizes ",
                     LayerSizesString(parsed.sizes), " (", expected_count, " parameters)"));
  }
  const uint64_t expected_bytes = parameters_offset + count * parsed.scalar_bytes + kHashBytes;
  if (bytes.size() < expected_bytes) {
    return absl::DataLossError(absl::StrCat("truncated: ", bytes.size(), " bytes, the header (",
                                            LayerSizesString(parsed.sizes), ") needs ",
                                            expected_bytes));
  }
  if (bytes.size() > expected_bytes) {
    return absl::DataLossError(
        absl::StrCat(bytes.size() - expected_bytes, " trailing bytes after the network"));
  }
  const size_t hash_offset = bytes.size() - kHashBytes;
  if (ReadUint(bytes, hash_offset, 8) != Fnv1a64(bytes.substr(0, hash_offset))) {
    return absl::DataLossError("hash mismatch: the contents are corrupt");
  }
  parsed.parameters = bytes.substr(parameters_offset, count * parsed.scalar_bytes);
  return parsed;
}

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return absl::ErrnoToStatus(errno, absl::StrCat("cannot open ", path));
  std::string contents;
  char buffer[1 << 16];
  size_t read;
  while ((read = std::fread(buffer, 1, sizeof(buffer), file)) > 0) {
    contents.append(buffer, read);
    if (contents.size() > kMaxFileBytes) {
      std::fclose(file);
      return absl::DataLossError(
          absl::StrCat(path, " is larger than any network file (", kMaxFileBytes, " bytes)"));
    }
  }
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  std::fclose(file);
  if (failed) return absl::ErrnoToStatus(error, absl::StrCat("cannot read ", path));
  return contents;
}

// The scalar type mismatch, which both ways of loading refuse.
absl::Status CheckScalarBytes(const ParsedNetwork& parsed, size_t scalar_bytes) {
  if (parsed.scalar_bytes == scalar_bytes) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("the network holds float", 8 * parsed.scalar_bytes,
                                                 " parameters; this is a float", 8 * scalar_bytes,
                                                 " network"));
}

// `status` with `path` in front of its message.
absl::Status WithPath(const absl::Status& status, const std::string& path) {
  return absl::Status(status.code(), absl::StrCat(path, ": ", status.message()));
}

}  // namespace

template <typename T>
std::string SerializeMlp(const BasicMlp<T>& net) {
  const std::vector<int>& sizes = net.layer_sizes();
  const std::span<const T> parameters = net.Parameters();
  std::string out(kMagic, sizeof(kMagic));
  out.reserve(kFixedHeaderBytes + 4 * sizes.size() + 8 + sizeof(T) * parameters.size() +
              kHashBytes);
  AppendUint(out, kFormatVersion, 4);
  AppendUint(out, sizeof(T), 4);
  AppendUint(out, static_cast<uint32_t>(net.hidden_activation()), 4);
  AppendUint(out, static_cast<uint32_t>(net.output_activation()), 4);
  AppendUint(out, sizes.size(), 4);
  for (const int size : sizes) AppendUint(out, static_cast<uint64_t>(size), 4);
  AppendUint(out, static_cast<uint64_t>(parameters.size()), 8);
  for (const T value : parameters) AppendUint(out, std::bit_cast<Bits<T>>(value), sizeof(T));
  AppendUint(out, Fnv1a64(out), 8);
  return out;
}

template <typename T>
absl::Status DeserializeMlp(absl::string_view bytes, BasicMlp<T>* net) {
  ASSIGN_OR_RETURN(const ParsedNetwork parsed, Parse(bytes));
  if (parsed.sizes != net->layer_sizes() || parsed.hidden_activation != net->hidden_activation() ||
      parsed.output_activation != net->output_activation()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the network is ", LayerSizesString(parsed.sizes), " ",
        ActivationName(parsed.hidden_activation), "/", ActivationName(parsed.output_activation),
        ", this network is ", net->ShapeString()));
  }
  RETURN_IF_ERROR(CheckScalarBytes(parsed, sizeof(T)));
  const std::span<T> parameters = net->Parameters();
  for (size_t i = 0; i < parameters.size(); ++i) {
    parameters[i] = std::bit_cast<T>(
        static_cast<Bits<T>>(ReadUint(parsed.parameters, i * sizeof(T), sizeof(T))));
  }
  return absl::OkStatus();
}

template <typename T>
absl::StatusOr<BasicMlp<T>> MlpFromBytes(absl::string_view bytes) {
  ASSIGN_OR_RETURN(const ParsedNetwork parsed, Parse(bytes));
  RETURN_IF_ERROR(CheckScalarBytes(parsed, sizeof(T)));
  // Parse checked the shape against the same limits as Create, so this cannot fail; the
  // parameters it draws are all overwritten.
  const MlpConfig config{
      .input_size = parsed.sizes.front(),
      .hidden_sizes = std::vector<int>(parsed.sizes.begin() + 1, parsed.sizes.end() - 1),
      .output_size = parsed.sizes.back(),
      .hidden_activation = parsed.hidden_activation,
      .output_activation = parsed.output_activation};
  ASSIGN_OR_RETURN(BasicMlp<T> net, BasicMlp<T>::Create(config, /*seed=*/0));
  RETURN_IF_ERROR(DeserializeMlp(bytes, &net));
  return net;
}

template <typename T>
absl::Status SaveMlp(const BasicMlp<T>& net, const std::string& path) {
  return WriteFileAtomically(path, SerializeMlp(net));
}

template <typename T>
absl::Status LoadMlp(const std::string& path, BasicMlp<T>* net) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  if (absl::Status status = DeserializeMlp(bytes, net); !status.ok()) {
    return WithPath(status, path);
  }
  return absl::OkStatus();
}

template <typename T>
absl::StatusOr<BasicMlp<T>> MlpFromFile(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  absl::StatusOr<BasicMlp<T>> net = MlpFromBytes<T>(bytes);
  if (!net.ok()) return WithPath(net.status(), path);
  return net;
}

template std::string SerializeMlp(const BasicMlp<float>&);
template std::string SerializeMlp(const BasicMlp<double>&);
template absl::Status DeserializeMlp(absl::string_view, BasicMlp<float>*);
template absl::Status DeserializeMlp(absl::string_view, BasicMlp<double>*);
template absl::StatusOr<BasicMlp<float>> MlpFromBytes(absl::string_view);
template absl::StatusOr<BasicMlp<double>> MlpFromBytes(absl::string_view);
template absl::Status SaveMlp(const BasicMlp<float>&, const std::string&);
template absl::Status SaveMlp(const BasicMlp<double>&, const std::string&);
template absl::Status LoadMlp(const std::string&, BasicMlp<float>*);
template absl::Status LoadMlp(const std::string&, BasicMlp<double>*);
template absl::StatusOr<BasicMlp<float>> MlpFromFile(const std::string&);
template absl::StatusOr<BasicMlp<double>> MlpFromFile(const std::string&);

}  // namespace gymrpc::nn
