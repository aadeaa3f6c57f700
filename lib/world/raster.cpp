#include "world/raster.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>

#include "core/io.h"

namespace imaginav::world {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Range of cell indices whose centres lie in [lo, hi] along one axis.
void CellRange(double lo, double hi, double origin, double res, int n, int* first, int* last) {
  *first = std::max(0, static_cast<int>(std::ceil((lo - origin) / res - 0.5)));
  *last = std::min(n - 1, static_cast<int>(std::floor((hi - origin) / res - 0.5)));
}

}  // namespace

void RasteriseShape(const Shape& shape, Grid8& grid, unsigned char value) {
  const Box2 b = shape.Bounds();
  int x0, x1, y0, y1;
  CellRange(b.min.x(), b.max.x(), grid.origin().x(), grid.resolution(), grid.width(), &x0, &x1);
  CellRange(b.min.y(), b.max.y(), grid.origin().y(), grid.resolution(), grid.height(), &y0, &y1);
  if (x0 > x1 || y0 > y1) return;
  if (shape.kind == Shape::Kind::kCircle) {
    const double r2 = shape.radius * shape.radius;
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        if ((grid.CellCenter(ix, iy) - shape.center).squaredNorm() <= r2) grid.at(ix, iy) = value;
    return;
  }
  std::vector<K::Point_2> poly;
  poly.reserve(shape.vertices.size());
  for (const auto& v : shape.vertices) poly.emplace_back(v.x(), v.y());
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const Point2 c = grid.CellCenter(ix, iy);
      if (CGAL::bounded_side_2(poly.begin(), poly.end(), K::Point_2(c.x(), c.y()), K()) !=
          CGAL::ON_UNBOUNDED_SIDE)
        grid.at(ix, iy) = value;
    }
}

void RasteriseLayer(const Map& map, Layer layer, Grid8& grid, unsigned char value,
                    ClassFilter filter) {
  if (layer == Layer::kWalls) {
    for (const auto& w : map.walls()) RasteriseShape(w, grid, value);
    return;
  }
  const Box2 window = grid.Extent();
  for (const auto& o : map.objects()) {
    if (filter == ClassFilter::kTables && o.cls != ObjectClass::kTable) continue;
    if (filter == ClassFilter::kChairs && o.cls != ObjectClass::kChair) continue;
    if (!window.Intersects(o.bounds)) continue;
    if (layer == Layer::kLegs || layer == Layer::kFootprints)
      for (const auto& s : o.legs) RasteriseShape(s, grid, value);
    if (layer == Layer::kTops || layer == Layer::kFootprints)
      for (const auto& s : o.top) RasteriseShape(s, grid, value);
  }
}

Grid8 MapGrid(const Map& map, double resolution) {
  const Box2& e = map.extent();
  const Point2 origin(std::floor(e.min.x() / resolution) * resolution,
                      std::floor(e.min.y() / resolution) * resolution);
  const int w = static_cast<int>(std::ceil((e.max.x() - origin.x()) / resolution - 1e-9));
  const int h = static_cast<int>(std::ceil((e.max.y() - origin.y()) / resolution - 1e-9));
  return Grid8(w, h, resolution, origin, 0);
}

Grid8 OccupancyMap(const Map& map, double resolution) {
  Grid8 g = MapGrid(map, resolution);
  g.Fill(kOccFree);
  RasteriseLayer(map, Layer::kWalls, g, kOccOccupied);
  RasteriseLayer(map, Layer::kLegs, g, kOccOccupied);
  return g;
}

}  // namespace imaginav::world
