#include "rl/agents/action_scaling.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace gymrpc::agents {

absl::StatusOr<BoxActionScaling> BoxActionScaling::Make(const Space& action_space,
                                                        const std::string& agent) {
  if (action_space.kind() != Space::Kind::kBox) {
    return absl::InvalidArgumentError(
        absl::StrCat(agent, " needs a Box action space, not ", action_space.ToString()));
  }
  for (size_t i = 0; i < action_space.low().size(); ++i) {
    if (!std::isfinite(action_space.low()[i]) || !std::isfinite(action_space.high()[i])) {
      return absl::InvalidArgumentError(absl::StrCat(
          agent, " needs finite action bounds, not those of ", action_space.ToString()));
    }
  }
  return BoxActionScaling(action_space);
}

BoxActionScaling::BoxActionScaling(const Space& action_space)
    : low_(action_space.low().begin(), action_space.low().end()),
      high_(action_space.high().begin(), action_space.high().end()),
      shape_(action_space.shape()),
      dtype_(action_space.dtype()) {}

void BoxActionScaling::ToEnv(const float* u, double* action) const {
  for (int i = 0; i < size(); ++i) {
    const double low = low_[i];
    const double high = high_[i];
    action[i] = std::clamp(low + (static_cast<double>(u[i]) + 1.0) * 0.5 * (high - low), low, high);
  }
}

void BoxActionScaling::FromEnv(const Tensor& action, float* u) const {
  for (int i = 0; i < size(); ++i) {
    const double low = low_[i];
    const double range = high_[i] - low;
    u[i] = range > 0.0 ? static_cast<float>(2.0 * (action.AsDouble(i) - low) / range - 1.0) : 0.0f;
  }
}

Tensor BoxActionScaling::ToTensor(const float* u) const {
  std::vector<double> action(low_.size());
  ToEnv(u, action.data());
  if (dtype_ == DType::kFloat64) return Tensor(DType::kFloat64, shape_, std::move(action));
  return Tensor(DType::kFloat32, shape_, std::vector<float>(action.begin(), action.end()));
}

}  // namespace gymrpc::agents
