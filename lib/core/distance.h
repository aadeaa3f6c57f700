// Exact Euclidean distance transform of a grid (OpenCV, DIST_L2 with the precise mask).
#pragma once

#include "core/grid2d.h"

namespace imaginav {

// For every cell, the distance in cells from its centre to the centre of the nearest non-zero
// cell of `set` (0 on the set). With an empty set the values are large.
GridF DistanceToSetCells(const Grid8& set);

}  // namespace imaginav
