// Canvas: a small software rasteriser for "rgb_array" frames, so environments render without a
// display or a GPU. Pixel coordinates: x to the right, y down, (0, 0) the top-left corner of
// the top-left pixel; shapes cover the pixels whose centres they contain (pixel (x, y) has its
// centre at (x + 0.5, y + 0.5)), with no anti-aliasing. Shapes partly or wholly off the canvas
// are clipped to it. Rectangles, polygons, lines and arrows contain their left and top edges
// but not their right and bottom ones, so shapes that share an edge neither overlap nor leave a
// gap; a circle contains its boundary. A shape with a NaN coordinate (or, except for FillRect,
// an infinite one) or a non-positive size draws nothing.
#ifndef GYMRPC_ENVS_RENDER_CANVAS_H_
#define GYMRPC_ENVS_RENDER_CANVAS_H_

#include <cstdint>
#include <vector>

#include "common/tensor.h"

namespace gymrpc::envs {

struct Color {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  friend bool operator==(const Color&, const Color&) = default;
};

struct Point {
  double x = 0.0;
  double y = 0.0;
};

class Canvas {
 public:
  // A canvas filled with `background`; a negative size counts as 0.
  Canvas(int width, int height, Color background);

  int width() const { return width_; }
  int height() const { return height_; }
  // The colour of pixel (x, y); black for a pixel outside the canvas.
  Color At(int x, int y) const;

  // Axis-aligned rectangle between two corners (in any order); corners may be infinite.
  void FillRect(Point a, Point b, Color color);
  // The pixels whose centres are at most `radius` from `centre`.
  void FillCircle(Point centre, double radius, Color color);
  // A convex or concave simple polygon, vertices in either order. Even-odd rule: a
  // self-intersecting polygon covers the points from which a ray crosses an odd number of edges.
  void FillPolygon(const std::vector<Point>& points, Color color);
  // A segment `thickness` pixels wide with square ends: the rectangle with `a` and `b` at the
  // middle of its short sides (the ends are not extended past `a` and `b`). A segment of length
  // 0 draws nothing.
  void DrawLine(Point a, Point b, double thickness, Color color);
  // A segment from `tail` to `head` with a filled triangular head of `head_size` pixels: an
  // isosceles triangle with its tip at `head`, `head_size` long along the segment and
  // `head_size` wide at its base. The shaft (as DrawLine, `thickness` wide) runs from `tail` to
  // the base of the head; it is left out when the arrow is no longer than its head or
  // `thickness` is not positive, while the head is still drawn.
  void DrawArrow(Point tail, Point head, double thickness, double head_size, Color color);

  // The frame as Gymnasium's rgb_array: a uint8 tensor of shape (height, width, 3), row-major,
  // so channel c of pixel (x, y) is value (y * width + x) * 3 + c.
  Tensor ToTensor() const;

 private:
  // Colours pixel (x, y); does nothing outside the canvas.
  void Set(int x, int y, Color color);

  int width_;
  int height_;
  std::vector<uint8_t> rgb_;
};

// Maps a rectangle of world coordinates (metres, y up) onto a canvas (pixels, y down), with the
// same scale on both axes, centred: the world rectangle fills the canvas along one axis and is
// centred with equal margins along the other. Requires world_right > world_left and
// world_top > world_bottom.
class Viewport {
 public:
  Viewport(double world_left, double world_bottom, double world_right, double world_top, int width,
           int height);
  // The pixel coordinates of world point (x, y); points outside the world rectangle map
  // outside it too (and may fall off the canvas, where drawing clips them).
  Point ToPixels(double x, double y) const;
  // A world length in pixels.
  double Scale(double length) const { return length * scale_; }

 private:
  double scale_;
  double offset_x_;
  double offset_y_;
  int height_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_RENDER_CANVAS_H_
