// Discretizer: the bridge between an environment's spaces and a table. It turns an observation
// into one state index in [0, num_states) and a table's action index in [0, num_actions) into
// an action of the action space (and back), so tabular agents run on any environment:
//
//   Discrete(n, start)      passes through: state / action = value - start.
//   MultiDiscrete(nvec)     passes through as one mixed-radix index, first element most
//                           significant.
//   Box observation         each dimension is cut into `bins` equal bins over [low, high];
//                           values outside the range (and NaN) are clamped into the edge bins
//                           (below low or NaN -> bin 0, at or above high -> the last bin); the
//                           state is the mixed-radix index of the bins, first dimension most
//                           significant.
//   Box action              each dimension takes `levels` values evenly spaced over
//                           [low, high], both ends included (level k of L is
//                           low + (high - low) * k / (L - 1)); the action index is the
//                           mixed-radix index of the levels. An action given back (to learn
//                           from it) maps to the nearest level.
//
// The ranges of Box observations: by default the space's bounds. Physics observation spaces
// often have infinite bounds (velocities), and wide finite ones waste bins, so the ranges can
// be given per dimension; a dimension whose range ends up infinite is an error: the user must
// give finite observation_low / observation_high for every unbounded dimension.
//
// Hyperparameters (read by ReadDiscretizerConfig, only for Box spaces):
//   --observation_bins   comma list, default 10: bins per Box observation dimension; one
//                        number for every dimension or one per dimension.
//   --action_levels      comma list, default 5: levels per Box action dimension (>= 2); one
//                        number for every dimension or one per dimension.
//   --observation_low / --observation_high   comma lists of numbers, default empty (the
//                        space's bounds): the binned range of each Box observation dimension;
//                        one number for every dimension or one per dimension.
#ifndef GYMRPC_RL_AGENTS_DISCRETIZER_H_
#define GYMRPC_RL_AGENTS_DISCRETIZER_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {

// Lists hold one value for every dimension or one per dimension. Used only for Box spaces.
struct DiscretizerConfig {
  std::vector<int64_t> observation_bins = {10};
  // Empty: the space's bounds.
  std::vector<double> observation_low;
  std::vector<double> observation_high;
  std::vector<int64_t> action_levels = {5};
};

// Reads --observation_bins when the observation space is a Box and --action_levels when the
// action space is a Box (see the top of this file).
DiscretizerConfig ReadDiscretizerConfig(Hyperparameters& hyperparameters,
                                        const Space& observation_space, const Space& action_space);

class Discretizer {
 public:
  // InvalidArgument, naming the setting and the space, for a list of the wrong length, bins
  // < 1, levels < 2, a range with low >= high or an infinite end, a Box action space with an
  // infinite bound, or more than 2^62 states or actions.
  static absl::StatusOr<Discretizer> Make(const Space& observation_space, const Space& action_space,
                                          const DiscretizerConfig& config);

  int64_t num_states() const { return observations_.total; }
  int64_t num_actions() const { return actions_.total; }

  // The state of an observation of the observation space (values outside it are clamped in).
  int64_t State(const Tensor& observation) const;
  // Box observations: the bin of value x in dimension `dimension`.
  int64_t Bin(int64_t dimension, double x) const;

  // The action of action index `index` in [0, num_actions), in the action space's dtype and
  // shape.
  Tensor Action(int64_t index) const;
  // The action index of an action of the action space (Box: the nearest levels).
  int64_t ActionIndex(const Tensor& action) const;

  // The settings in use, resolved to one value per dimension (lists are empty for spaces that
  // are not Box).
  const DiscretizerConfig& settings() const { return settings_; }

  // The settings as "key value" lines for a saved table, and back. FromMetadata fails on a
  // malformed value.
  std::map<std::string, std::string> Metadata() const;
  static absl::StatusOr<DiscretizerConfig> ConfigFromMetadata(
      const std::map<std::string, std::string>& metadata);

 private:
  // A vector of digits, digit i in [0, sizes[i]), as one mixed-radix index.
  struct Radix {
    std::vector<int64_t> sizes;
    int64_t total = 1;
  };

  Discretizer() = default;

  Space::Kind observation_kind_ = Space::Kind::kDiscrete;
  // Discrete / MultiDiscrete: the start of each element.
  std::vector<int64_t> observation_starts_;
  Radix observations_;

  Space::Kind action_kind_ = Space::Kind::kDiscrete;
  std::vector<int64_t> action_starts_;
  std::vector<int64_t> action_shape_;
  DType action_dtype_ = DType::kInt64;
  std::vector<double> action_low_;
  std::vector<double> action_high_;
  Radix actions_;

  DiscretizerConfig settings_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_DISCRETIZER_H_
