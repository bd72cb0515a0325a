#include "rl/nn/mlp.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/atomic_file.h"
#include "common/rng.h"
#include "common/status_macros.h"

namespace gymrpc::nn {
namespace {

constexpr int kMaxLayerSize = 1 << 20;
constexpr int kMaxLayerSizes = 64;  // input + up to 62 hidden + output
constexpr uint64_t kMaxParameters = uint64_t{1} << 28;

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

std::string SizesString(const std::vector<int>& sizes) { return absl::StrJoin(sizes, "-"); }

// The number of parameters of a network of these layer sizes (each in 1 .. kMaxLayerSize).
uint64_t CountParameters(const std::vector<int>& sizes) {
  uint64_t count = 0;
  for (size_t i = 0; i + 1 < sizes.size(); ++i) {
    count += static_cast<uint64_t>(sizes[i + 1]) * (static_cast<uint64_t>(sizes[i]) + 1);
  }
  return count;
}

absl::Status ValidateSizes(const std::vector<int>& sizes) {
  if (sizes.size() < 2 || sizes.size() > static_cast<size_t>(kMaxLayerSizes)) {
    return absl::InvalidArgumentError(absl::StrCat("a network has 2 to ", kMaxLayerSizes,
                                                   " layer sizes (input, hidden..., output), not ",
                                                   sizes.size()));
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < 1 || sizes[i] > kMaxLayerSize) {
      const std::string what = i == 0                  ? "input size"
                               : i + 1 == sizes.size() ? "output size"
                                                       : absl::StrCat("hidden size ", i - 1);
      return absl::InvalidArgumentError(
          absl::StrCat(what, " is ", sizes[i], "; allowed: 1 to ", kMaxLayerSize));
    }
  }
  if (const uint64_t count = CountParameters(sizes); count > kMaxParameters) {
    return absl::InvalidArgumentError(absl::StrCat("layer sizes ", SizesString(sizes), " make ",
                                                   count, " parameters, more than the limit ",
                                                   kMaxParameters));
  }
  return absl::OkStatus();
}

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
                     SizesString(parsed.sizes), " (", expected_count, " parameters)"));
  }
  const uint64_t expected_bytes = parameters_offset + count * parsed.scalar_bytes + kHashBytes;
  if (bytes.size() < expected_bytes) {
    return absl::DataLossError(absl::StrCat("truncated: ", bytes.size(), " bytes, the header (",
                                            SizesString(parsed.sizes), ") needs ", expected_bytes));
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

// dst = lhs * rhs, or dst += lhs * rhs if accumulate, as Eigen products over tiles small enough
// that Eigen packs each tile's operands on the stack. Eigen packs a product's operands into
// buffers it takes from the stack up to EIGEN_STACK_ALLOCATION_LIMIT (128 KiB) and from the heap
// beyond, freeing them after the product: layers a few hundred wide would allocate (and, as
// glibc hands the memory back to the kernel, page-fault) in every product of every step, which
// made a 4-256-256-1 update at batch 256 twice as slow. Tiles are at most kBudget / 128 deep
// (256 floats) and kBudget / depth wide and tall, so a packed tile operand never exceeds the
// limit; that shape measured fastest of the few tried, and as fast as Eigen's own blocking for
// 400-wide layers. Products that fit (every one of a 64-wide network) stay one product.
template <typename T, typename Lhs, typename Rhs>
void Multiply(const Lhs& lhs, const Rhs& rhs, Eigen::Map<MatrixX<T>> dst, bool accumulate) {
  constexpr Eigen::Index kBudget = EIGEN_STACK_ALLOCATION_LIMIT / sizeof(T);
  const Eigen::Index rows = lhs.rows();
  const Eigen::Index depth = lhs.cols();
  const Eigen::Index cols = rhs.cols();
  if (depth * std::max(rows, cols) <= kBudget) {
    if (accumulate) {
      dst.noalias() += lhs * rhs;
    } else {
      dst.noalias() = lhs * rhs;
    }
    return;
  }
  const Eigen::Index tile_depth = std::min<Eigen::Index>(depth, kBudget / 128);
  const Eigen::Index tile_side = kBudget / tile_depth;
  for (Eigen::Index d = 0; d < depth; d += tile_depth) {
    const Eigen::Index dk = std::min(tile_depth, depth - d);
    const bool add = accumulate || d > 0;
    for (Eigen::Index c = 0; c < cols; c += tile_side) {
      const Eigen::Index nc = std::min(tile_side, cols - c);
      for (Eigen::Index r = 0; r < rows; r += tile_side) {
        const Eigen::Index nr = std::min(tile_side, rows - r);
        auto tile = dst.block(r, c, nr, nc);
        if (add) {
          tile.noalias() += lhs.block(r, d, nr, dk) * rhs.block(d, c, dk, nc);
        } else {
          tile.noalias() = lhs.block(r, d, nr, dk) * rhs.block(d, c, dk, nc);
        }
      }
    }
  }
}

}  // namespace

template <typename T>
BasicMlp<T>::BasicMlp(std::vector<int> sizes, Activation hidden_activation,
                      Activation output_activation)
    : sizes_(std::move(sizes)),
      hidden_activation_(hidden_activation),
      output_activation_(output_activation) {
  Eigen::Index offset = 0;
  for (size_t i = 0; i + 1 < sizes_.size(); ++i) {
    const Eigen::Index weights = offset;
    offset += Eigen::Index{sizes_[i + 1]} * sizes_[i];
    offsets_.push_back({weights, offset});
    offset += sizes_[i + 1];
  }
  params_ = Vector::Zero(offset);
  grads_ = Vector::Zero(offset);
  activations_.resize(sizes_.size());
  deltas_.resize(sizes_.size());
}

template <typename T>
absl::StatusOr<BasicMlp<T>> BasicMlp<T>::Create(const MlpConfig& config, uint64_t seed) {
  std::vector<int> sizes = {config.input_size};
  sizes.insert(sizes.end(), config.hidden_sizes.begin(), config.hidden_sizes.end());
  sizes.push_back(config.output_size);
  RETURN_IF_ERROR(ValidateSizes(sizes));
  for (const Activation activation : {config.hidden_activation, config.output_activation}) {
    if (!IsValidActivation(static_cast<uint32_t>(activation))) {
      return absl::InvalidArgumentError(
          absl::StrCat("activation value ", static_cast<uint32_t>(activation),
                       " is not one of identity (0), relu (1), tanh (2)"));
    }
  }
  if (!(config.output_init_bound >= 0.0) || !std::isfinite(config.output_init_bound)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "output_init_bound is ", config.output_init_bound, "; allowed: a finite value >= 0"));
  }
  BasicMlp net(std::move(sizes), config.hidden_activation, config.output_activation);
  Rng rng(seed);
  for (int layer = 0; layer < net.num_layers(); ++layer) {
    const bool narrow = layer + 1 == net.num_layers() && config.output_init_bound > 0.0;
    const double bound = narrow ? config.output_init_bound : 1.0 / std::sqrt(net.sizes_[layer]);
    MatrixMap weights = net.Weights(layer);
    for (Eigen::Index row = 0; row < weights.rows(); ++row) {
      for (Eigen::Index col = 0; col < weights.cols(); ++col) {
        weights(row, col) = static_cast<T>(rng.Uniform(-bound, bound));
      }
    }
    VectorMap biases = net.Biases(layer);
    for (Eigen::Index row = 0; row < biases.size(); ++row) {
      biases(row) = static_cast<T>(rng.Uniform(-bound, bound));
    }
  }
  return net;
}

template <typename T>
absl::StatusOr<BasicMlp<T>> BasicMlp<T>::FromBytes(absl::string_view bytes) {
  ASSIGN_OR_RETURN(ParsedNetwork parsed, Parse(bytes));
  if (parsed.scalar_bytes != sizeof(T)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the network holds float", 8 * parsed.scalar_bytes,
                     " parameters; this is a float", 8 * sizeof(T), " network"));
  }
  BasicMlp net(std::move(parsed.sizes), parsed.hidden_activation, parsed.output_activation);
  RETURN_IF_ERROR(net.Deserialize(bytes));
  return net;
}

template <typename T>
absl::StatusOr<BasicMlp<T>> BasicMlp<T>::FromFile(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  absl::StatusOr<BasicMlp> net = FromBytes(bytes);
  if (!net.ok()) {
    return absl::Status(net.status().code(), absl::StrCat(path, ": ", net.status().message()));
  }
  return net;
}

template <typename T>
bool BasicMlp<T>::SameShape(const BasicMlp& other) const {
  return sizes_ == other.sizes_ && hidden_activation_ == other.hidden_activation_ &&
         output_activation_ == other.output_activation_;
}

template <typename T>
std::string BasicMlp<T>::ShapeString() const {
  return absl::StrCat(SizesString(sizes_), " ", ActivationName(hidden_activation_), "/",
                      ActivationName(output_activation_));
}

template <typename T>
void BasicMlp<T>::Reserve(Eigen::Index batch_size) {
  if (batch_size <= capacity_) return;
  capacity_ = batch_size;
  for (size_t i = 0; i < sizes_.size(); ++i) {
    activations_[i].resize(sizes_[i], capacity_);
    deltas_[i].resize(sizes_[i], capacity_);
  }
}

template <typename T>
typename BasicMlp<T>::MatrixMap BasicMlp<T>::Columns(std::vector<Matrix>& buffers, int index,
                                                     Eigen::Index batch) {
  return MatrixMap(buffers[index].data(), sizes_[index], batch);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::Forward(
    const Eigen::Ref<const Matrix>& input) {
  if (input.rows() != input_size()) {
    return absl::InvalidArgumentError(absl::StrCat("Forward: the input has ", input.rows(),
                                                   " rows; the network (", ShapeString(),
                                                   ") takes ", input_size()));
  }
  const Eigen::Index batch = input.cols();
  Reserve(batch);
  Columns(activations_, 0, batch) = input;
  for (int layer = 0; layer < num_layers(); ++layer) {
    MatrixMap z = Columns(activations_, layer + 1, batch);
    Multiply<T>(Weights(layer), Columns(activations_, layer, batch), z, /*accumulate=*/false);
    z.colwise() += Biases(layer);
    ActivateInPlace(LayerActivation(layer), z);
  }
  batch_ = batch;
  return ConstMatrixMap(activations_.back().data(), output_size(), batch);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::Backward(
    const Eigen::Ref<const Matrix>& grad_output) {
  return BackwardImpl(grad_output, /*accumulate_parameter_gradients=*/true);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::InputGradient(
    const Eigen::Ref<const Matrix>& grad_output) {
  return BackwardImpl(grad_output, /*accumulate_parameter_gradients=*/false);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::BackwardImpl(
    const Eigen::Ref<const Matrix>& grad_output, bool accumulate_parameter_gradients) {
  if (batch_ < 0) {
    return absl::FailedPreconditionError("Backward before any Forward");
  }
  if (grad_output.rows() != output_size() || grad_output.cols() != batch_) {
    return absl::InvalidArgumentError(
        absl::StrCat("Backward: the output gradient is ", grad_output.rows(), " x ",
                     grad_output.cols(), "; the last Forward's output was ", output_size(), " x ",
                     batch_, " (", ShapeString(), ")"));
  }
  const Eigen::Index batch = batch_;
  const int last = num_layers();
  MatrixMap delta = Columns(deltas_, last, batch);
  delta = grad_output;
  MultiplyByDerivative(output_activation_, Columns(activations_, last, batch), delta);
  for (int layer = last - 1; layer >= 0; --layer) {
    const MatrixMap layer_delta = Columns(deltas_, layer + 1, batch);
    const MatrixMap layer_input = Columns(activations_, layer, batch);
    if (accumulate_parameter_gradients) {
      Multiply<T>(layer_delta, layer_input.transpose(), WeightGradients(layer),
                  /*accumulate=*/true);
      BiasGradients(layer) += layer_delta.rowwise().sum();
    }
    MatrixMap input_delta = Columns(deltas_, layer, batch);
    Multiply<T>(Weights(layer).transpose(), layer_delta, input_delta, /*accumulate=*/false);
    if (layer > 0) MultiplyByDerivative(hidden_activation_, layer_input, input_delta);
  }
  return ConstMatrixMap(deltas_.front().data(), input_size(), batch);
}

template <typename T>
void BasicMlp<T>::ZeroGrad() {
  grads_.setZero();
}

template <typename T>
typename BasicMlp<T>::MatrixMap BasicMlp<T>::Weights(int layer) {
  return MatrixMap(params_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::ConstMatrixMap BasicMlp<T>::Weights(int layer) const {
  return ConstMatrixMap(params_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::VectorMap BasicMlp<T>::Biases(int layer) {
  return VectorMap(params_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
typename BasicMlp<T>::ConstVectorMap BasicMlp<T>::Biases(int layer) const {
  return ConstVectorMap(params_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
typename BasicMlp<T>::MatrixMap BasicMlp<T>::WeightGradients(int layer) {
  return MatrixMap(grads_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::ConstMatrixMap BasicMlp<T>::WeightGradients(int layer) const {
  return ConstMatrixMap(grads_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::VectorMap BasicMlp<T>::BiasGradients(int layer) {
  return VectorMap(grads_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
typename BasicMlp<T>::ConstVectorMap BasicMlp<T>::BiasGradients(int layer) const {
  return ConstVectorMap(grads_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
absl::Status BasicMlp<T>::CopyFrom(const BasicMlp& source) {
  if (!SameShape(source)) {
    return absl::InvalidArgumentError(absl::StrCat("CopyFrom: the source is ", source.ShapeString(),
                                                   ", this network is ", ShapeString()));
  }
  params_ = source.params_;
  return absl::OkStatus();
}

template <typename T>
absl::Status BasicMlp<T>::SoftUpdateFrom(const BasicMlp& source, T tau) {
  if (!SameShape(source)) {
    return absl::InvalidArgumentError(absl::StrCat("SoftUpdateFrom: the source is ",
                                                   source.ShapeString(), ", this network is ",
                                                   ShapeString()));
  }
  if (!(tau >= T{0} && tau <= T{1})) {
    return absl::InvalidArgumentError(
        absl::StrCat("SoftUpdateFrom: tau is ", tau, "; allowed: 0 to 1"));
  }
  params_ = tau * source.params_ + (T{1} - tau) * params_;
  return absl::OkStatus();
}

template <typename T>
std::string BasicMlp<T>::Serialize() const {
  std::string out(kMagic, sizeof(kMagic));
  out.reserve(kFixedHeaderBytes + 4 * sizes_.size() + 8 + sizeof(T) * params_.size() + kHashBytes);
  AppendUint(out, kFormatVersion, 4);
  AppendUint(out, sizeof(T), 4);
  AppendUint(out, static_cast<uint32_t>(hidden_activation_), 4);
  AppendUint(out, static_cast<uint32_t>(output_activation_), 4);
  AppendUint(out, sizes_.size(), 4);
  for (const int size : sizes_) AppendUint(out, static_cast<uint64_t>(size), 4);
  AppendUint(out, static_cast<uint64_t>(params_.size()), 8);
  for (const T value : Parameters()) AppendUint(out, std::bit_cast<Bits<T>>(value), sizeof(T));
  AppendUint(out, Fnv1a64(out), 8);
  return out;
}

template <typename T>
absl::Status BasicMlp<T>::Deserialize(absl::string_view bytes) {
  ASSIGN_OR_RETURN(const ParsedNetwork parsed, Parse(bytes));
  if (parsed.sizes != sizes_ || parsed.hidden_activation != hidden_activation_ ||
      parsed.output_activation != output_activation_) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the network is ", SizesString(parsed.sizes), " ", ActivationName(parsed.hidden_activation),
        "/", ActivationName(parsed.output_activation), ", this network is ", ShapeString()));
  }
  if (parsed.scalar_bytes != sizeof(T)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the network holds float", 8 * parsed.scalar_bytes,
                     " parameters; this is a float", 8 * sizeof(T), " network"));
  }
  for (Eigen::Index i = 0; i < params_.size(); ++i) {
    params_(i) = std::bit_cast<T>(static_cast<Bits<T>>(
        ReadUint(parsed.parameters, static_cast<size_t>(i) * sizeof(T), sizeof(T))));
  }
  return absl::OkStatus();
}

template <typename T>
absl::Status BasicMlp<T>::Save(const std::string& path) const {
  return WriteFileAtomically(path, Serialize());
}

template <typename T>
absl::Status BasicMlp<T>::Load(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  if (absl::Status status = Deserialize(bytes); !status.ok()) {
    return absl::Status(status.code(), absl::StrCat(path, ": ", status.message()));
  }
  return absl::OkStatus();
}

template class BasicMlp<float>;
template class BasicMlp<double>;

}  // namespace gymrpc::nn
