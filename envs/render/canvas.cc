#include "envs/render/canvas.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <utility>

namespace gymrpc::envs {
namespace {

bool IsFinite(Point p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The first pixel index i in [0, size] whose centre i + 0.5 is >= `edge` (finite or infinite,
// not NaN). Pixels [FirstCovered(lo), FirstCovered(hi)) have their centres in [lo, hi).
int FirstCovered(double edge, int size) {
  const double i = std::ceil(edge - 0.5);
  return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(size)));
}

// The index of pixel (x, y)'s red byte in row-major RGB storage.
size_t PixelIndex(int x, int y, int width) {
  return (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
}

}  // namespace

Canvas::Canvas(int width, int height, Color background)
    : width_(std::max(width, 0)), height_(std::max(height, 0)) {
  rgb_.resize(static_cast<size_t>(width_) * static_cast<size_t>(height_) * 3);
  for (size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Color Canvas::At(int x, int y) const {
  if (x < 0 || x >= width_ || y < 0 || y >= height_) return Color{};
  const size_t i = PixelIndex(x, y, width_);
  return Color{rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Canvas::Set(int x, int y, Color color) {
  if (x < 0 || x >= width_ || y < 0 || y >= height_) return;
  const size_t i = PixelIndex(x, y, width_);
  rgb_[i] = color.r;
  rgb_[i + 1] = color.g;
  rgb_[i + 2] = color.b;
}

void Canvas::FillRect(Point a, Point b, Color color) {
  if (std::isnan(a.x) || std::isnan(a.y) || std::isnan(b.x) || std::isnan(b.y)) return;
  const int x_begin = FirstCovered(std::min(a.x, b.x), width_);
  const int x_end = FirstCovered(std::max(a.x, b.x), width_);
  const int y_begin = FirstCovered(std::min(a.y, b.y), height_);
  const int y_end = FirstCovered(std::max(a.y, b.y), height_);
  for (int y = y_begin; y < y_end; ++y) {
    for (int x = x_begin; x < x_end; ++x) Set(x, y, color);
  }
}

void Canvas::FillCircle(Point centre, double radius, Color color) {
  if (!IsFinite(centre) || !std::isfinite(radius) || radius <= 0.0) return;
  // A bounding box one pixel larger than needed, so rounding never loses a pixel; the exact
  // test below decides.
  const int x_begin = FirstCovered(centre.x - radius - 1.0, width_);
  const int x_end = FirstCovered(centre.x + radius + 1.0, width_);
  const int y_begin = FirstCovered(centre.y - radius - 1.0, height_);
  const int y_end = FirstCovered(centre.y + radius + 1.0, height_);
  const double r2 = radius * radius;
  for (int y = y_begin; y < y_end; ++y) {
    const double dy = y + 0.5 - centre.y;
    for (int x = x_begin; x < x_end; ++x) {
      const double dx = x + 0.5 - centre.x;
      if (dx * dx + dy * dy <= r2) Set(x, y, color);
    }
  }
}

void Canvas::FillPolygon(const std::vector<Point>& points, Color color) {
  if (points.size() < 3) return;
  if (!std::all_of(points.begin(), points.end(), IsFinite)) return;
  double y_min = points[0].y;
  double y_max = points[0].y;
  for (const Point& p : points) {
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  const int y_begin = FirstCovered(y_min, height_);
  const int y_end = FirstCovered(y_max, height_);
  std::vector<double> crossings;
  for (int y = y_begin; y < y_end; ++y) {
    const double cy = y + 0.5;
    crossings.clear();
    for (size_t i = 0; i < points.size(); ++i) {
      Point p = points[i];
      Point q = points[(i + 1) % points.size()];
      // Half-open in y, so a vertex on the scanline is counted once and horizontal edges never.
      if ((p.y > cy) == (q.y > cy)) continue;
      // The same arithmetic whichever way the edge runs, so two polygons that share an edge
      // agree on where it crosses each scanline.
      if (q.y < p.y) std::swap(p, q);
      crossings.push_back(p.x + (cy - p.y) * (q.x - p.x) / (q.y - p.y));
    }
    std::sort(crossings.begin(), crossings.end());
    for (size_t i = 0; i + 1 < crossings.size(); i += 2) {
      const int x_begin = FirstCovered(crossings[i], width_);
      const int x_end = FirstCovered(crossings[i + 1], width_);
      for (int x = x_begin; x < x_end; ++x) Set(x, y, color);
    }
  }
}

void Canvas::DrawLine(Point a, Point b, double thickness, Color color) {
  if (!IsFinite(a) || !IsFinite(b) || !std::isfinite(thickness) || thickness <= 0.0) return;
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  if (length == 0.0) return;
  // Half the thickness along the unit normal of the segment.
  const double nx = -(b.y - a.y) / length * thickness / 2.0;
  const double ny = (b.x - a.x) / length * thickness / 2.0;
  FillPolygon(
      {{a.x + nx, a.y + ny}, {b.x + nx, b.y + ny}, {b.x - nx, b.y - ny}, {a.x - nx, a.y - ny}},
      color);
}

void Canvas::DrawArrow(Point tail, Point head, double thickness, double head_size, Color color) {
  if (!IsFinite(tail) || !IsFinite(head) || !std::isfinite(head_size) || head_size <= 0.0) {
    return;
  }
  const double length = std::hypot(head.x - tail.x, head.y - tail.y);
  if (length == 0.0) return;
  const double ux = (head.x - tail.x) / length;
  const double uy = (head.y - tail.y) / length;
  const Point base{head.x - ux * head_size, head.y - uy * head_size};
  // The shaft stops where the head begins, so its square end never shows beside the head.
  if (length > head_size) DrawLine(tail, base, thickness, color);
  const double half_width = head_size / 2.0;
  FillPolygon({head,
               {base.x - uy * half_width, base.y + ux * half_width},
               {base.x + uy * half_width, base.y - ux * half_width}},
              color);
}

Tensor Canvas::ToTensor() const { return Tensor(DType::kUint8, {height_, width_, 3}, rgb_); }

Viewport::Viewport(double world_left, double world_bottom, double world_right, double world_top,
                   int width, int height)
    : height_(height) {
  assert(world_right > world_left && world_top > world_bottom);
  const double world_width = world_right - world_left;
  const double world_height = world_top - world_bottom;
  scale_ = std::min(width / world_width, height / world_height);
  // Centre the world rectangle: equal margins on the axis that does not fill the canvas.
  offset_x_ = (width - scale_ * world_width) / 2.0 - scale_ * world_left;
  offset_y_ = (height - scale_ * world_height) / 2.0 - scale_ * world_bottom;
}

Point Viewport::ToPixels(double x, double y) const {
  return Point{offset_x_ + scale_ * x, height_ - (offset_y_ + scale_ * y)};
}

}  // namespace gymrpc::envs
