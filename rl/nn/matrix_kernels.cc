#include "rl/nn/matrix_kernels.h"

#include <cstdio>
#include <cstdlib>

namespace gymrpc::nn {

// The entry points of matrix_product_kernel.cc and adam_kernel.cc, one pair per set it is compiled
// as.
namespace portable {
void MultiplyFloat(const Product<float>& product);
void MultiplyDouble(const Product<double>& product);
void AdamFloat(const AdamUpdate<float>& update);
void AdamDouble(const AdamUpdate<double>& update);
}  // namespace portable
#ifdef GYMRPC_NN_HAVE_AVX2_FMA_KERNELS
namespace avx2_fma {
void MultiplyFloat(const Product<float>& product);
void MultiplyDouble(const Product<double>& product);
void AdamFloat(const AdamUpdate<float>& update);
void AdamDouble(const AdamUpdate<double>& update);
}  // namespace avx2_fma
#endif

namespace {

constexpr KernelSet kPortable = {KernelIsa::kPortable, portable::MultiplyFloat,
                                 portable::MultiplyDouble, portable::AdamFloat,
                                 portable::AdamDouble};
#ifdef GYMRPC_NN_HAVE_AVX2_FMA_KERNELS
constexpr KernelSet kAvx2Fma = {KernelIsa::kAvx2Fma, avx2_fma::MultiplyFloat,
                                avx2_fma::MultiplyDouble, avx2_fma::AdamFloat,
                                avx2_fma::AdamDouble};
#endif

}  // namespace

std::string_view KernelIsaName(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kPortable:
      return "portable";
    case KernelIsa::kAvx2Fma:
      return "avx2_fma";
  }
  return "unknown";
}

bool KernelIsaSupported(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kPortable:
      return true;
    case KernelIsa::kAvx2Fma:
#ifdef GYMRPC_NN_HAVE_AVX2_FMA_KERNELS
      // libgcc's (and compiler-rt's) CPUID reading, which also checks that the OS saves the
      // YMM registers (XGETBV) before it reports AVX2; the init makes it safe before main.
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
      return false;
#endif
  }
  return false;
}

const KernelSet& KernelSetFor(KernelIsa isa) {
#ifdef GYMRPC_NN_HAVE_AVX2_FMA_KERNELS
  if (isa == KernelIsa::kAvx2Fma) return kAvx2Fma;
#endif
  (void)isa;
  return kPortable;
}

const KernelSet& ChooseKernelSet(std::string_view requested) {
  if (requested == KernelIsaName(KernelIsa::kPortable)) return kPortable;
  const bool avx2 = KernelIsaSupported(KernelIsa::kAvx2Fma);
  if (!requested.empty() && !(requested == KernelIsaName(KernelIsa::kAvx2Fma) && avx2)) {
    // The library has no logger of its own, and a name that is not granted must not pass
    // unseen.
    std::fprintf(stderr,
                 "gymrpc: GYMRPC_NN_KERNELS=%.*s is not a kernel set this CPU runs (portable%s); "
                 "using %s\n",
                 static_cast<int>(requested.size()), requested.data(), avx2 ? ", avx2_fma" : "",
                 avx2 ? "avx2_fma" : "portable");
  }
  return avx2 ? KernelSetFor(KernelIsa::kAvx2Fma) : kPortable;
}

const KernelSet& Kernels() {
  static const KernelSet* const kernels = [] {
    const char* requested = std::getenv("GYMRPC_NN_KERNELS");
    return &ChooseKernelSet(requested == nullptr ? "" : requested);
  }();
  return *kernels;
}

}  // namespace gymrpc::nn
