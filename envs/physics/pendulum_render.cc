#include "envs/physics/pendulum_render.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "envs/render/canvas.h"

namespace gymrpc::envs {
namespace {

// Gymnasium's frame: 500x500 pixels showing [-2.2, 2.2] m on both axes; a rod 1 m long and
// 0.2 m wide with round ends, and a 0.05 m axle.
constexpr int kScreen = 500;
constexpr double kBound = 2.2;
constexpr double kRodWidth = 0.2;
constexpr double kAxleRadius = 0.05;
constexpr Color kRodColor{204, 77, 77};

// An arc of `radius` pixels round `centre` over three quarters of a turn, with an arrow head at
// its end: counter-clockwise on screen for a positive torque.
void DrawTorqueArrow(Canvas& canvas, Point centre, double radius, bool counter_clockwise) {
  constexpr int kSegments = 24;
  constexpr double kSpan = 1.5 * std::numbers::pi;
  const double thickness = std::max(1.0, radius / 8);
  std::vector<Point> arc;
  for (int i = 0; i <= kSegments; ++i) {
    const double angle = (counter_clockwise ? 1 : -1) * kSpan * i / kSegments;
    // Screen y points down, so a counter-clockwise turn decreases y at first.
    arc.push_back({centre.x + radius * std::cos(angle), centre.y - radius * std::sin(angle)});
  }
  for (int i = 0; i + 2 < static_cast<int>(arc.size()); ++i) {
    canvas.DrawLine(arc[i], arc[i + 1], thickness, Color{0, 0, 0});
  }
  canvas.DrawArrow(arc[arc.size() - 2], arc.back(), thickness, 3 * thickness, Color{0, 0, 0});
}

}  // namespace

Tensor RenderPendulum(double theta, std::optional<double> last_torque) {
  Canvas canvas(kScreen, kScreen, Color{255, 255, 255});
  const Viewport view(-kBound, -kBound, kBound, kBound, kScreen, kScreen);
  const Point pivot = view.ToPixels(0, 0);
  const Point tip = view.ToPixels(-std::sin(theta), std::cos(theta));
  // Gymnasium's rod is a rectangle from the pivot to the tip, plus a disc at each end.
  const double half_width = view.Scale(kRodWidth) / 2;
  const double dx = tip.x - pivot.x;
  const double dy = tip.y - pivot.y;
  const double norm = std::hypot(dx, dy);
  const double nx = -dy / norm * half_width;
  const double ny = dx / norm * half_width;
  canvas.FillPolygon({{pivot.x + nx, pivot.y + ny},
                      {tip.x + nx, tip.y + ny},
                      {tip.x - nx, tip.y - ny},
                      {pivot.x - nx, pivot.y - ny}},
                     kRodColor);
  canvas.FillCircle(pivot, half_width, kRodColor);
  canvas.FillCircle(tip, half_width, kRodColor);
  if (last_torque.has_value() && *last_torque != 0.0) {
    // Gymnasium's arrow image is scale * |u| / 2 pixels square.
    DrawTorqueArrow(canvas, pivot, view.Scale(std::abs(*last_torque)) * 0.2, *last_torque > 0);
  }
  canvas.FillCircle(pivot, view.Scale(kAxleRadius), Color{0, 0, 0});
  return canvas.ToTensor();
}

}  // namespace gymrpc::envs
