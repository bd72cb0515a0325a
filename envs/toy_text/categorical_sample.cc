#include "envs/toy_text/categorical_sample.h"

namespace gymrpc::envs {
namespace {

template <typename Probability>
size_t FirstAbove(size_t n, Probability probability, Rng& rng) {
  const double u = rng.Uniform();
  double cumulative = 0.0;
  for (size_t i = 0; i < n; ++i) {
    cumulative += probability(i);
    if (cumulative > u) return i;
  }
  return 0;
}

}  // namespace

size_t CategoricalSample(const std::vector<double>& probs, Rng& rng) {
  return FirstAbove(
      probs.size(), [&](size_t i) { return probs[i]; }, rng);
}

size_t CategoricalSample(const std::vector<Transition>& outcomes, Rng& rng) {
  return FirstAbove(
      outcomes.size(), [&](size_t i) { return outcomes[i].probability; }, rng);
}

}  // namespace gymrpc::envs
