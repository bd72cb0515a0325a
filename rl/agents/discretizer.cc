#include "rl/agents/discretizer.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/status_macros.h"

namespace gymrpc::agents {
namespace {

// The most states or actions a Discretizer indexes; QTable::kMaxEntries is far lower.
constexpr int64_t kMaxIndex = int64_t{1} << 62;

// `list` resolved to one value per dimension: a single value repeats.
template <typename T>
absl::StatusOr<std::vector<T>> PerDimension(const std::vector<T>& list, size_t dimensions,
                                            const char* name, const Space& space) {
  if (list.size() == dimensions) return list;
  if (list.size() == 1) return std::vector<T>(dimensions, list[0]);
  return absl::InvalidArgumentError(absl::StrCat(
      name, " has ", list.size(), " values, but ", space.ToString(), " has ", dimensions,
      " dimensions: give one value for every dimension or one per dimension"));
}

absl::Status AddDigits(const std::vector<int64_t>& sizes, const char* what,
                       std::vector<int64_t>& radix_sizes, int64_t& total) {
  for (int64_t size : sizes) {
    if (size < 1 || total > kMaxIndex / size) {
      return absl::InvalidArgumentError(
          absl::StrCat("too many ", what, ": the product of the sizes ",
                       absl::StrJoin(sizes, " x "), " is above 2^62"));
    }
    radix_sizes.push_back(size);
    total *= size;
  }
  return absl::OkStatus();
}

std::string JoinDoubles(const std::vector<double>& values) {
  return absl::StrJoin(values, ",", [](std::string* out, double value) {
    absl::StrAppend(out, absl::StrFormat("%.17g", value));
  });
}

}  // namespace

DiscretizerConfig ReadDiscretizerConfig(Hyperparameters& hyperparameters,
                                        const Space& observation_space, const Space& action_space) {
  DiscretizerConfig config;
  if (observation_space.kind() == Space::Kind::kBox) {
    config.observation_bins =
        hyperparameters.IntList("observation_bins", config.observation_bins, /*min=*/1);
    config.observation_low = hyperparameters.DoubleList("observation_low", {});
    config.observation_high = hyperparameters.DoubleList("observation_high", {});
  }
  if (action_space.kind() == Space::Kind::kBox) {
    config.action_levels = hyperparameters.IntList("action_levels", config.action_levels,
                                                   /*min=*/2);
  }
  return config;
}

absl::StatusOr<Discretizer> Discretizer::Make(const Space& observation_space,
                                              const Space& action_space,
                                              const DiscretizerConfig& config) {
  Discretizer d;
  d.observation_kind_ = observation_space.kind();
  switch (observation_space.kind()) {
    case Space::Kind::kDiscrete:
      d.observation_starts_ = {observation_space.start()};
      RETURN_IF_ERROR(AddDigits({observation_space.n()}, "observation states",
                                d.observations_.sizes, d.observations_.total));
      break;
    case Space::Kind::kMultiDiscrete:
      d.observation_starts_ = observation_space.starts();
      RETURN_IF_ERROR(AddDigits(observation_space.nvec(), "observation states",
                                d.observations_.sizes, d.observations_.total));
      break;
    case Space::Kind::kBox: {
      const size_t dims = observation_space.low().size();
      DiscretizerConfig& s = d.settings_;
      ASSIGN_OR_RETURN(s.observation_bins, PerDimension(config.observation_bins, dims,
                                                        "observation_bins", observation_space));
      ASSIGN_OR_RETURN(s.observation_low,
                       PerDimension(config.observation_low.empty() ? observation_space.low()
                                                                   : config.observation_low,
                                    dims, "observation_low", observation_space));
      ASSIGN_OR_RETURN(s.observation_high,
                       PerDimension(config.observation_high.empty() ? observation_space.high()
                                                                    : config.observation_high,
                                    dims, "observation_high", observation_space));
      for (size_t i = 0; i < dims; ++i) {
        const double low = s.observation_low[i];
        const double high = s.observation_high[i];
        if (!std::isfinite(low) || !std::isfinite(high)) {
          return absl::InvalidArgumentError(absl::StrCat(
              "observation dimension ", i, " of ", observation_space.ToString(),
              " is binned over [", low, ", ", high,
              "], which is not finite: give finite ranges for unbounded dimensions with "
              "observation_low and observation_high"));
        }
        if (!(low < high)) {
          return absl::InvalidArgumentError(absl::StrCat("observation dimension ", i,
                                                         ": observation_low ", low,
                                                         " must be below observation_high ", high));
        }
        if (s.observation_bins[i] < 1) {
          return absl::InvalidArgumentError(absl::StrCat("observation_bins ", s.observation_bins[i],
                                                         " for dimension ", i,
                                                         ": expected at least 1"));
        }
      }
      RETURN_IF_ERROR(AddDigits(s.observation_bins, "observation states", d.observations_.sizes,
                                d.observations_.total));
      break;
    }
  }

  d.action_kind_ = action_space.kind();
  d.action_shape_ = action_space.shape();
  d.action_dtype_ = action_space.dtype();
  switch (action_space.kind()) {
    case Space::Kind::kDiscrete:
      d.action_starts_ = {action_space.start()};
      RETURN_IF_ERROR(AddDigits({action_space.n()}, "actions", d.actions_.sizes, d.actions_.total));
      break;
    case Space::Kind::kMultiDiscrete:
      d.action_starts_ = action_space.starts();
      RETURN_IF_ERROR(
          AddDigits(action_space.nvec(), "actions", d.actions_.sizes, d.actions_.total));
      break;
    case Space::Kind::kBox: {
      const size_t dims = action_space.low().size();
      ASSIGN_OR_RETURN(d.settings_.action_levels,
                       PerDimension(config.action_levels, dims, "action_levels", action_space));
      for (size_t i = 0; i < dims; ++i) {
        if (!std::isfinite(action_space.low()[i]) || !std::isfinite(action_space.high()[i])) {
          return absl::InvalidArgumentError(
              absl::StrCat("action dimension ", i, " of ", action_space.ToString(),
                           " is unbounded: levels need a finite action range"));
        }
        if (d.settings_.action_levels[i] < 2) {
          return absl::InvalidArgumentError(
              absl::StrCat("action_levels ", d.settings_.action_levels[i], " for dimension ", i,
                           ": expected at least 2"));
        }
      }
      d.action_low_ = action_space.low();
      d.action_high_ = action_space.high();
      RETURN_IF_ERROR(
          AddDigits(d.settings_.action_levels, "actions", d.actions_.sizes, d.actions_.total));
      break;
    }
  }
  return d;
}

int64_t Discretizer::Bin(int64_t dimension, double x) const {
  const auto i = static_cast<size_t>(dimension);
  const double low = settings_.observation_low[i];
  const double high = settings_.observation_high[i];
  const int64_t bins = settings_.observation_bins[i];
  if (!(x > low)) return 0;  // Also NaN.
  if (x >= high) return bins - 1;
  const auto bin = static_cast<int64_t>((x - low) / (high - low) * static_cast<double>(bins));
  return std::min(bin, bins - 1);
}

int64_t Discretizer::State(const Tensor& observation) const {
  const std::vector<int64_t>& sizes = observations_.sizes;
  const int64_t available = observation.size();
  int64_t state = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const auto element = static_cast<int64_t>(i);
    int64_t digit = 0;
    if (element < available) {
      digit = observation_kind_ == Space::Kind::kBox
                  ? Bin(element, observation.AsDouble(element))
                  : std::clamp(observation.AsInt64(element) - observation_starts_[i], int64_t{0},
                               sizes[i] - 1);
    }
    state = state * sizes[i] + digit;
  }
  return state;
}

Tensor Discretizer::Action(int64_t index) const {
  const std::vector<int64_t>& sizes = actions_.sizes;
  std::vector<int64_t> digits(sizes.size());
  index = std::clamp(index, int64_t{0}, actions_.total - 1);
  for (size_t i = sizes.size(); i-- > 0;) {
    digits[i] = index % sizes[i];
    index /= sizes[i];
  }
  switch (action_kind_) {
    case Space::Kind::kDiscrete:
      return Tensor::Scalar(digits[0] + action_starts_[0]);
    case Space::Kind::kMultiDiscrete:
      for (size_t i = 0; i < digits.size(); ++i) digits[i] += action_starts_[i];
      return Tensor(DType::kInt64, action_shape_, std::move(digits));
    case Space::Kind::kBox:
      break;
  }
  std::vector<double> values(digits.size());
  for (size_t i = 0; i < digits.size(); ++i) {
    // std::lerp is exact at both ends, so the first and last levels are the bounds themselves.
    const double fraction =
        static_cast<double>(digits[i]) / static_cast<double>(settings_.action_levels[i] - 1);
    values[i] = std::lerp(action_low_[i], action_high_[i], fraction);
  }
  if (action_dtype_ == DType::kFloat32) {
    // The bounds are float32 values already, so rounding keeps every level inside them.
    return Tensor(DType::kFloat32, action_shape_, std::vector<float>(values.begin(), values.end()));
  }
  return Tensor(DType::kFloat64, action_shape_, std::move(values));
}

int64_t Discretizer::ActionIndex(const Tensor& action) const {
  const std::vector<int64_t>& sizes = actions_.sizes;
  const int64_t available = action.size();
  int64_t index = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    const auto element = static_cast<int64_t>(i);
    int64_t digit = 0;
    if (element < available) {
      if (action_kind_ == Space::Kind::kBox) {
        const double fraction =
            (action.AsDouble(element) - action_low_[i]) / (action_high_[i] - action_low_[i]);
        const double level = std::round(fraction * static_cast<double>(sizes[i] - 1));
        digit = level > 0.0 ? std::min(static_cast<int64_t>(level), sizes[i] - 1) : 0;
      } else {
        digit = std::clamp(action.AsInt64(element) - action_starts_[i], int64_t{0}, sizes[i] - 1);
      }
    }
    index = index * sizes[i] + digit;
  }
  return index;
}

std::map<std::string, std::string> Discretizer::Metadata() const {
  std::map<std::string, std::string> metadata;
  if (observation_kind_ == Space::Kind::kBox) {
    metadata["observation_bins"] = absl::StrJoin(settings_.observation_bins, ",");
    metadata["observation_low"] = JoinDoubles(settings_.observation_low);
    metadata["observation_high"] = JoinDoubles(settings_.observation_high);
  }
  if (action_kind_ == Space::Kind::kBox) {
    metadata["action_levels"] = absl::StrJoin(settings_.action_levels, ",");
  }
  return metadata;
}

absl::StatusOr<DiscretizerConfig> Discretizer::ConfigFromMetadata(
    const std::map<std::string, std::string>& metadata) {
  DiscretizerConfig config;
  auto parse = [&metadata](const char* key, auto& list) -> absl::Status {
    auto it = metadata.find(key);
    if (it == metadata.end()) return absl::OkStatus();
    list.clear();
    for (absl::string_view part : absl::StrSplit(it->second, ',')) {
      typename std::decay_t<decltype(list)>::value_type value{};
      bool ok = false;
      if constexpr (std::is_same_v<decltype(value), double>) {
        ok = absl::SimpleAtod(part, &value);
      } else {
        ok = absl::SimpleAtoi(part, &value);
      }
      if (!ok) {
        return absl::InvalidArgumentError(
            absl::StrCat("malformed ", key, " '", it->second, "' in a saved table"));
      }
      list.push_back(value);
    }
    return absl::OkStatus();
  };
  RETURN_IF_ERROR(parse("observation_bins", config.observation_bins));
  RETURN_IF_ERROR(parse("observation_low", config.observation_low));
  RETURN_IF_ERROR(parse("observation_high", config.observation_high));
  RETURN_IF_ERROR(parse("action_levels", config.action_levels));
  return config;
}

}  // namespace gymrpc::agents
