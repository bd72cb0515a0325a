// The kernels of matrix_kernels.h: every kernel set this CPU runs gives the product of plain
// loops (in double) for every transpose, with accumulation, on strided blocks, and past the size
// at which products are tiled, and Adam's update of plain loops, subnormal moments flushed; the
// run-time choice follows GYMRPC_NN_KERNELS.
#include "rl/nn/matrix_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "common/rng.h"

namespace gymrpc::nn {
namespace {

// A column-major matrix with a stride larger than its rows, so that the kernels see a block of
// a bigger buffer, as the networks' workspace columns are.
template <typename T>
struct Buffer {
  Buffer(std::ptrdiff_t rows, std::ptrdiff_t cols, Rng& rng)
      : rows(rows), cols(cols), stride(rows + 3), values(static_cast<size_t>(stride * cols)) {
    for (T& value : values) value = static_cast<T>(rng.Uniform(-1.0, 1.0));
  }
  T At(std::ptrdiff_t i, std::ptrdiff_t j) const { return values[i + j * stride]; }
  StridedMatrix<const T> Const() const { return {values.data(), rows, cols, stride}; }
  StridedMatrix<T> Mutable() { return {values.data(), rows, cols, stride}; }

  std::ptrdiff_t rows;
  std::ptrdiff_t cols;
  std::ptrdiff_t stride;
  std::vector<T> values;
};

struct Shape {
  std::ptrdiff_t rows;
  std::ptrdiff_t depth;
  std::ptrdiff_t cols;
};

std::vector<KernelIsa> SupportedIsas() {
  std::vector<KernelIsa> isas;
  for (const KernelIsa isa : {KernelIsa::kPortable, KernelIsa::kAvx2Fma}) {
    if (KernelIsaSupported(isa)) isas.push_back(isa);
  }
  return isas;
}

template <typename T>
void Multiply(const KernelSet& kernels, const Product<T>& product) {
  if constexpr (std::is_same_v<T, float>) {
    kernels.multiply_float(product);
  } else {
    kernels.multiply_double(product);
  }
}

template <typename T>
void CheckProducts(const KernelSet& kernels, double tolerance) {
  Rng rng(7);
  // 4-64-64-2 layers at batch 1 and 256, odd sizes, and 300-deep products past the tiling
  // budget of 128 KiB.
  for (const Shape shape : {Shape{64, 4, 1}, Shape{64, 64, 256}, Shape{2, 64, 256}, Shape{5, 7, 3},
                            Shape{300, 300, 200}, Shape{33, 1000, 9}}) {
    for (const bool transpose_lhs : {false, true}) {
      for (const bool transpose_rhs : {false, true}) {
        for (const bool accumulate : {false, true}) {
          SCOPED_TRACE(testing::Message()
                       << KernelIsaName(kernels.isa) << " " << shape.rows << "x" << shape.depth
                       << "x" << shape.cols << " transpose " << transpose_lhs << transpose_rhs
                       << " accumulate " << accumulate);
          const Buffer<T> lhs = transpose_lhs ? Buffer<T>(shape.depth, shape.rows, rng)
                                              : Buffer<T>(shape.rows, shape.depth, rng);
          const Buffer<T> rhs = transpose_rhs ? Buffer<T>(shape.cols, shape.depth, rng)
                                              : Buffer<T>(shape.depth, shape.cols, rng);
          Buffer<T> dst(shape.rows, shape.cols, rng);
          const Buffer<T> before = dst;
          Multiply(kernels, Product<T>{.lhs = lhs.Const(),
                                       .transpose_lhs = transpose_lhs,
                                       .rhs = rhs.Const(),
                                       .transpose_rhs = transpose_rhs,
                                       .dst = dst.Mutable(),
                                       .accumulate = accumulate});
          double worst = 0;
          for (std::ptrdiff_t i = 0; i < shape.rows; ++i) {
            for (std::ptrdiff_t j = 0; j < shape.cols; ++j) {
              double expected = accumulate ? before.At(i, j) : 0.0;
              for (std::ptrdiff_t k = 0; k < shape.depth; ++k) {
                const double a = transpose_lhs ? lhs.At(k, i) : lhs.At(i, k);
                const double b = transpose_rhs ? rhs.At(j, k) : rhs.At(k, j);
                expected += a * b;
              }
              worst = std::max(worst, std::abs(dst.At(i, j) - expected));
            }
          }
          // Each term is below 1 in magnitude: the error grows with the depth at most.
          EXPECT_LE(worst, tolerance * static_cast<double>(shape.depth));
          // The padding between columns is not written.
          for (std::ptrdiff_t j = 0; j < shape.cols; ++j) {
            for (std::ptrdiff_t i = shape.rows; i < dst.stride; ++i) {
              ASSERT_EQ(dst.At(i, j), before.At(i, j));
            }
          }
        }
      }
    }
  }
}

TEST(MatrixKernelsTest, EverySupportedSetMultipliesFloats) {
  for (const KernelIsa isa : SupportedIsas()) CheckProducts<float>(KernelSetFor(isa), 1e-6);
}

TEST(MatrixKernelsTest, EverySupportedSetMultipliesDoubles) {
  for (const KernelIsa isa : SupportedIsas()) CheckProducts<double>(KernelSetFor(isa), 1e-14);
}

template <typename T>
void CheckAdam(const KernelSet& kernels) {
  SCOPED_TRACE(KernelIsaName(kernels.isa));
  Rng rng(3);
  const std::ptrdiff_t size = 37;
  std::vector<T> parameters(size), gradients(size), first(size), second(size);
  for (std::ptrdiff_t i = 0; i < size; ++i) {
    parameters[i] = static_cast<T>(rng.Uniform(-1.0, 1.0));
    gradients[i] = static_cast<T>(rng.Uniform(-1.0, 1.0));
    first[i] = static_cast<T>(rng.Uniform(-0.1, 0.1));
    second[i] = static_cast<T>(rng.Uniform(0.0, 0.1));
  }
  // A dead unit's moments, decayed into the subnormal range, with a zero gradient.
  gradients[0] = 0;
  first[0] = std::numeric_limits<T>::denorm_min() * 8;
  second[0] = std::numeric_limits<T>::denorm_min() * 8;
  const std::vector<T> parameters_before = parameters, first_before = first, second_before = second;
  const AdamUpdate<T> update{.parameters = parameters.data(),
                             .gradients = gradients.data(),
                             .first_moment = first.data(),
                             .second_moment = second.data(),
                             .size = size,
                             .beta1 = T(0.9),
                             .beta2 = T(0.999),
                             .step_size = T(1e-3),
                             .inverse_bias_correction2_sqrt = T(1.5),
                             .epsilon = T(1e-8)};
  if constexpr (std::is_same_v<T, float>) {
    kernels.adam_float(update);
  } else {
    kernels.adam_double(update);
  }
  for (std::ptrdiff_t i = 1; i < size; ++i) {
    const double m = 0.9 * first_before[i] + 0.1 * gradients[i];
    const double v = 0.999 * second_before[i] + 0.001 * gradients[i] * gradients[i];
    const double expected = parameters_before[i] - 1e-3 * m / (std::sqrt(v) * 1.5 + 1e-8);
    EXPECT_NEAR(first[i], m, 1e-6);
    EXPECT_NEAR(second[i], v, 1e-6);
    EXPECT_NEAR(parameters[i], expected, 1e-5);
  }
  // The subnormal moments flush to zero and leave their parameter as it was.
  EXPECT_EQ(first[0], T{0});
  EXPECT_EQ(second[0], T{0});
  EXPECT_EQ(parameters[0], parameters_before[0]);
}

TEST(MatrixKernelsTest, EverySupportedSetStepsAdamAndFlushesSubnormals) {
  for (const KernelIsa isa : SupportedIsas()) {
    CheckAdam<float>(KernelSetFor(isa));
    CheckAdam<double>(KernelSetFor(isa));
  }
}

TEST(MatrixKernelsTest, AdamLeavesTheThreadsFloatingPointModeAsItWas) {
  // A subnormal product made after the update is still subnormal: the flush was the update's.
  volatile float tiny = std::numeric_limits<float>::min();
  std::vector<float> values(4, 1.0f);
  for (const KernelIsa isa : SupportedIsas()) {
    KernelSetFor(isa).adam_float({.parameters = values.data(),
                                  .gradients = values.data(),
                                  .first_moment = values.data(),
                                  .second_moment = values.data(),
                                  .size = 0,
                                  .beta1 = 0.9f,
                                  .beta2 = 0.999f,
                                  .step_size = 1e-3f,
                                  .inverse_bias_correction2_sqrt = 1.0f,
                                  .epsilon = 1e-8f});
    const float product = tiny * 0.5f;
    EXPECT_GT(product, 0.0f) << KernelIsaName(isa);
  }
}

TEST(MatrixKernelsTest, TheSetsAreWhatTheirNamesSay) {
  EXPECT_EQ(KernelIsaName(KernelIsa::kPortable), "portable");
  EXPECT_EQ(KernelIsaName(KernelIsa::kAvx2Fma), "avx2_fma");
  EXPECT_TRUE(KernelIsaSupported(KernelIsa::kPortable));
  for (const KernelIsa isa : SupportedIsas()) EXPECT_EQ(KernelSetFor(isa).isa, isa);
}

TEST(MatrixKernelsTest, TheChoiceFollowsTheRequestAndTheCpu) {
  const KernelIsa best =
      KernelIsaSupported(KernelIsa::kAvx2Fma) ? KernelIsa::kAvx2Fma : KernelIsa::kPortable;
  EXPECT_EQ(ChooseKernelSet("").isa, best);
  EXPECT_EQ(ChooseKernelSet("portable").isa, KernelIsa::kPortable);
  EXPECT_EQ(ChooseKernelSet("avx2_fma").isa, best);
  testing::internal::CaptureStderr();
  EXPECT_EQ(ChooseKernelSet("sse9").isa, best);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("GYMRPC_NN_KERNELS=sse9"),
            std::string::npos);
  EXPECT_EQ(Kernels().isa, ChooseKernelSet(std::getenv("GYMRPC_NN_KERNELS") == nullptr
                                               ? ""
                                               : std::getenv("GYMRPC_NN_KERNELS"))
                               .isa);
}

}  // namespace
}  // namespace gymrpc::nn
