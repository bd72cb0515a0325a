#include "envs/physics/cart_target.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gymrpc::envs {
namespace {

int64_t RoundToStep(double time, double control_period) {
  return static_cast<int64_t>(std::llround(time / control_period));
}

}  // namespace

Target TargetTrajectory::At(double time) const {
  switch (kind_) {
    case TargetKind::kSine: {
      const double omega = 2 * std::numbers::pi / period_;
      return {amplitude_ * std::sin(omega * time), amplitude_ * omega * std::cos(omega * time)};
    }
    case TargetKind::kSquare:
      return {std::fmod(time, period_) < period_ / 2 ? amplitude_ : -amplitude_, 0.0};
    case TargetKind::kFixed:
      return {0.0, 0.0};
  }
  return {};
}

DisturbanceSchedule::DisturbanceSchedule(const DisturbanceParams& params, double control_period)
    : params_(params),
      control_period_(control_period),
      duration_steps_(std::max<int64_t>(1, RoundToStep(params.duration, control_period))) {}

double DisturbanceSchedule::DrawGap(Rng& rng) const {
  return rng.Uniform(params_.interval * (1 - params_.jitter),
                     params_.interval * (1 + params_.jitter));
}

void DisturbanceSchedule::Reset(Rng& rng) {
  active_until_step_ = 0;
  active_force_ = 0.0;
  pushes_ = 0;
  if (params_.force == 0.0) return;
  next_start_time_ = DrawGap(rng);
  next_start_step_ = RoundToStep(next_start_time_, control_period_);
}

double DisturbanceSchedule::ForceAt(int64_t step, Rng& rng) {
  if (params_.force == 0.0) return 0.0;
  if (step >= next_start_step_) {
    double sign = 1.0;
    if (params_.sign == DisturbanceSign::kRandom) sign = rng.Uniform() < 0.5 ? 1.0 : -1.0;
    if (params_.sign == DisturbanceSign::kAlternate && pushes_ % 2 == 1) sign = -1.0;
    ++pushes_;
    active_force_ = sign * params_.force;
    active_until_step_ = step + duration_steps_;
    next_start_time_ += DrawGap(rng);
    next_start_step_ = std::max(RoundToStep(next_start_time_, control_period_), active_until_step_);
  }
  return step < active_until_step_ ? active_force_ : 0.0;
}

}  // namespace gymrpc::envs
