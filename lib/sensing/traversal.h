// Grid traversal of a ray (Amanatides & Woo, "A fast voxel traversal algorithm", 1987), shared by
// the egocentric observation and the semantic memory.
#pragma once

#include <cmath>

#include "core/grid2d.h"

namespace imaginav::sensing {

// Calls visit(ix, iy) for every cell the segment from `s` along unit `d` for length `len` crosses
// (all in cell units), in order, until `visit` returns false or the segment ends.
template <typename Visit>
void TraverseCells(double sx, double sy, double dx, double dy, double len, Visit&& visit) {
  int ix = static_cast<int>(std::floor(sx + kCellSnap));
  int iy = static_cast<int>(std::floor(sy + kCellSnap));
  const int stx = dx > 0 ? 1 : -1, sty = dy > 0 ? 1 : -1;
  const double tdx = dx != 0 ? 1.0 / std::abs(dx) : HUGE_VAL;
  const double tdy = dy != 0 ? 1.0 / std::abs(dy) : HUGE_VAL;
  double tx = dx != 0 ? ((ix + (stx > 0)) - sx) / dx : HUGE_VAL;
  double ty = dy != 0 ? ((iy + (sty > 0)) - sy) / dy : HUGE_VAL;
  double t = 0.0;
  while (t <= len && visit(ix, iy)) {
    if (tx < ty) {
      t = tx;
      tx += tdx;
      ix += stx;
    } else {
      t = ty;
      ty += tdy;
      iy += sty;
    }
  }
}

}  // namespace imaginav::sensing
