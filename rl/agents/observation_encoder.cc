#include "rl/agents/observation_encoder.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace gymrpc::agents {

ObservationScaling ReadObservationScaling(Hyperparameters& hyperparameters) {
  return hyperparameters.Choice("observation_scaling", "none", {"none", "bounds"}) == "bounds"
             ? ObservationScaling::kBounds
             : ObservationScaling::kNone;
}

std::string ObservationScalingName(ObservationScaling scaling) {
  return scaling == ObservationScaling::kBounds ? "bounds" : "none";
}

absl::StatusOr<ObservationEncoder> ObservationEncoder::Make(const Space& space,
                                                            ObservationScaling scaling) {
  ObservationEncoder encoder;
  encoder.scaling_ = scaling;
  switch (space.kind()) {
    case Space::Kind::kDiscrete:
      encoder.one_hot_ = true;
      encoder.start_ = space.start();
      encoder.size_ = static_cast<int>(space.n());
      return encoder;
    case Space::Kind::kBox:
      break;
    default:
      return absl::InvalidArgumentError(absl::StrCat("observation space ", space.ToString(),
                                                     ": expected a Box or a Discrete space"));
  }
  encoder.size_ = static_cast<int>(NumElements(space.shape()));
  encoder.offset_.assign(encoder.size_, 0.0);
  encoder.scale_.assign(encoder.size_, 1.0);
  if (scaling == ObservationScaling::kBounds) {
    for (int i = 0; i < encoder.size_; ++i) {
      const double low = space.low()[i];
      const double high = space.high()[i];
      if (!std::isfinite(low) || !std::isfinite(high)) continue;
      encoder.offset_[i] = 0.5 * (low + high);
      encoder.scale_[i] = high > low ? 2.0 / (high - low) : 0.0;
    }
  }
  return encoder;
}

void ObservationEncoder::Encode(const Tensor& observation, float* out) const {
  if (one_hot_) {
    std::fill(out, out + size_, 0.0f);
    const int64_t index = observation.AsInt64(0) - start_;
    if (index >= 0 && index < size_) out[index] = 1.0f;
    return;
  }
  for (int i = 0; i < size_; ++i) {
    out[i] = static_cast<float>((observation.AsDouble(i) - offset_[i]) * scale_[i]);
  }
}

}  // namespace gymrpc::agents
