// FloorSchedule and PassengerSchedule: what Elevator-v0 asks of the car over an episode, as a
// function of time only (never of the car's motion), so every policy is scored on the same
// setpoints and the same loads for a given seed.
//
// The schedule visits floors[0], floors[1], ... in turn. It dwells dwell_time at floors[0] (from
// t = 0), then moves to floors[1], dwells there, and so on; after the last move it holds the last
// floor for the rest of the episode. A move of D metres lasts the time of a trapezoidal speed
// profile: constant acceleration `acceleration` up to `speed`, cruise, constant deceleration
// (a triangle, peaking below `speed`, when D < speed^2 / acceleration). With the "trapezoid"
// profile the setpoint follows that profile; with "step" it jumps to the next floor at the start
// of the move and holds it, so both profiles share one timeline.
//
// Passengers: the car starts with n0 aboard. At each later stop i (floors[1], floors[2], ...)
// halfway through its dwell (the doors are open): leaving ~ uniform on {0..n}, then boarding ~
// uniform on {0..capacity - n + leaving}; the load is passengers * passenger_mass. They cross
// the doors one after another, not all in one instant: over a boarding duration the count aboard
// moves linearly from the old to the new (a load step of several passengers in one instant would
// jolt the car harder than any controller could answer, at up to 2.9 m/s^2). The counts may also
// be fixed, the same every episode.
#ifndef GYMRPC_ENVS_PHYSICS_FLOOR_SCHEDULE_H_
#define GYMRPC_ENVS_PHYSICS_FLOOR_SCHEDULE_H_

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "common/rng.h"

namespace gymrpc::envs {

enum class SetpointProfile { kTrapezoid, kStep };

struct SetpointSample {
  double position = 0.0;  // m, the setpoint height.
  double velocity = 0.0;  // m/s, its rate (0 for the step profile).
  int floor_index = 0;    // Index in floors of the floor dwelt at or moved to.
};

class FloorSchedule {
 public:
  // floors non-empty; floor_height, speed, acceleration > 0; dwell_time >= 0.
  FloorSchedule(std::vector<double> floors, double floor_height, double dwell_time, double speed,
                double acceleration, SetpointProfile profile);

  SetpointSample At(double t) const;

  const std::vector<double>& floors() const { return floors_; }
  double floor_height() const { return floor_height_; }
  double Height(int floor_index) const { return floors_[floor_index] * floor_height_; }
  // When the setpoint reaches floors[i] (0 for i = 0) and when it leaves it (infinite for the
  // last floor).
  double ArrivalTime(int i) const { return arrival_[i]; }
  double DepartureTime(int i) const;
  // Halfway through the dwell at floors[i], i >= 1: when the load changes.
  double BoardingTime(int i) const { return arrival_[i] + dwell_time_ / 2; }
  // The arrival at the last floor: the schedule's length.
  double Duration() const { return arrival_.back(); }

 private:
  // Distance covered t seconds into a move of `distance` metres, and its rate.
  void Profile(double distance, double t, double* s, double* v) const;
  double MoveDuration(double distance) const;

  std::vector<double> floors_;
  double floor_height_;
  double dwell_time_;
  double speed_;
  double acceleration_;
  SetpointProfile profile_;
  std::vector<double> arrival_;
};

// The passengers aboard from the start and after each stop, drawn up front at reset.
class PassengerSchedule {
 public:
  // Draws the counts: `initial` if given (0 <= initial <= capacity), else uniform on
  // {0..capacity}, then leaving and boarding at each of the num_floors - 1 later stops.
  PassengerSchedule(int num_floors, int capacity, std::optional<int> initial, Rng& rng);
  // Fixed counts, one per floor of the schedule: counts[0] aboard at the start, counts[i] after
  // the stop at floors[i]. Draws nothing.
  explicit PassengerSchedule(std::vector<int> counts) : counts_(std::move(counts)) {}

  // Passengers aboard at time t under `schedule` (a change applies from its boarding time on).
  int PassengersAt(const FloorSchedule& schedule, double t) const;
  // The passengers aboard at time t, counting those crossing the doors: from a stop's boarding
  // time on, the count moves linearly to the stop's over `boarding_duration` seconds (0: at
  // once). A duration up to half the dwell ends every crossing before the car leaves.
  double AboardAt(const FloorSchedule& schedule, double t, double boarding_duration) const;
  // counts()[0] at the start, counts()[i] after the stop at floors[i].
  const std::vector<int>& counts() const { return counts_; }

 private:
  // The last stop whose boarding time is at or before t (0 before the first).
  int LastBoardingStop(const FloorSchedule& schedule, double t) const;

  std::vector<int> counts_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_FLOOR_SCHEDULE_H_
