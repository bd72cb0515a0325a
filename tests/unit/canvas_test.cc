#include "envs/render/canvas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gymrpc::envs {
namespace {

constexpr Color kBlack{0, 0, 0};
constexpr Color kWhite{255, 255, 255};
constexpr Color kRed{255, 0, 0};
constexpr Color kGreen{0, 255, 0};

// The canvas as rows of '#' (pixel not `background`) and '.' (pixel `background`), top row
// first, one '\n' after each row: the form the expected coverage is written in below.
std::string Mask(const Canvas& canvas, Color background = kBlack) {
  std::string mask;
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) mask += canvas.At(x, y) == background ? '.' : '#';
    mask += '\n';
  }
  return mask;
}

int CountColor(const Canvas& canvas, Color color) {
  int n = 0;
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) n += canvas.At(x, y) == color ? 1 : 0;
  }
  return n;
}

TEST(CanvasTest, StartsFilledWithTheBackground) {
  const Color background{10, 20, 30};
  const Canvas canvas(3, 2, background);
  EXPECT_EQ(canvas.width(), 3);
  EXPECT_EQ(canvas.height(), 2);
  EXPECT_EQ(CountColor(canvas, background), 6);
}

TEST(CanvasTest, AtOutsideTheCanvasIsBlack) {
  const Canvas canvas(3, 2, kWhite);
  EXPECT_EQ(canvas.At(-1, 0), kBlack);
  EXPECT_EQ(canvas.At(0, -1), kBlack);
  EXPECT_EQ(canvas.At(3, 0), kBlack);
  EXPECT_EQ(canvas.At(0, 2), kBlack);
  EXPECT_EQ(canvas.At(2, 1), kWhite);
}

TEST(CanvasTest, NegativeSizeIsEmpty) {
  Canvas canvas(-3, 2, kWhite);
  EXPECT_EQ(canvas.width(), 0);
  EXPECT_EQ(canvas.height(), 2);
  canvas.FillRect({-10, -10}, {10, 10}, kRed);
  const Tensor frame = canvas.ToTensor();
  EXPECT_EQ(frame.shape(), (std::vector<int64_t>{2, 0, 3}));
  EXPECT_EQ(frame.size(), 0);
}

TEST(FillRectTest, CoversThePixelsWhoseCentresAreInside) {
  Canvas canvas(5, 4, kBlack);
  canvas.FillRect({1, 1}, {3, 4}, kRed);
  EXPECT_EQ(Mask(canvas),
            ".....\n"
            ".##..\n"
            ".##..\n"
            ".##..\n");
  EXPECT_EQ(canvas.At(1, 1), kRed);
}

TEST(FillRectTest, CornersInAnyOrder) {
  Canvas a(5, 4, kBlack);
  Canvas b(5, 4, kBlack);
  Canvas c(5, 4, kBlack);
  a.FillRect({1, 1}, {3, 4}, kRed);
  b.FillRect({3, 4}, {1, 1}, kRed);
  c.FillRect({1, 4}, {3, 1}, kRed);
  EXPECT_EQ(Mask(a), Mask(b));
  EXPECT_EQ(Mask(a), Mask(c));
}

TEST(FillRectTest, FractionalEdgesSampleAtPixelCentres) {
  Canvas canvas(4, 3, kBlack);
  // Centres 0.5, 1.5, 2.5 lie in [0.4, 2.6); in y only 0.5 lies in [0.4, 1.5).
  canvas.FillRect({0.4, 0.4}, {2.6, 1.5}, kRed);
  EXPECT_EQ(Mask(canvas),
            "###.\n"
            "....\n"
            "....\n");
}

TEST(FillRectTest, ARectContainingNoPixelCentreDrawsNothing) {
  Canvas canvas(3, 3, kBlack);
  canvas.FillRect({0.6, 0.6}, {1.4, 1.4}, kRed);
  canvas.FillRect({1, 0}, {1, 3}, kRed);  // Zero width.
  EXPECT_EQ(CountColor(canvas, kBlack), 9);
}

TEST(FillRectTest, ContainsItsLeftAndTopEdgesButNotItsRightAndBottomOnes) {
  Canvas canvas(4, 4, kBlack);
  // Edges exactly on pixel centres.
  canvas.FillRect({0.5, 0.5}, {2.5, 2.5}, kRed);
  EXPECT_EQ(Mask(canvas),
            "##..\n"
            "##..\n"
            "....\n"
            "....\n");
}

TEST(FillRectTest, RectsSharingAnEdgeNeitherOverlapNorLeaveAGap) {
  Canvas left(6, 2, kBlack);
  Canvas right(6, 2, kBlack);
  left.FillRect({0.2, 0}, {3.5, 2}, kRed);
  right.FillRect({3.5, 0}, {5.9, 2}, kRed);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 6; ++x) {
      EXPECT_NE(left.At(x, y) == kRed, right.At(x, y) == kRed) << "pixel " << x << ", " << y;
    }
  }
}

TEST(FillRectTest, ClipsToTheCanvas) {
  Canvas canvas(4, 4, kBlack);
  canvas.FillRect({-10, -10}, {2, 2}, kRed);
  canvas.FillRect({3, 3}, {100, 100}, kGreen);
  EXPECT_EQ(Mask(canvas),
            "##..\n"
            "##..\n"
            "....\n"
            "...#\n");
  EXPECT_EQ(canvas.At(3, 3), kGreen);
}

TEST(FillRectTest, WhollyOutsideDrawsNothing) {
  Canvas canvas(4, 4, kBlack);
  canvas.FillRect({-5, -5}, {-1, 3}, kRed);
  canvas.FillRect({4, 0}, {8, 4}, kRed);
  canvas.FillRect({0, 4}, {4, 9}, kRed);
  canvas.FillRect({0, -3}, {4, 0}, kRed);
  EXPECT_EQ(CountColor(canvas, kBlack), 16);
}

TEST(FillRectTest, InfiniteCornersFillToTheEdges) {
  const double inf = std::numeric_limits<double>::infinity();
  Canvas canvas(3, 3, kBlack);
  canvas.FillRect({-inf, 2}, {inf, inf}, kRed);
  EXPECT_EQ(Mask(canvas),
            "...\n"
            "...\n"
            "###\n");
}

TEST(FillRectTest, NanDrawsNothing) {
  Canvas canvas(3, 3, kBlack);
  canvas.FillRect({std::nan(""), 0}, {3, 3}, kRed);
  EXPECT_EQ(CountColor(canvas, kBlack), 9);
}

TEST(FillCircleTest, RadiusOneIsAPlus) {
  Canvas canvas(5, 5, kBlack);
  // The four neighbours' centres are exactly 1 away: a circle contains its boundary.
  canvas.FillCircle({2.5, 2.5}, 1.0, kRed);
  EXPECT_EQ(Mask(canvas),
            ".....\n"
            "..#..\n"
            ".###.\n"
            "..#..\n"
            ".....\n");
}

TEST(FillCircleTest, SmallAndLargerRadii) {
  Canvas dot(3, 3, kBlack);
  dot.FillCircle({1.5, 1.5}, 0.5, kRed);
  EXPECT_EQ(Mask(dot),
            "...\n"
            ".#.\n"
            "...\n");

  // Diagonal neighbours are sqrt(2) ~ 1.414 away, the next ring 2.
  Canvas square(5, 5, kBlack);
  square.FillCircle({2.5, 2.5}, 1.5, kRed);
  EXPECT_EQ(Mask(square),
            ".....\n"
            ".###.\n"
            ".###.\n"
            ".###.\n"
            ".....\n");

  Canvas disc(7, 7, kBlack);
  disc.FillCircle({3.5, 3.5}, 2.5, kRed);
  EXPECT_EQ(Mask(disc),
            ".......\n"
            "..###..\n"
            ".#####.\n"
            ".#####.\n"
            ".#####.\n"
            "..###..\n"
            ".......\n");
}

TEST(FillCircleTest, CentreBetweenPixels) {
  Canvas canvas(4, 4, kBlack);
  // The four pixels around (2, 2) have centres 0.707 away; the next ones 1.58.
  canvas.FillCircle({2, 2}, 1.0, kRed);
  EXPECT_EQ(Mask(canvas),
            "....\n"
            ".##.\n"
            ".##.\n"
            "....\n");
}

TEST(FillCircleTest, ClipsToTheCanvas) {
  Canvas canvas(4, 4, kBlack);
  // Centres 0.707 and 1.58 from the corner are inside; 2.12 and 2.55 are not.
  canvas.FillCircle({0, 0}, 2.0, kRed);
  EXPECT_EQ(Mask(canvas),
            "##..\n"
            "#...\n"
            "....\n"
            "....\n");

  Canvas covered(4, 3, kBlack);
  covered.FillCircle({2, 1.5}, 100.0, kRed);
  EXPECT_EQ(CountColor(covered, kRed), 12);
}

TEST(FillCircleTest, WhollyOutsideOrDegenerateDrawsNothing) {
  Canvas canvas(4, 4, kBlack);
  canvas.FillCircle({-5, -5}, 2.0, kRed);
  canvas.FillCircle({2, 10}, 5.9, kRed);
  canvas.FillCircle({1.5, 1.5}, 0.0, kRed);
  canvas.FillCircle({1.5, 1.5}, -1.0, kRed);
  canvas.FillCircle({1.5, 1.5}, std::nan(""), kRed);
  canvas.FillCircle({std::nan(""), 1.5}, 1.0, kRed);
  canvas.FillCircle({1.5, 1.5}, std::numeric_limits<double>::infinity(), kRed);
  EXPECT_EQ(CountColor(canvas, kBlack), 16);
}

TEST(FillPolygonTest, Triangle) {
  Canvas canvas(4, 4, kBlack);
  // Covered where the centre has cx + cy < 4; on the hypotenuse (cx + cy = 4) is outside,
  // because it is a right-hand edge.
  canvas.FillPolygon({{0, 0}, {4, 0}, {0, 4}}, kRed);
  EXPECT_EQ(Mask(canvas),
            "###.\n"
            "##..\n"
            "#...\n"
            "....\n");
}

TEST(FillPolygonTest, ConcaveLShapeInEitherWinding) {
  const std::vector<Point> l_shape = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  const std::string expected =
      "###.\n"
      "#...\n"
      "#...\n"
      "....\n";
  Canvas clockwise(4, 4, kBlack);
  clockwise.FillPolygon(l_shape, kRed);
  EXPECT_EQ(Mask(clockwise), expected);

  Canvas counter_clockwise(4, 4, kBlack);
  counter_clockwise.FillPolygon({l_shape.rbegin(), l_shape.rend()}, kRed);
  EXPECT_EQ(Mask(counter_clockwise), expected);
}

TEST(FillPolygonTest, EvenOddLeavesAHole) {
  // The outer square, a zero-width bridge to the inner square, the inner square wound the same
  // way, and back: the bridge's two edges cancel, and inside the inner square a ray crosses two
  // edges, so it stays empty (the non-zero rule would fill it).
  Canvas canvas(6, 6, kBlack);
  canvas.FillPolygon(
      {{0, 0}, {6, 0}, {6, 6}, {0, 6}, {0, 0}, {2, 2}, {4, 2}, {4, 4}, {2, 4}, {2, 2}}, kRed);
  EXPECT_EQ(Mask(canvas),
            "######\n"
            "######\n"
            "##..##\n"
            "##..##\n"
            "######\n"
            "######\n");
}

TEST(FillPolygonTest, SelfIntersectingBowTie) {
  Canvas canvas(6, 4, kBlack);
  // Two triangles meeting at (3, 2): the left one and the right one.
  canvas.FillPolygon({{0, 0}, {6, 4}, {6, 0}, {0, 4}}, kRed);
  EXPECT_EQ(Mask(canvas),
            "#....#\n"
            "##..##\n"
            "##..##\n"
            "#....#\n");
}

TEST(FillPolygonTest, AgreesWithFillRectOnAxisAlignedRectangles) {
  const std::vector<std::pair<Point, Point>> rects = {{{0.5, 0.5}, {2.5, 2.5}},
                                                      {{0.3, 1.7}, {4.9, 3.2}},
                                                      {{-1.25, 2.0}, {3.0, 7.5}},
                                                      {{1.5, 0.0}, {1.6, 6.0}},
                                                      {{5.5, 5.5}, {0.5, 0.5}}};
  for (const auto& [a, b] : rects) {
    Canvas by_rect(6, 6, kBlack);
    Canvas by_polygon(6, 6, kBlack);
    by_rect.FillRect(a, b, kRed);
    by_polygon.FillPolygon({a, {b.x, a.y}, b, {a.x, b.y}}, kRed);
    EXPECT_EQ(Mask(by_rect), Mask(by_polygon)) << a.x << "," << a.y << " " << b.x << "," << b.y;
  }
}

TEST(FillPolygonTest, PolygonsSharingASlantedEdgeNeitherOverlapNorLeaveAGap) {
  // A square cut along a slanted line whose crossings fall at awkward fractions.
  const Point top_left{0.3, 0.2};
  const Point top_right{9.7, 0.2};
  const Point bottom_right{9.7, 7.9};
  const Point bottom_left{0.3, 7.9};
  const Point cut_top{6.1, 0.2};
  const Point cut_bottom{2.3, 7.9};
  Canvas whole(10, 8, kBlack);
  Canvas left(10, 8, kBlack);
  Canvas right(10, 8, kBlack);
  whole.FillPolygon({top_left, top_right, bottom_right, bottom_left}, kRed);
  left.FillPolygon({top_left, cut_top, cut_bottom, bottom_left}, kRed);
  right.FillPolygon({cut_top, top_right, bottom_right, cut_bottom}, kRed);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 10; ++x) {
      const bool in_left = left.At(x, y) == kRed;
      const bool in_right = right.At(x, y) == kRed;
      EXPECT_FALSE(in_left && in_right) << "overlap at " << x << ", " << y;
      EXPECT_EQ(in_left || in_right, whole.At(x, y) == kRed) << "pixel " << x << ", " << y;
    }
  }
}

TEST(FillPolygonTest, ClipsToTheCanvas) {
  // The same triangle drawn on a large canvas and, shifted by (-8, -8), on a small one that
  // sees only part of it: the small canvas must equal that window of the large one.
  // Coordinates are multiples of 1/4, so the shift is exact.
  const std::vector<Point> triangle = {{2.25, 5.5}, {14.75, 7.0}, {9.0, 15.25}};
  Canvas large(20, 20, kBlack);
  large.FillPolygon(triangle, kRed);
  std::vector<Point> shifted;
  for (const Point& p : triangle) shifted.push_back({p.x - 8, p.y - 8});
  Canvas small(4, 5, kBlack);
  small.FillPolygon(shifted, kRed);
  int covered = 0;
  for (int y = 0; y < small.height(); ++y) {
    for (int x = 0; x < small.width(); ++x) {
      EXPECT_EQ(small.At(x, y), large.At(x + 8, y + 8)) << "pixel " << x << ", " << y;
      covered += small.At(x, y) == kRed ? 1 : 0;
    }
  }
  EXPECT_GT(covered, 0);
  EXPECT_LT(covered, 20);
}

TEST(FillPolygonTest, WhollyOutsideOrDegenerateDrawsNothing) {
  Canvas canvas(4, 4, kBlack);
  canvas.FillPolygon({{-5, -5}, {-1, -5}, {-3, -1}}, kRed);
  canvas.FillPolygon({{5, 0}, {9, 0}, {7, 4}}, kRed);
  canvas.FillPolygon({}, kRed);
  canvas.FillPolygon({{0, 0}, {4, 4}}, kRed);
  canvas.FillPolygon({{0, 0}, {2, 2}, {4, 4}}, kRed);  // Collinear.
  canvas.FillPolygon({{0, 0}, {4, std::nan("")}, {0, 4}}, kRed);
  canvas.FillPolygon({{0, 0}, {std::numeric_limits<double>::infinity(), 0}, {0, 4}}, kRed);
  EXPECT_EQ(CountColor(canvas, kBlack), 16);
}

TEST(DrawLineTest, HorizontalAndVertical) {
  Canvas horizontal(5, 3, kBlack);
  horizontal.DrawLine({0, 1}, {4, 1}, 2.0, kRed);
  EXPECT_EQ(Mask(horizontal),
            "####.\n"
            "####.\n"
            ".....\n");

  Canvas vertical(3, 4, kBlack);
  vertical.DrawLine({1.5, 1}, {1.5, 4}, 1.0, kRed);
  EXPECT_EQ(Mask(vertical),
            "...\n"
            ".#.\n"
            ".#.\n"
            ".#.\n");
}

TEST(DrawLineTest, SquareEndsStopAtTheEndpoints) {
  Canvas canvas(5, 2, kBlack);
  canvas.DrawLine({1, 1}, {3, 1}, 2.0, kRed);
  EXPECT_EQ(Mask(canvas),
            ".##..\n"
            ".##..\n");
}

TEST(DrawLineTest, Diagonal) {
  // Off-diagonal neighbours' centres are 1/sqrt(2) ~ 0.707 from the line, the next 1.414.
  Canvas thin(4, 4, kBlack);
  thin.DrawLine({0, 0}, {4, 4}, 1.0, kRed);
  EXPECT_EQ(Mask(thin),
            "#...\n"
            ".#..\n"
            "..#.\n"
            "...#\n");

  Canvas thick(4, 4, kBlack);
  thick.DrawLine({0, 0}, {4, 4}, 2.0, kRed);
  EXPECT_EQ(Mask(thick),
            "##..\n"
            "###.\n"
            ".###\n"
            "..##\n");
}

TEST(DrawLineTest, DirectionDoesNotMatter) {
  Canvas forward(8, 8, kBlack);
  Canvas backward(8, 8, kBlack);
  forward.DrawLine({0.7, 6.2}, {7.1, 1.3}, 1.7, kRed);
  backward.DrawLine({7.1, 1.3}, {0.7, 6.2}, 1.7, kRed);
  EXPECT_EQ(Mask(forward), Mask(backward));
  EXPECT_GT(CountColor(forward, kRed), 8);
}

TEST(DrawLineTest, ClipsToTheCanvas) {
  Canvas canvas(4, 3, kBlack);
  canvas.DrawLine({-10, 1}, {10, 1}, 2.0, kRed);
  EXPECT_EQ(Mask(canvas),
            "####\n"
            "####\n"
            "....\n");
}

TEST(DrawLineTest, DegenerateOrOutsideDrawsNothing) {
  Canvas canvas(4, 4, kBlack);
  canvas.DrawLine({1, 1}, {1, 1}, 2.0, kRed);
  canvas.DrawLine({0, 2}, {4, 2}, 0.0, kRed);
  canvas.DrawLine({0, 2}, {4, 2}, -1.0, kRed);
  canvas.DrawLine({0, 2}, {4, std::nan("")}, 1.0, kRed);
  canvas.DrawLine({-9, -9}, {-1, -1}, 1.0, kRed);
  EXPECT_EQ(CountColor(canvas, kBlack), 16);
}

TEST(DrawArrowTest, ShaftAndHead) {
  Canvas canvas(8, 5, kBlack);
  // Shaft from x = 0 to the head's base at x = 4 (row 2); head: tip (8, 2.5), base corners
  // (4, 0.5) and (4, 4.5).
  canvas.DrawArrow({0, 2.5}, {8, 2.5}, 1.0, 4.0, kRed);
  EXPECT_EQ(Mask(canvas),
            "........\n"
            "....##..\n"
            "########\n"
            "....##..\n"
            "........\n");
}

TEST(DrawArrowTest, PointsTheOtherWay) {
  Canvas canvas(8, 5, kBlack);
  canvas.DrawArrow({8, 2.5}, {0, 2.5}, 1.0, 4.0, kRed);
  // The mirror image.
  EXPECT_EQ(Mask(canvas),
            "........\n"
            "..##....\n"
            "########\n"
            "..##....\n"
            "........\n");
}

TEST(DrawArrowTest, NoShaftWhenTheArrowIsNoLongerThanItsHead) {
  Canvas with_shaft(8, 5, kBlack);
  Canvas head_only(8, 5, kBlack);
  with_shaft.DrawArrow({0, 2.5}, {8, 2.5}, 1.0, 4.0, kRed);
  head_only.DrawArrow({5, 2.5}, {8, 2.5}, 1.0, 4.0, kRed);
  EXPECT_EQ(Mask(head_only),
            "........\n"
            "....##..\n"
            "....####\n"
            "....##..\n"
            "........\n");
  Canvas zero_thickness(8, 5, kBlack);
  zero_thickness.DrawArrow({0, 2.5}, {8, 2.5}, 0.0, 4.0, kRed);
  EXPECT_EQ(Mask(zero_thickness), Mask(head_only));
}

TEST(DrawArrowTest, DegenerateDrawsNothing) {
  Canvas canvas(8, 5, kBlack);
  canvas.DrawArrow({3, 2}, {3, 2}, 1.0, 2.0, kRed);
  canvas.DrawArrow({0, 2}, {8, 2}, 1.0, 0.0, kRed);
  canvas.DrawArrow({0, 2}, {std::nan(""), 2}, 1.0, 2.0, kRed);
  EXPECT_EQ(CountColor(canvas, kBlack), 40);
}

TEST(ToTensorTest, Uint8HeightWidthChannelsRowMajor) {
  const int width = 3;
  const int height = 2;
  Canvas canvas(width, height, kBlack);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Color color{static_cast<uint8_t>(10 * x + y), static_cast<uint8_t>(100 + x),
                        static_cast<uint8_t>(200 + y)};
      canvas.FillRect({double(x), double(y)}, {x + 1.0, y + 1.0}, color);
    }
  }
  const Tensor frame = canvas.ToTensor();
  EXPECT_EQ(frame.dtype(), DType::kUint8);
  EXPECT_EQ(frame.shape(), (std::vector<int64_t>{height, width, 3}));
  const std::vector<uint8_t>& values = frame.values<uint8_t>();
  ASSERT_EQ(values.size(), size_t{width * height * 3});
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>((y * width + x) * 3);
      EXPECT_EQ(values[i], 10 * x + y) << x << ", " << y;
      EXPECT_EQ(values[i + 1], 100 + x) << x << ", " << y;
      EXPECT_EQ(values[i + 2], 200 + y) << x << ", " << y;
    }
  }
}

TEST(ViewportTest, MatchingAspectFillsTheCanvas) {
  const Viewport viewport(0, 0, 4, 2, 8, 4);
  EXPECT_DOUBLE_EQ(viewport.Scale(1.0), 2.0);
  EXPECT_DOUBLE_EQ(viewport.Scale(1.5), 3.0);
  // y up in the world, down in pixels: the world's bottom-left is the canvas's bottom-left.
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0, 0).x, 0.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0, 0).y, 4.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(4, 2).x, 8.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(4, 2).y, 0.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(1, 0.5).x, 2.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(1, 0.5).y, 3.0);
}

TEST(ViewportTest, WideCanvasCentresHorizontally) {
  // A 1 x 1 world on 8 x 4 pixels: scale 4, margins of 2 pixels left and right.
  const Viewport viewport(0, 0, 1, 1, 8, 4);
  EXPECT_DOUBLE_EQ(viewport.Scale(1.0), 4.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0, 0).x, 2.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0, 0).y, 4.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(1, 1).x, 6.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(1, 1).y, 0.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0.5, 0.5).x, 4.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0.5, 0.5).y, 2.0);
}

TEST(ViewportTest, TallCanvasCentresVertically) {
  // A 2 x 2 world centred on the origin on 4 x 8 pixels: scale 2, margins of 2 pixels above and
  // below.
  const Viewport viewport(-1, -1, 1, 1, 4, 8);
  EXPECT_DOUBLE_EQ(viewport.Scale(1.0), 2.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0, 0).x, 2.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(0, 0).y, 4.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(-1, -1).x, 0.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(-1, -1).y, 6.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(1, 1).x, 4.0);
  EXPECT_DOUBLE_EQ(viewport.ToPixels(1, 1).y, 2.0);
}

TEST(ViewportTest, OffsetWorldAndPointsOutsideIt) {
  // CartPole's world: 4.8 m wide, 600 x 400 pixels; x limits scale to 125 pixels a metre.
  const Viewport viewport(-2.4, -1.0, 2.4, 1.0, 600, 400);
  // 4.8 is not exact in binary, so allow rounding.
  constexpr double kTolerance = 1e-9;
  EXPECT_NEAR(viewport.Scale(1.0), 125.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(0, 0).x, 300.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(0, 0).y, 200.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(-2.4, 0).x, 0.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(2.4, 1.0).x, 600.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(2.4, 1.0).y, 75.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(3.4, 0).x, 725.0, kTolerance);
  EXPECT_NEAR(viewport.ToPixels(0, -2.0).y, 450.0, kTolerance);
}

TEST(ViewportTest, DrawsAWorldRectangleWhereExpected) {
  const Viewport viewport(0, 0, 4, 4, 4, 4);
  Canvas canvas(4, 4, kBlack);
  // The world's lowest row of cells is the canvas's bottom row.
  canvas.FillRect(viewport.ToPixels(1, 0), viewport.ToPixels(3, 1), kRed);
  EXPECT_EQ(Mask(canvas),
            "....\n"
            "....\n"
            "....\n"
            ".##.\n");
}

}  // namespace
}  // namespace gymrpc::envs
