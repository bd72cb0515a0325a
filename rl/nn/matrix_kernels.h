// The nn module's hot loops (the matrix products and Adam's update), compiled once per
// instruction set and picked at run time.
//
// Eigen chooses its vector kernels when it is compiled (SSE2 for the default x86-64 target,
// AVX2 and FMA with -mavx2 -mfma), so a portable binary would multiply with SSE2 on every CPU.
// matrix_product_kernel.cc is therefore compiled twice, into two namespaces: with the default
// flags and with -mavx2 -mfma, each against a copy of Eigen renamed by the preprocessor, so that
// no AVX2 instantiation of an Eigen template can stand in for the portable one at link time.
// Kernels() picks one set, once, from the CPU (CPUID, with the OS's YMM support): AVX2 with FMA
// where the CPU has them, the portable set otherwise, so the same binary runs on any x86-64 CPU.
//
// FMA rounds a * b + c once instead of twice, so the two sets give results that differ in the
// last bits, and a training of a fixed seed follows a different trajectory on an AVX2 machine.
// GYMRPC_NN_KERNELS=portable in the environment forces the portable set (to reproduce a figure
// measured with it); GYMRPC_NN_KERNELS=avx2_fma asks for the other one, which is granted only
// where the CPU runs it.
//
// The interface carries plain pointers, not Eigen types: each kernel set has Eigen types of its
// own namespace.
#ifndef GYMRPC_RL_NN_MATRIX_KERNELS_H_
#define GYMRPC_RL_NN_MATRIX_KERNELS_H_

#include <cstddef>
#include <string_view>

namespace gymrpc::nn {

// A column-major matrix in memory: rows x cols, element (i, j) at data[i + j * stride], as an
// Eigen matrix, Map or block of one stores it.
template <typename T>
struct StridedMatrix {
  T* data;
  std::ptrdiff_t rows;
  std::ptrdiff_t cols;
  std::ptrdiff_t stride;
};

// dst = op(lhs) * op(rhs), or dst += op(lhs) * op(rhs) when accumulate, where op transposes its
// operand when the flag says so. Shapes must agree (dst is op(lhs).rows x op(rhs).cols) and dst
// must not overlap the operands.
template <typename T>
struct Product {
  StridedMatrix<const T> lhs;
  bool transpose_lhs = false;
  StridedMatrix<const T> rhs;
  bool transpose_rhs = false;
  StridedMatrix<T> dst;
  bool accumulate = false;
};

// One Adam step over `size` parameters (adam.h): with g the gradient,
//   m <- beta1 m + (1 - beta1) g,   v <- beta2 v + (1 - beta2) g^2,
//   parameters <- parameters - step_size m / (sqrt(v) inverse_bias_correction2_sqrt + epsilon).
// Subnormal numbers are flushed to zero inside it (the SSE control word's FTZ and DAZ, restored
// after): the moments of a parameter whose gradient stays 0 (a dead ReLU's) decay geometrically
// into the subnormal range within a few hundred steps, where every multiplication takes a
// microcode assist of ~100 cycles (a fifth of a DDPG training's time). A subnormal moment moves
// its parameter by less than an ulp, so flushing it changes no parameter.
template <typename T>
struct AdamUpdate {
  T* parameters;
  const T* gradients;
  T* first_moment;
  T* second_moment;
  std::ptrdiff_t size;
  T beta1;
  T beta2;
  T step_size;
  T inverse_bias_correction2_sqrt;
  T epsilon;
};

enum class KernelIsa {
  kPortable,  // what the compiler's target gives (SSE2 on the default x86-64 target)
  kAvx2Fma,   // AVX2 and FMA (x86-64-v3's vector extensions)
};

// One compiled set of kernels.
struct KernelSet {
  KernelIsa isa;
  void (*multiply_float)(const Product<float>& product);
  void (*multiply_double)(const Product<double>& product);
  void (*adam_float)(const AdamUpdate<float>& update);
  void (*adam_double)(const AdamUpdate<double>& update);
};

// "portable" or "avx2_fma".
std::string_view KernelIsaName(KernelIsa isa);

// Whether this CPU (and OS) runs `isa`'s kernels, and the binary has them.
bool KernelIsaSupported(KernelIsa isa);

// The kernel set of `isa`; only call it for a supported isa.
const KernelSet& KernelSetFor(KernelIsa isa);

// The set that GYMRPC_NN_KERNELS=`requested` picks on this CPU: the portable one for
// "portable", AVX2 and FMA for "avx2_fma" or "" where the CPU runs them, the portable one
// otherwise. A name it cannot grant is said on stderr.
const KernelSet& ChooseKernelSet(std::string_view requested);

// The set every product of the nn module runs on: ChooseKernelSet of the environment's
// GYMRPC_NN_KERNELS, chosen on the first call and the same for the rest of the process.
const KernelSet& Kernels();

// dst (+)= op(lhs) * op(rhs) on Kernels().
inline void Multiply(const Product<float>& product) { Kernels().multiply_float(product); }
inline void Multiply(const Product<double>& product) { Kernels().multiply_double(product); }

// One Adam step on Kernels().
inline void ApplyAdam(const AdamUpdate<float>& update) { Kernels().adam_float(update); }
inline void ApplyAdam(const AdamUpdate<double>& update) { Kernels().adam_double(update); }

}  // namespace gymrpc::nn

#endif  // GYMRPC_RL_NN_MATRIX_KERNELS_H_
