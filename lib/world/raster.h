// Rasterisation of map layers onto Grid2D: a cell is occupied when its centre lies inside (or on
// the boundary of) a shape of the layer. Circles are tested exactly (distance <= r).
#pragma once

#include "core/grid2d.h"
#include "world/map.h"

namespace imaginav::world {

enum class Layer { kWalls, kLegs, kTops, kFootprints };
enum class ClassFilter { kAll, kTables, kChairs };

// Sets `value` in every cell of `grid` whose centre lies inside `shape`.
void RasteriseShape(const Shape& shape, Grid8& grid, unsigned char value = 1);

// Sets `value` for every shape of `layer` (objects filtered by class; walls ignore the filter).
void RasteriseLayer(const Map& map, Layer layer, Grid8& grid, unsigned char value = 1,
                    ClassFilter filter = ClassFilter::kAll);

// A grid covering the map's whole extent (walls included) at `resolution`, with its origin on
// a multiple of the resolution so that its cells line up with every egocentric window.
Grid8 MapGrid(const Map& map, double resolution);

// Walls and legs occupied (kOccOccupied), everything else free: the map_server map.
Grid8 OccupancyMap(const Map& map, double resolution);

}  // namespace imaginav::world
