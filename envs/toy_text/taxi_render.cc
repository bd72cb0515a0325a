#include "envs/toy_text/taxi_render.h"

#include <cstddef>

#include "envs/render/canvas.h"

namespace gymrpc::envs {
namespace {

// Gymnasium's WINDOW_SIZE and cell size (550 / 11 columns, 350 / 7 rows of the map).
constexpr int kWidth = 550;
constexpr int kHeight = 350;
constexpr double kCell = 50.0;
constexpr double kMedianWidth = 10.0;
// How far below its map cell Gymnasium draws a stand's colour.
constexpr double kStandDrop = 10.0;

constexpr Color kRoad{190, 190, 190};
constexpr Color kMedian{70, 110, 60};
// Gymnasium's locs_colors, R, G, Y, B.
constexpr Color kStandColors[4] = {{255, 0, 0}, {0, 255, 0}, {255, 255, 0}, {0, 0, 255}};
constexpr Color kTaxiBody{250, 200, 20};
constexpr Color kGlass{40, 60, 90};
constexpr Color kPassenger{30, 60, 200};
constexpr Color kBuilding{150, 60, 40};
constexpr Color kRoof{90, 30, 20};

// Gymnasium's set_alpha(128) over the road: half of each.
Color HalfOverRoad(Color c) {
  auto mix = [](int a, int b) { return static_cast<uint8_t>((a + b) / 2); };
  return {mix(c.r, kRoad.r), mix(c.g, kRoad.g), mix(c.b, kRoad.b)};
}

// Gymnasium's get_surf_loc: the top-left pixel of map cell (row, col) of the grid.
Point CellCorner(int row, int col) { return {(col * 2 + 1) * kCell, (row + 1) * kCell}; }

void DrawMedians(Canvas& canvas) {
  for (size_t y = 0; y < kTaxiMap.size(); ++y) {
    for (size_t x = 0; x < kTaxiMap[y].size(); ++x) {
      const double left = x * kCell;
      const double top = y * kCell;
      const double middle = (kCell - kMedianWidth) / 2;
      if (kTaxiMap[y][x] == '|') {
        canvas.FillRect({left + middle, top}, {left + middle + kMedianWidth, top + kCell}, kMedian);
      } else if (kTaxiMap[y][x] == '-') {
        canvas.FillRect({left, top + middle}, {left + kCell, top + middle + kMedianWidth}, kMedian);
      }
    }
  }
}

void DrawPassenger(Canvas& canvas, Point corner) {
  canvas.FillCircle({corner.x + 25, corner.y + 14}, 7, kPassenger);
  canvas.FillRect({corner.x + 17, corner.y + 22}, {corner.x + 33, corner.y + 44}, kPassenger);
}

// Gymnasium blits its hotel half a cell above the stand.
void DrawDestination(Canvas& canvas, Point corner) {
  const double top = corner.y - kCell / 2;
  canvas.FillPolygon(
      {{corner.x + 8, top + 18}, {corner.x + 25, top + 6}, {corner.x + 42, top + 18}}, kRoof);
  canvas.FillRect({corner.x + 12, top + 18}, {corner.x + 38, top + 46}, kBuilding);
}

// A cab seen from above, its windscreen on the side it faces.
void DrawTaxi(Canvas& canvas, Point corner, int facing) {
  canvas.FillRect({corner.x + 8, corner.y + 8}, {corner.x + 42, corner.y + 42}, kTaxiBody);
  const Point a = corner;
  switch (facing) {
    case 0:  // South: the bottom edge.
      canvas.FillRect({a.x + 12, a.y + 32}, {a.x + 38, a.y + 38}, kGlass);
      break;
    case 1:  // North.
      canvas.FillRect({a.x + 12, a.y + 12}, {a.x + 38, a.y + 18}, kGlass);
      break;
    case 2:  // East.
      canvas.FillRect({a.x + 32, a.y + 12}, {a.x + 38, a.y + 38}, kGlass);
      break;
    default:  // West.
      canvas.FillRect({a.x + 12, a.y + 12}, {a.x + 18, a.y + 38}, kGlass);
      break;
  }
}

}  // namespace

Tensor RenderTaxiFrame(const TaxiState& state, int facing) {
  Canvas canvas(kWidth, kHeight, kRoad);
  DrawMedians(canvas);
  for (int stand = 0; stand < 4; ++stand) {
    const Point corner = CellCorner(kTaxiStands[stand].first, kTaxiStands[stand].second);
    canvas.FillRect({corner.x, corner.y + kStandDrop},
                    {corner.x + kCell, corner.y + kStandDrop + kCell},
                    HalfOverRoad(kStandColors[stand]));
  }
  if (state.passenger < 4) {
    const auto [row, col] = kTaxiStands[state.passenger];
    DrawPassenger(canvas, CellCorner(row, col));
  }
  const auto [destination_row, destination_col] = kTaxiStands[state.destination];
  const Point destination = CellCorner(destination_row, destination_col);
  const Point taxi = CellCorner(state.row, state.col);
  // Gymnasium's order, so that whichever is lower on the screen overlaps the other.
  if (destination.y <= taxi.y) {
    DrawDestination(canvas, destination);
    DrawTaxi(canvas, taxi, facing);
  } else {
    DrawTaxi(canvas, taxi, facing);
    DrawDestination(canvas, destination);
  }
  return canvas.ToTensor();
}

}  // namespace gymrpc::envs
