// The squashed Gaussian policy head of SAC (Haarnoja et al. 2018, appendix C), as
// Stable-Baselines3's SquashedDiagGaussianDistribution. The actor's output (2m x batch) holds
// the mean in rows [0, m) and the log standard deviation in rows [m, 2m), clipped to
// [kLogStdMin, kLogStdMax] = [-20, 2] (SB3's bounds; the gradient is zero outside them). With
// standard normal draws eps, a sample is reparameterised as
//   x = mean + exp(log_std) * eps,     u = tanh(x)     (u in (-1, 1)^m, the scaled action space)
//   log pi(u | s) = sum_i [ -eps_i^2 / 2 - log_std_i - log(2 pi) / 2 - log(1 - tanh(x_i)^2) ]
// with the tanh correction written log(1 - tanh(x)^2) = 2 (log 2 - x - softplus(-2 x)), exact
// and finite where tanh saturates (SB3 adds 1e-6 inside the log instead). The gradient flows
// through the sample: d log pi / d x_i = 2 u_i, d u_i / d x_i = 1 - u_i^2, d x_i / d mean_i = 1,
// d x_i / d log_std_i = std_i eps_i, and log pi has a direct -1 per log_std_i.
#ifndef GYMRPC_RL_AGENTS_SQUASHED_GAUSSIAN_H_
#define GYMRPC_RL_AGENTS_SQUASHED_GAUSSIAN_H_

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "rl/nn/activation.h"

namespace gymrpc::agents {

inline constexpr double kLogStdMin = -20.0;
inline constexpr double kLogStdMax = 2.0;

template <typename T>
using RowVectorX = Eigen::Matrix<T, 1, Eigen::Dynamic>;

template <typename T>
T ClippedLogStd(T raw) {
  return std::clamp(raw, static_cast<T>(kLogStdMin), static_cast<T>(kLogStdMax));
}

// log(1 - tanh(x)^2), exactly: 2 (log 2 - x - softplus(-2 x)).
template <typename T>
T LogTanhDerivative(T x) {
  const T z = T(-2) * x;
  const T softplus = z > T(0) ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z));
  return T(2) * (std::numbers::ln2_v<T> - x - softplus);
}

// actions (m x batch) <- tanh(mean + std * noise) and log_prob (1 x batch) <- log pi(actions),
// for the actor's output `out` (2m x batch) and standard normal draws `noise` (m x batch).
template <typename T>
void SquashedGaussianSample(const Eigen::Ref<const nn::MatrixX<T>>& out,
                            const Eigen::Ref<const nn::MatrixX<T>>& noise, nn::MatrixX<T>* actions,
                            RowVectorX<T>* log_prob) {
  const Eigen::Index m = noise.rows();
  const Eigen::Index b = noise.cols();
  if (actions->rows() != m || actions->cols() != b) actions->resize(m, b);
  if (log_prob->size() != b) log_prob->resize(b);
  const T half_log_two_pi = T(0.5) * std::log(T(2) * std::numbers::pi_v<T>);
  for (Eigen::Index j = 0; j < b; ++j) {
    T sum = T(0);
    for (Eigen::Index i = 0; i < m; ++i) {
      const T log_std = ClippedLogStd(out(m + i, j));
      const T eps = noise(i, j);
      const T x = out(i, j) + std::exp(log_std) * eps;
      (*actions)(i, j) = std::tanh(x);
      sum += T(-0.5) * eps * eps - log_std - half_log_two_pi - LogTanhDerivative(x);
    }
    (*log_prob)(j) = sum;
  }
}

// grad_out (2m x batch) <- dL/d out for the sample SquashedGaussianSample drew from `out` and
// `noise` (`actions` its result), given grad_actions = dL/d actions (m x batch) and
// grad_log_prob = dL/d log_prob (1 x batch).
template <typename T>
void SquashedGaussianBackward(const Eigen::Ref<const nn::MatrixX<T>>& out,
                              const Eigen::Ref<const nn::MatrixX<T>>& noise,
                              const Eigen::Ref<const nn::MatrixX<T>>& actions,
                              const Eigen::Ref<const nn::MatrixX<T>>& grad_actions,
                              const Eigen::Ref<const RowVectorX<T>>& grad_log_prob,
                              nn::MatrixX<T>* grad_out) {
  const Eigen::Index m = noise.rows();
  const Eigen::Index b = noise.cols();
  if (grad_out->rows() != 2 * m || grad_out->cols() != b) grad_out->resize(2 * m, b);
  for (Eigen::Index j = 0; j < b; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const T u = actions(i, j);
      const T grad_x = grad_actions(i, j) * (T(1) - u * u) + grad_log_prob(j) * T(2) * u;
      (*grad_out)(i, j) = grad_x;
      const T raw = out(m + i, j);
      const bool inside = raw >= static_cast<T>(kLogStdMin) && raw <= static_cast<T>(kLogStdMax);
      (*grad_out)(m + i, j) =
          inside ? grad_x * std::exp(ClippedLogStd(raw)) * noise(i, j) - grad_log_prob(j) : T(0);
    }
  }
}

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_SQUASHED_GAUSSIAN_H_
