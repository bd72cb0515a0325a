// PidController: the discrete PID that the physics environments use as their built-in baseline
// controller (the case studies they reproduce judge their agents against PID control).
#ifndef GYMRPC_ENVS_PHYSICS_PID_CONTROLLER_H_
#define GYMRPC_ENVS_PHYSICS_PID_CONTROLLER_H_

#include <limits>

namespace gymrpc::envs {

class PidController {
 public:
  struct Gains {
    double kp = 0.0;
    double ki = 0.0;
    double kd = 0.0;
  };

  // `dt` is the control period. The output is clamped to [-output_limit, output_limit]; the
  // integral stops growing while the output is saturated (anti-windup).
  PidController(Gains gains, double dt,
                double output_limit = std::numeric_limits<double>::infinity())
      : gains_(gains), dt_(dt), output_limit_(output_limit) {}

  // One control step on `error` (setpoint - measurement), with the error's rate of change
  // measured directly (e.g. -velocity), which avoids the derivative kick of differencing a
  // setpoint that jumps.
  double Update(double error, double error_rate);
  // The same, with the rate from differencing successive errors (0 on the first call).
  double Update(double error);

  // Forgets the previous error and starts the integral where it outputs `output` on a zero
  // error (call at episode start; a drive that knows the torque holding its load pre-torques
  // with it). With ki = 0 the integral starts at 0.
  void Reset(double output = 0.0);

  const Gains& gains() const { return gains_; }

 private:
  Gains gains_;
  double dt_;
  double output_limit_;
  double integral_ = 0.0;
  double previous_error_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PID_CONTROLLER_H_
