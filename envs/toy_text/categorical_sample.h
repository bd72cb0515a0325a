// Gymnasium's toy_text categorical_sample, shared by the discrete worlds so that a seed picks the
// same outcomes as in Gymnasium.
#ifndef GYMRPC_ENVS_TOY_TEXT_CATEGORICAL_SAMPLE_H_
#define GYMRPC_ENVS_TOY_TEXT_CATEGORICAL_SAMPLE_H_

#include <cstddef>
#include <vector>

#include "common/gym_types.h"
#include "common/rng.h"

namespace gymrpc::envs {

// argmax(cumsum(probs) > u) for one draw u = rng.Uniform(): the first index whose running sum
// exceeds u, or 0 when rounding leaves the total at or below u (numpy's argmax of all-false).
size_t CategoricalSample(const std::vector<double>& probs, Rng& rng);

// The same over the outcomes' probabilities, in their order.
size_t CategoricalSample(const std::vector<Transition>& outcomes, Rng& rng);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TOY_TEXT_CATEGORICAL_SAMPLE_H_
