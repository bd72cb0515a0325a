// Adam's update of matrix_kernels.h, compiled once per kernel set as matrix_product_kernel.cc
// is (the same namespaces, flags and renamed Eigen). The expressions are the ones BasicAdam
// always evaluated, so the portable set computes what it did before the kernels existed, save
// for subnormal numbers.
#include <Eigen/Dense>

#include "rl/nn/matrix_kernels.h"

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#ifndef GYMRPC_NN_KERNEL_NAMESPACE
#error "GYMRPC_NN_KERNEL_NAMESPACE names the kernel set this file is compiled as"
#endif

namespace gymrpc::nn::GYMRPC_NN_KERNEL_NAMESPACE {
namespace {

// Flush-to-zero and denormals-are-zero for the scope of one update, then the caller's control
// word again (a library must not change the thread's floating-point mode for the program).
class FlushSubnormals {
 public:
#if defined(__SSE__)
  FlushSubnormals() : saved_(_mm_getcsr()) {
    _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero);
  }
  ~FlushSubnormals() { _mm_setcsr(saved_); }

 private:
  static constexpr unsigned kFlushToZero = 0x8000;
  static constexpr unsigned kDenormalsAreZero = 0x0040;
  const unsigned saved_;
#endif
};

template <typename T>
void Update(const AdamUpdate<T>& update) {
  using ArrayMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
  using ConstArrayMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;
  const FlushSubnormals flush;
  ArrayMap params(update.parameters, update.size);
  const ConstArrayMap grads(update.gradients, update.size);
  ArrayMap first_moment(update.first_moment, update.size);
  ArrayMap second_moment(update.second_moment, update.size);
  first_moment = update.beta1 * first_moment + (T{1} - update.beta1) * grads;
  second_moment = update.beta2 * second_moment + (T{1} - update.beta2) * grads.square();
  params -= update.step_size * first_moment /
            (second_moment.sqrt() * update.inverse_bias_correction2_sqrt + update.epsilon);
}

}  // namespace

void AdamFloat(const AdamUpdate<float>& update) { Update(update); }
void AdamDouble(const AdamUpdate<double>& update) { Update(update); }

}  // namespace gymrpc::nn::GYMRPC_NN_KERNEL_NAMESPACE
