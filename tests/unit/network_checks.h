// Helpers for the neural agents' update tests: a double copy of an agent's float network,
// central finite differences of a loss over a network's parameters, and the first Adam step
// computed by hand.
#ifndef GYMRPC_TESTS_UNIT_NETWORK_CHECKS_H_
#define GYMRPC_TESTS_UNIT_NETWORK_CHECKS_H_

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <span>
#include <vector>

#include "common/rng.h"
#include "rl/nn/mlp.h"

namespace gymrpc::testing {

// The same network in double.
inline nn::BasicMlp<double> ToDouble(const nn::Mlp& net) {
  const std::vector<int>& sizes = net.layer_sizes();
  nn::MlpConfig config;
  config.input_size = sizes.front();
  config.hidden_sizes.assign(sizes.begin() + 1, sizes.end() - 1);
  config.output_size = sizes.back();
  config.hidden_activation = net.hidden_activation();
  config.output_activation = net.output_activation();
  absl::StatusOr<nn::BasicMlp<double>> copy = nn::BasicMlp<double>::Create(config, 0);
  if (!copy.ok()) {
    std::fprintf(stderr, "ToDouble: %s\n", copy.status().ToString().c_str());
    std::abort();
  }
  for (size_t i = 0; i < net.Parameters().size(); ++i) {
    copy->Parameters()[i] = static_cast<double>(net.Parameters()[i]);
  }
  return *std::move(copy);
}

// Every parameter of `net` drawn from U(-scale, scale), so that a test does not depend on the
// initialisation.
inline void Randomize(nn::Mlp& net, Rng& rng, double scale = 0.8) {
  for (float& p : net.Parameters()) p = static_cast<float>(rng.Uniform(-scale, scale));
}

// d loss / d parameter for every parameter of `net`, by central differences of step h.
inline std::vector<double> NumericGradient(nn::BasicMlp<double>& net,
                                           const std::function<double()>& loss, double h = 1e-6) {
  std::vector<double> gradient(net.Parameters().size());
  for (size_t i = 0; i < gradient.size(); ++i) {
    const double saved = net.Parameters()[i];
    net.Parameters()[i] = saved + h;
    const double plus = loss();
    net.Parameters()[i] = saved - h;
    const double minus = loss();
    net.Parameters()[i] = saved;
    gradient[i] = (plus - minus) / (2 * h);
  }
  return gradient;
}

// The largest |a[i] - b[i]|.
inline double MaxDifference(std::span<const double> a, std::span<const float> b) {
  double max = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    max = std::max(max, std::abs(a[i] - static_cast<double>(b[i])));
  }
  return max;
}

// Adam's first step (PyTorch's, from zero moments): p - lr * g / (|g| + eps).
inline std::vector<double> AdamFirstStep(std::span<const double> parameters,
                                         std::span<const float> gradients, double lr,
                                         double eps = 1e-8) {
  std::vector<double> after(parameters.size());
  for (size_t i = 0; i < after.size(); ++i) {
    const double g = gradients[i];
    after[i] = parameters[i] - lr * g / (std::abs(g) + eps);
  }
  return after;
}

// The parameters of a network as doubles.
inline std::vector<double> ParametersOf(const nn::Mlp& net) {
  return std::vector<double>(net.Parameters().begin(), net.Parameters().end());
}

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_UNIT_NETWORK_CHECKS_H_
