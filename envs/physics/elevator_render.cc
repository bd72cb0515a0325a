#include "envs/physics/elevator_render.h"

#include <algorithm>
#include <cmath>

namespace gymrpc::envs {
namespace {

// Layout in metres: the shaft spans x in [-1.5, 1.5]; the car hangs from x = -0.6 and the
// counterweight from x = 0.9, so a sheave of radius 0.75 centred at x = 0.15 drops both ropes
// vertically.
constexpr double kShaftHalfWidth = 1.5;
constexpr double kCarLeft = -1.4, kCarRight = 0.2, kCarHeight = 2.2, kCarRope = -0.6;
constexpr double kWeightLeft = 0.65, kWeightRight = 1.15, kWeightHeight = 1.5, kWeightRope = 0.9;
constexpr double kSheaveX = 0.15, kSheaveRadius = 0.75;
constexpr double kMotorLeft = 1.3, kMotorRight = 2.1, kMotorHalfHeight = 0.4;
constexpr double kTickSpacing = 0.2, kTickLength = 0.3;
constexpr int kMaxTicks = 10;

constexpr Color kBackground{255, 255, 255};
constexpr Color kShaft{225, 225, 225};
constexpr Color kWall{90, 90, 90};
constexpr Color kFloorLine{150, 150, 150};
constexpr Color kLoadBand{25, 55, 130};
constexpr Color kWeight{70, 70, 70};
constexpr Color kRope{0, 0, 0};
constexpr Color kSheave{130, 130, 130};
constexpr Color kMotor{100, 100, 110};
constexpr Color kTorque{0, 160, 0};

}  // namespace

Tensor RenderElevator(const ElevatorScene& scene) {
  const double pit = scene.lower_buffer - 0.5;
  const double shaft_top = scene.upper_buffer + kCarHeight + 0.5;
  const double sheave_z = shaft_top + kSheaveRadius + 0.3;
  Canvas canvas(kElevatorFrameWidth, kElevatorFrameHeight, kBackground);
  const Viewport view(-3.0, pit - 0.5, 3.0, sheave_z + kSheaveRadius + 0.5, kElevatorFrameWidth,
                      kElevatorFrameHeight);
  auto at = [&](double x, double z) { return view.ToPixels(x, z); };

  canvas.FillRect(at(-kShaftHalfWidth, pit), at(kShaftHalfWidth, shaft_top), kShaft);
  canvas.DrawLine(at(-kShaftHalfWidth, pit), at(-kShaftHalfWidth, shaft_top), 2, kWall);
  canvas.DrawLine(at(kShaftHalfWidth, pit), at(kShaftHalfWidth, shaft_top), 2, kWall);
  canvas.DrawLine(at(-kShaftHalfWidth, pit), at(kShaftHalfWidth, pit), 2, kWall);

  // A line per floor from the lowest to the highest, ticks counting floors above the lowest.
  const auto [lowest, highest] =
      std::minmax_element(scene.floor_heights.begin(), scene.floor_heights.end());
  const int levels = static_cast<int>(std::lround((*highest - *lowest) / scene.floor_height));
  auto floor_line = [&](double z, int ticks) {
    canvas.DrawLine(at(-kShaftHalfWidth, z), at(kShaftHalfWidth, z), 1, kFloorLine);
    for (int j = 0; j < std::min(ticks, kMaxTicks); ++j) {
      const double x = kShaftHalfWidth + 0.2 + j * kTickSpacing;
      canvas.DrawLine(at(x, z), at(x, z + kTickLength), 2, kWall);
    }
  };
  for (int level = 0; level <= levels; ++level) {
    floor_line(*lowest + level * scene.floor_height, level);
  }
  for (double z : scene.floor_heights) floor_line(z, 0);  // Floors off the regular grid.

  // Car and counterweight; the rope keeps their sum of heights constant.
  const double car = scene.car_position;
  canvas.FillRect(at(kCarLeft, car), at(kCarRight, car + kCarHeight), kElevatorCarColor);
  const double load = std::clamp(scene.load_fraction, 0.0, 1.0);
  if (load > 0) {
    canvas.FillRect(at(kCarLeft + 0.1, car), at(kCarRight - 0.1, car + 0.8 * kCarHeight * load),
                    kLoadBand);
  }
  const double weight = scene.lower_buffer + scene.upper_buffer + kCarHeight - kWeightHeight - car;
  canvas.FillRect(at(kWeightLeft, weight), at(kWeightRight, weight + kWeightHeight), kWeight);
  canvas.DrawLine(at(kCarRope, car + kCarHeight), at(kCarRope, sheave_z), 1.5, kRope);
  canvas.DrawLine(at(kWeightRope, weight + kWeightHeight), at(kWeightRope, sheave_z), 1.5, kRope);

  // Sheave with a spoke (the car side going up turns it clockwise), shaft and motor.
  const Point sheave = at(kSheaveX, sheave_z);
  canvas.DrawLine(sheave, at(kMotorLeft, sheave_z), 4, kMotor);
  canvas.FillCircle(sheave, view.Scale(kSheaveRadius), kSheave);
  const double spoke = view.Scale(kSheaveRadius);
  canvas.DrawLine(sheave,
                  {sheave.x + spoke * std::cos(-scene.sheave_angle),
                   sheave.y - spoke * std::sin(-scene.sheave_angle)},
                  2, kRope);
  canvas.FillRect(at(kMotorLeft, sheave_z - kMotorHalfHeight),
                  at(kMotorRight, sheave_z + kMotorHalfHeight), kMotor);
  const double bar = 0.8 * std::clamp(scene.torque / 50.0, -1.0, 1.0);
  if (bar != 0) {
    const double x = kMotorRight + 0.25;
    canvas.DrawLine(at(x, sheave_z), at(x, sheave_z + bar), 4, kTorque);
  }

  // Setpoint: a red triangle on the left wall pointing into the shaft.
  const double sp = scene.setpoint;
  canvas.FillPolygon({at(-kShaftHalfWidth, sp), at(-kShaftHalfWidth - 0.5, sp + 0.25),
                      at(-kShaftHalfWidth - 0.5, sp - 0.25)},
                     kElevatorSetpointColor);
  return canvas.ToTensor();
}

}  // namespace gymrpc::envs
