// The exogenous signals of PendulumCart-v0: the moving target the cart must follow and the
// schedule of disturbance pushes on the tip mass ("20 N every few seconds", as in the case study
// that pendulum_cart.h reproduces).
#ifndef GYMRPC_ENVS_PHYSICS_CART_TARGET_H_
#define GYMRPC_ENVS_PHYSICS_CART_TARGET_H_

#include <cstdint>

#include "common/rng.h"

namespace gymrpc::envs {

enum class TargetKind { kSine, kSquare, kFixed };

struct Target {
  double position = 0.0;  // m, along the rail
  double velocity = 0.0;  // m/s
};

// Where the target is at time t >= 0 (s):
//   sine:   A sin(2 pi t / T), velocity A (2 pi / T) cos(2 pi t / T);
//   square: +A for the first half of each period, -A for the second, velocity 0 (the jumps are
//           steps; their derivative is not reported);
//   fixed:  0, the rail's centre (A and T unused).
class TargetTrajectory {
 public:
  TargetTrajectory(TargetKind kind, double amplitude, double period)
      : kind_(kind), amplitude_(amplitude), period_(period) {}

  Target At(double time) const;

 private:
  TargetKind kind_;
  double amplitude_;
  double period_;
};

enum class DisturbanceSign { kRandom, kPositive, kAlternate };

struct DisturbanceParams {
  double force = 20.0;    // N, magnitude; 0 disables the disturbance
  double duration = 0.1;  // s, how long each push lasts
  double interval = 3.0;  // s, mean time from one push's start to the next
  double jitter = 0.5;    // each gap is uniform on interval * [1 - jitter, 1 + jitter]
  DisturbanceSign sign = DisturbanceSign::kRandom;
};

// The pushes of one episode, on the grid of control steps: step k covers the time
// [k dt, (k + 1) dt). Gaps between the starts of successive pushes are drawn from the
// environment's generator, the first from t = 0; a start time is rounded to the nearest step
// and a push lasts round(duration / dt) steps (at least one). Pushes never overlap: a start that
// would fall inside the previous push waits for its end.
//
// Draws, in order: on Reset, the first gap; at the start of each push, its sign (kRandom only:
// + when Uniform() < 0.5) and then the next gap. kAlternate starts with +. With force 0 nothing
// is drawn.
class DisturbanceSchedule {
 public:
  DisturbanceSchedule(const DisturbanceParams& params, double control_period);

  void Reset(Rng& rng);
  // The horizontal force (N, + towards +x) on the tip during control step `step`. Call once per
  // step, with step 0, 1, 2, ... after Reset.
  double ForceAt(int64_t step, Rng& rng);

  const DisturbanceParams& params() const { return params_; }
  // Steps per push.
  int64_t duration_steps() const { return duration_steps_; }

 private:
  double DrawGap(Rng& rng) const;

  DisturbanceParams params_;
  double control_period_;
  int64_t duration_steps_;
  double next_start_time_ = 0.0;
  int64_t next_start_step_ = 0;
  int64_t active_until_step_ = 0;  // Exclusive end of the current push.
  double active_force_ = 0.0;
  int64_t pushes_ = 0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_CART_TARGET_H_
