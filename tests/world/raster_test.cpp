#include "world/raster.h"

#include <gtest/gtest.h>

#include <random>

#include "core/io.h"
#include "test_util.h"

namespace imaginav::world {
namespace {

int Count(const Grid8& g) {
  int n = 0;
  for (auto v : g.data()) n += v != 0;
  return n;
}

TEST(Raster, CellIsOccupiedWhenItsCentreIsInside) {
  Grid8 g(10, 10, 0.1, Point2(0, 0), 0);
  RasteriseShape(Shape::Box(0.1, 0.1, 0.35, 0.3), g);  // centres 0.15, 0.25 in x; 0.15, 0.25 in y
  EXPECT_EQ(Count(g), 4);
  EXPECT_EQ(g.at(1, 1), 1);
  EXPECT_EQ(g.at(2, 2), 1);
  EXPECT_EQ(g.at(3, 1), 0);
}

TEST(Raster, AreasOfBoxesAndCirclesWithinOneCellPerimeter) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(1.0, 4.0), size(0.05, 0.9), ang(-M_PI, M_PI);
  const double res = 0.05;
  for (int i = 0; i < 200; ++i) {
    Grid8 g(120, 120, res, Point2(0, 0), 0);
    Shape s;
    if (i % 2) {
      s = Shape::Circle({pos(rng), pos(rng)}, size(rng));
    } else {
      const double w = size(rng), h = size(rng);
      s = Shape::Box(-w / 2, -h / 2, w / 2, h / 2).Transformed({pos(rng), pos(rng), ang(rng)});
    }
    RasteriseShape(s, g);
    const double perimeter = s.kind == Shape::Kind::kCircle ? 2 * M_PI * s.radius : [&] {
      double p = 0;
      for (size_t k = 0; k < s.vertices.size(); ++k)
        p += (s.vertices[(k + 1) % s.vertices.size()] - s.vertices[k]).norm();
      return p;
    }();
    EXPECT_NEAR(Count(g) * res * res, s.Area(), perimeter * res) << "shape " << i;
  }
}

TEST(Raster, LayersAndClassFilters) {
  const Map m = Map::Load(testing::SourcePath("maps/test/scenario6.yaml"));
  Grid8 legs = MapGrid(m, 0.05), tops = legs, foot = legs, tables = legs, chairs = legs;
  RasteriseLayer(m, Layer::kLegs, legs);
  RasteriseLayer(m, Layer::kTops, tops);
  RasteriseLayer(m, Layer::kFootprints, foot);
  RasteriseLayer(m, Layer::kFootprints, tables, 1, ClassFilter::kTables);
  RasteriseLayer(m, Layer::kFootprints, chairs, 1, ClassFilter::kChairs);
  for (size_t i = 0; i < foot.size(); ++i) {
    ASSERT_EQ(foot.data()[i], legs.data()[i] | tops.data()[i]);
    ASSERT_EQ(foot.data()[i], tables.data()[i] | chairs.data()[i]);
  }
  EXPECT_GT(Count(tables), 0);
  EXPECT_GT(Count(chairs), 0);
  // The grid lies on the 0.05 m lattice and covers the walls.
  EXPECT_NEAR(std::remainder(legs.origin().x(), 0.05), 0.0, 1e-9);
  EXPECT_TRUE(legs.Extent().ContainsBox(m.extent()));
}

TEST(Raster, OccupancyMapHasWallsAndLegsOnly) {
  const Map m = Map::Load(testing::SourcePath("maps/test/scenario8.yaml"));
  const Grid8 occ = OccupancyMap(m, 0.05);
  const auto cell = [&](double x, double y) {
    const auto c = occ.WorldToCell({x, y});
    return occ.at(c.x(), c.y());
  };
  EXPECT_EQ(cell(-5.0, 0.0), kOccOccupied);  // wall
  const auto& leg = m.objects()[0].legs[0];
  const Point2 lc = (leg.Bounds().min + leg.Bounds().max) / 2;
  EXPECT_EQ(cell(lc.x(), lc.y()), kOccOccupied);
  EXPECT_EQ(cell(m.objects()[0].pose.x, m.objects()[0].pose.y), kOccFree);  // under the top
}

}  // namespace
}  // namespace imaginav::world
