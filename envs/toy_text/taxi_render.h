// The rgb_array frame of Taxi-v3: Gymnasium's 550x350 picture, drawn with Canvas.
#ifndef GYMRPC_ENVS_TOY_TEXT_TAXI_RENDER_H_
#define GYMRPC_ENVS_TOY_TEXT_TAXI_RENDER_H_

#include "common/tensor.h"
#include "envs/toy_text/taxi.h"

namespace gymrpc::envs {

// A (350, 550, 3) uint8 frame with Gymnasium's layout: the map's 7 x 11 characters as 50x50
// pixel cells, grey road everywhere, a dark median bar on the walls ('|') and the edges ('-');
// each stand's cell in its colour (R red, G green, Y yellow, B blue) at half strength, 10 pixels
// lower than its map cell as Gymnasium blits it; the waiting passenger at their stand, the
// destination as a building half a cell above its stand, and the taxi at its cell, facing
// `facing` (0 South, 1 North, 2 East, 3 West), drawn before or after the destination in
// Gymnasium's order. Gymnasium blits pictures (its img/*.png) where this draws plain shapes, so
// the frames agree in size, layout and colours, not pixel for pixel.
Tensor RenderTaxiFrame(const TaxiState& state, int facing);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TOY_TEXT_TAXI_RENDER_H_
