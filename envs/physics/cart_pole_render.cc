#include "envs/physics/cart_pole_render.h"

#include <cmath>
#include <utility>
#include <vector>

#include "envs/render/canvas.h"

namespace gymrpc::envs {
namespace {

// Gymnasium's frame: 600x400 pixels showing x in [-2.4, 2.4] (twice the termination threshold)
// at 125 pixels per metre; the track 100 pixels above the bottom edge; a 50x30 cart, a pole 1 m
// long and 10 pixels wide drawn from 7.5 pixels above the cart's centre.
constexpr int kWidth = 600;
constexpr int kHeight = 400;
constexpr double kScale = kWidth / 4.8;
constexpr double kPoleLength = 1.0;
constexpr double kTrackY = 100.0;
constexpr double kCartWidth = 50.0;
constexpr double kCartHeight = 30.0;
constexpr double kPoleWidth = 10.0;
constexpr double kAxleOffset = kCartHeight / 4.0;

}  // namespace

Tensor RenderCartPole(const CartPoleState& s) {
  Canvas canvas(kWidth, kHeight, Color{255, 255, 255});
  // Gymnasium draws with y up from the bottom edge and flips; canvas y = kHeight - that y.
  auto at = [](double x, double y_up) { return Point{x, kHeight - y_up}; };
  const double cart_x = s.x * kScale + kWidth / 2.0;
  canvas.FillRect(at(cart_x - kCartWidth / 2, kTrackY - kCartHeight / 2),
                  at(cart_x + kCartWidth / 2, kTrackY + kCartHeight / 2), Color{0, 0, 0});

  // The pole's rectangle in its own frame (along +y up), turned by theta clockwise on screen.
  const double pole_length = kScale * kPoleLength;
  const double c = std::cos(s.theta);
  const double sn = std::sin(s.theta);
  const double axle_y = kTrackY + kAxleOffset;
  std::vector<Point> pole;
  for (auto [u, v] : {std::pair{-kPoleWidth / 2, -kPoleWidth / 2},
                      {-kPoleWidth / 2, pole_length - kPoleWidth / 2},
                      {kPoleWidth / 2, pole_length - kPoleWidth / 2},
                      {kPoleWidth / 2, -kPoleWidth / 2}}) {
    pole.push_back(at(cart_x + u * c + v * sn, axle_y - u * sn + v * c));
  }
  canvas.FillPolygon(pole, Color{202, 152, 101});
  // Gymnasium truncates the axle's centre and radius to whole pixels (the centre of pixel
  // (i, j) is at (i + 0.5, j + 0.5)).
  canvas.FillCircle(at(std::trunc(cart_x) + 0.5, std::trunc(axle_y) + 0.5),
                    std::trunc(kPoleWidth / 2), Color{129, 132, 203});
  // The track: the one-pixel row at y = kTrackY, across the frame.
  canvas.FillRect(at(0, kTrackY), at(kWidth, kTrackY + 1), Color{0, 0, 0});
  return canvas.ToTensor();
}

}  // namespace gymrpc::envs
