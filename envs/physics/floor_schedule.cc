#include "envs/physics/floor_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace gymrpc::envs {
namespace {

// Times within this of a schedule event count as at it, so that k * 0.1 lands on 21.5 s.
constexpr double kTimeEpsilon = 1e-9;

}  // namespace

FloorSchedule::FloorSchedule(std::vector<double> floors, double floor_height, double dwell_time,
                             double speed, double acceleration, SetpointProfile profile)
    : floors_(std::move(floors)),
      floor_height_(floor_height),
      dwell_time_(dwell_time),
      speed_(speed),
      acceleration_(acceleration),
      profile_(profile) {
  arrival_.push_back(0.0);
  for (size_t i = 1; i < floors_.size(); ++i) {
    const double distance = std::abs(Height(static_cast<int>(i)) - Height(static_cast<int>(i) - 1));
    arrival_.push_back(arrival_.back() + dwell_time_ + MoveDuration(distance));
  }
}

double FloorSchedule::DepartureTime(int i) const {
  if (i + 1 == static_cast<int>(floors_.size())) return std::numeric_limits<double>::infinity();
  return arrival_[i] + dwell_time_;
}

double FloorSchedule::MoveDuration(double distance) const {
  if (distance >= speed_ * speed_ / acceleration_) {
    return distance / speed_ + speed_ / acceleration_;  // Two ramps of v/a and the cruise.
  }
  return 2.0 * std::sqrt(distance / acceleration_);
}

void FloorSchedule::Profile(double distance, double t, double* s, double* v) const {
  const double duration = MoveDuration(distance);
  // The ramp time: v/a on a trapezoid, half the move on a triangle.
  const double ramp = std::min(speed_ / acceleration_, duration / 2);
  const double peak = acceleration_ * ramp;
  if (t <= ramp) {
    *s = 0.5 * acceleration_ * t * t;
    *v = acceleration_ * t;
  } else if (t < duration - ramp) {
    *s = 0.5 * acceleration_ * ramp * ramp + peak * (t - ramp);
    *v = peak;
  } else if (t < duration) {
    const double left = duration - t;
    *s = distance - 0.5 * acceleration_ * left * left;
    *v = acceleration_ * left;
  } else {
    *s = distance;
    *v = 0.0;
  }
}

SetpointSample FloorSchedule::At(double t) const {
  // The last stop whose arrival is not after t.
  int i = 0;
  while (i + 1 < static_cast<int>(floors_.size()) && arrival_[i + 1] <= t + kTimeEpsilon) ++i;
  const double departure = DepartureTime(i);
  if (t < departure - kTimeEpsilon) return {Height(i), 0.0, i};
  // Moving from floors[i] to floors[i + 1].
  const double from = Height(i);
  const double to = Height(i + 1);
  if (profile_ == SetpointProfile::kStep) return {to, 0.0, i + 1};
  double s = 0.0;
  double v = 0.0;
  Profile(std::abs(to - from), t - departure, &s, &v);
  const double direction = to >= from ? 1.0 : -1.0;
  return {from + direction * s, direction * v, i + 1};
}

PassengerSchedule::PassengerSchedule(int num_floors, int capacity, std::optional<int> initial,
                                     Rng& rng) {
  int aboard = initial.has_value() ? *initial : static_cast<int>(rng.Integers(0, capacity + 1));
  counts_.push_back(aboard);
  for (int stop = 1; stop < num_floors; ++stop) {
    aboard -= static_cast<int>(rng.Integers(0, aboard + 1));
    aboard += static_cast<int>(rng.Integers(0, capacity - aboard + 1));
    counts_.push_back(aboard);
  }
}

double PassengerSchedule::AboardAt(const FloorSchedule& schedule, double t,
                                   double boarding_duration) const {
  const int stop = LastBoardingStop(schedule, t);
  const double elapsed = t - schedule.BoardingTime(stop);
  if (stop == 0 || boarding_duration <= 0 || elapsed + kTimeEpsilon >= boarding_duration) {
    return counts_[stop];
  }
  const double fraction = std::max(0.0, elapsed) / boarding_duration;
  return counts_[stop - 1] + (counts_[stop] - counts_[stop - 1]) * fraction;
}

int PassengerSchedule::PassengersAt(const FloorSchedule& schedule, double t) const {
  return counts_[LastBoardingStop(schedule, t)];
}

int PassengerSchedule::LastBoardingStop(const FloorSchedule& schedule, double t) const {
  int stop = 0;
  while (stop + 1 < static_cast<int>(counts_.size()) &&
         schedule.BoardingTime(stop + 1) <= t + kTimeEpsilon) {
    ++stop;
  }
  return stop;
}

}  // namespace gymrpc::envs
