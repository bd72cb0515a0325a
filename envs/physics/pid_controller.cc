#include "envs/physics/pid_controller.h"

#include <algorithm>

namespace gymrpc::envs {

double PidController::Update(double error, double error_rate) {
  previous_error_ = error;
  has_previous_ = true;
  const double unclamped =
      gains_.kp * error + gains_.ki * (integral_ + error * dt_) + gains_.kd * error_rate;
  const double output = std::clamp(unclamped, -output_limit_, output_limit_);
  // Integrate only while the output is not pushed further into saturation.
  if (output == unclamped || (unclamped > output) != (error > 0)) integral_ += error * dt_;
  return output;
}

double PidController::Update(double error) {
  const double rate = has_previous_ ? (error - previous_error_) / dt_ : 0.0;
  return Update(error, rate);
}

void PidController::Reset(double output) {
  integral_ = gains_.ki > 0 ? output / gains_.ki : 0.0;
  previous_error_ = 0.0;
  has_previous_ = false;
}

}  // namespace gymrpc::envs
