// The matrix product of matrix_kernels.h, compiled once per kernel set: the build defines
// GYMRPC_NN_KERNEL_NAMESPACE (portable, avx2_fma) and the instruction-set flags, and, for every
// set but the portable one, renames Eigen's namespace (-DEigen=...) so that this file's Eigen
// instantiations are its own. Nothing but Eigen and this file's two entry points is defined
// here: a template of the standard library instantiated with AVX2 code could otherwise be the
// one the linker keeps for the whole program (tests/unit/CMakeLists.txt checks the symbols).
#include <Eigen/Dense>
#include <algorithm>

#include "rl/nn/matrix_kernels.h"

#ifndef GYMRPC_NN_KERNEL_NAMESPACE
#error "GYMRPC_NN_KERNEL_NAMESPACE names the kernel set this file is compiled as"
#endif

namespace gymrpc::nn::GYMRPC_NN_KERNEL_NAMESPACE {
namespace {

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using ConstView = Eigen::Map<const Matrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <typename T>
using View = Eigen::Map<Matrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

template <typename T>
ConstView<T> ViewOf(const StridedMatrix<const T>& m) {
  return ConstView<T>(m.data, m.rows, m.cols, Eigen::OuterStride<>(m.stride));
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
void TiledMultiply(const Lhs& lhs, const Rhs& rhs, View<T> dst, bool accumulate) {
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

template <typename T, typename Lhs>
void MultiplyByRhs(const Lhs& lhs, const Product<T>& product, View<T> dst) {
  const ConstView<T> rhs = ViewOf(product.rhs);
  if (product.transpose_rhs) {
    TiledMultiply<T>(lhs, rhs.transpose(), dst, product.accumulate);
  } else {
    TiledMultiply<T>(lhs, rhs, dst, product.accumulate);
  }
}

template <typename T>
void MultiplyProduct(const Product<T>& product) {
  const View<T> dst(product.dst.data, product.dst.rows, product.dst.cols,
                    Eigen::OuterStride<>(product.dst.stride));
  const ConstView<T> lhs = ViewOf(product.lhs);
  if (product.transpose_lhs) {
    MultiplyByRhs(lhs.transpose(), product, dst);
  } else {
    MultiplyByRhs(lhs, product, dst);
  }
}

}  // namespace

void MultiplyFloat(const Product<float>& product) { MultiplyProduct(product); }
void MultiplyDouble(const Product<double>& product) { MultiplyProduct(product); }

}  // namespace gymrpc::nn::GYMRPC_NN_KERNEL_NAMESPACE
