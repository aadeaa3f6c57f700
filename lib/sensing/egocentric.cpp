#include "sensing/egocentric.h"

#include <algorithm>
#include <cmath>

#include "core/distance.h"
#include "sensing/traversal.h"
#include "world/raster.h"

namespace imaginav::sensing {

Point2 WindowOrigin(const Point2& robot, int size, double res) {
  return CenteredWindowOrigin(robot, size, res);
}

Grid8 MakeWindow(const Point2& robot, int size, unsigned char fill) {
  return Grid8(size, size, kEgoResolution, WindowOrigin(robot, size), fill);
}

namespace {

// Marks kFree in every cell the segment from `s` along unit `d` for length `len` (all in cell
// units of the grid) crosses, stopping at the grid border.
void TraverseFree(Grid8& g, double sx, double sy, double dx, double dy, double len) {
  TraverseCells(sx, sy, dx, dy, len, [&g](int ix, int iy) {
    if (!g.InBounds(ix, iy)) return false;
    unsigned char& c = g.at(ix, iy);
    if (c == kUnknown) c = kFree;
    return true;
  });
}

}  // namespace

Label ReturnLabel(const Beam& b) {
  return b.kind == HitKind::kWall ? kWall : b.cls == world::ObjectClass::kChair ? kChair : kTable;
}

Grid8 ObservationGrid(const Scan& scan, int size) {
  Grid8 g = MakeWindow(scan.pose.position(), size, kUnknown);
  const double res = g.resolution();
  const double sx = (scan.pose.x - g.origin().x()) / res;
  const double sy = (scan.pose.y - g.origin().y()) / res;
  for (const Beam& b : scan.beams) {
    if (b.range == -HUGE_VAL) continue;
    const double a = scan.pose.theta + b.angle;
    const double len = (b.valid() ? b.range : scan.options.range_max) / res;
    TraverseFree(g, sx, sy, std::cos(a), std::sin(a), len);
  }
  for (const Beam& b : scan.beams) {
    if (!b.valid() || b.kind == HitKind::kNone) continue;
    const double a = scan.pose.theta + b.angle;
    const Point2 hit = scan.pose.position() + b.range * Point2(std::cos(a), std::sin(a));
    const Eigen::Vector2i c = g.WorldToCell(hit);
    if (!g.InBounds(c.x(), c.y())) continue;
    const Label l = ReturnLabel(b);
    unsigned char& cell = g.at(c.x(), c.y());
    if (cell < kWall || l > cell) cell = l;
  }
  return g;
}

Grid8 EmbedObservation(const Grid8& observed, int size) {
  IMAGINAV_CHECK(size >= observed.width() && (size - observed.width()) % 2 == 0,
                 "window must grow by an even number of cells");
  const int off = (size - observed.width()) / 2;
  const Point2 origin = observed.origin() - Point2::Constant(off * observed.resolution());
  Grid8 g(size, size, observed.resolution(), origin, kUnknown);
  for (int iy = 0; iy < observed.height(); ++iy)
    for (int ix = 0; ix < observed.width(); ++ix) g.at(ix + off, iy + off) = observed.at(ix, iy);
  return g;
}

Grid8 ObjectHits(const Grid8& labels) {
  Grid8 g(labels.width(), labels.height(), labels.resolution(), labels.origin(), 0);
  for (size_t i = 0; i < g.size(); ++i)
    g.data()[i] = labels.data()[i] == kChair || labels.data()[i] == kTable;
  return g;
}

Grid8 GroundTruth(const world::Map& map, const Point2& robot, int size, bool extended) {
  if (!extended) {
    Grid8 g = MakeWindow(robot, size, 0);
    world::RasteriseLayer(map, world::Layer::kFootprints, g, 1);
    return g;
  }
  const int pad = kExtendPixels;
  const Grid8 inner = MakeWindow(robot, size, 0);
  Grid8 padded(size + 2 * pad, size + 2 * pad, inner.resolution(),
               inner.origin() - Point2::Constant(pad * inner.resolution()), 0);
  world::RasteriseLayer(map, world::Layer::kFootprints, padded, 1);
  // Distance of every cell to the nearest footprint cell (exact Euclidean, in cells).
  const GridF dist = DistanceToSetCells(padded);
  Grid8 g = inner;
  for (int iy = 0; iy < size; ++iy)
    for (int ix = 0; ix < size; ++ix) g.at(ix, iy) = dist.at(ix + pad, iy + pad) <= pad + 1e-4f;
  return g;
}

Grid8 WallMask(const world::Map& map, const Point2& robot, int size) {
  Grid8 g = MakeWindow(robot, size, 0);
  world::RasteriseLayer(map, world::Layer::kWalls, g, 1);
  return g;
}

void OneHot(const Grid8& labels, float* out) {
  const size_t n = labels.size();
  std::fill(out, out + n * kNumChannels, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char l = labels.data()[i];
    IMAGINAV_CHECK(l < kNumChannels, "label out of range");
    out[l * n + i] = 1.0f;
  }
}

std::vector<float> OneHot(const Grid8& labels) {
  std::vector<float> out(labels.size() * kNumChannels);
  OneHot(labels, out.data());
  return out;
}

}  // namespace imaginav::sensing
