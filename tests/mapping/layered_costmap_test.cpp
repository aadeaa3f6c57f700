#include "mapping/layered_costmap.h"

#include <gtest/gtest.h>

namespace imaginav::mapping {
namespace {

// A 4 m x 4 m grid at 0.05 m with a wall column at x in [1.0, 1.1).
Grid8 Walls() {
  Grid8 g(80, 80, 0.05, Point2(0, 0), 0);
  for (int iy = 0; iy < 80; ++iy)
    for (int ix = 20; ix < 22; ++ix) g.at(ix, iy) = 1;
  return g;
}

unsigned char CostAt(const Grid8& g, double x, double y) {
  const Eigen::Vector2i c = g.WorldToCell(Point2(x, y));
  return g.at(c.x(), c.y());
}

// An imagination window with a 0.5 m square occupied around (3, 2).
void ImagineSquare(FusedMap& fused) {
  Grid8 occ(40, 40, 0.05, Point2(2.0, 1.0), 0);
  GridF mask(40, 40, 0.05, Point2(2.0, 1.0), 1.f);
  for (int iy = 15; iy < 25; ++iy)
    for (int ix = 15; ix < 25; ++ix) occ.at(ix, iy) = 1;
  for (int k = 0; k < 3; ++k) fused.InsertImagination(occ, mask);
}

// The episode's four layers: walls, the fused map's two slices, keep-out zones (off).
struct Layers {
  explicit Layers(const FusedMap& fused) : c(Walls(), CostmapOptions{}) {
    c.Add(std::make_unique<GridLayer>("walls", Walls()), LayerMode::kLethal);
    c.Add(std::make_unique<FusedLayer>("laser", fused, FusedLayer::Slice::kLaser),
          LayerMode::kLethal);
    c.Add(std::make_unique<FusedLayer>("imagination", fused, FusedLayer::Slice::kImagination),
          LayerMode::kLethal);
    keep_out = &c.Add(std::make_unique<KeepOutLayer>("keep_out"), LayerMode::kOff);
  }
  LayeredCostmap c;
  KeepOutLayer* keep_out;
};

TEST(LayeredCostmap, StaticLayerInflatesWithRosCosts) {
  FusedMap fused;
  const Layers layers(fused);
  const LayeredCostmap& c = layers.c;
  EXPECT_EQ(c.Obstacles().data(), Walls().data());
  const Grid8 g = c.Global();
  EXPECT_EQ(CostAt(g, 1.05, 2.0), kLethalCost);
  EXPECT_EQ(CostAt(g, 1.175, 2.0), kInscribedCost);  // within the 0.105 m inscribed radius
  const unsigned char mid = CostAt(g, 1.325, 2.0);
  EXPECT_GT(mid, kFreeCost);
  EXPECT_LT(mid, kInscribedCost);
  EXPECT_EQ(CostAt(g, 3.0, 2.0), kFreeCost);
}

TEST(LayeredCostmap, ALayerIsLethalSoftOrOff) {
  FusedMap fused;
  ImagineSquare(fused);
  Layers layers(fused);
  LayeredCostmap& c = layers.c;
  EXPECT_EQ(CostAt(c.Global(), 3.0, 2.0), kLethalCost);
  EXPECT_EQ(c.Obstacles().at(60, 40), 1);
  c.SetMode("imagination", LayerMode::kOff);
  EXPECT_EQ(CostAt(c.Global(), 3.0, 2.0), kFreeCost);
  c.SetMode("imagination", LayerMode::kSoft);
  EXPECT_EQ(c.mode("imagination"), LayerMode::kSoft);
  const Grid8 soft = c.Global();
  EXPECT_EQ(CostAt(soft, 3.0, 2.0), kMaxNonLethalCost);  // crossable, at the highest cost
  EXPECT_EQ(CostAt(soft, 1.05, 2.0), kLethalCost);       // walls stay lethal
  EXPECT_EQ(c.Cells("imagination").at(60, 40), 1);       // whatever the mode
  EXPECT_EQ(c.Obstacles().at(60, 40), 0);
  EXPECT_DEATH_IF_SUPPORTED(c.SetMode("nothing", LayerMode::kOff), "layer");
}

TEST(LayeredCostmap, KeepOutZonesBlockOnlyWhenOnAndClear) {
  FusedMap fused;
  Layers layers(fused);
  LayeredCostmap& c = layers.c;
  layers.keep_out->Add(Point2(3.0, 3.0), 0.3);
  EXPECT_EQ(CostAt(c.Global(), 3.0, 3.0), kFreeCost);
  c.SetMode("keep_out", LayerMode::kLethal);
  EXPECT_EQ(CostAt(c.Global(), 3.0, 3.0), kLethalCost);
  EXPECT_EQ(CostAt(c.Global(), 3.0, 3.28), kLethalCost);
  // The local window does not see keep-out zones.
  const GridF local = c.LocalDistance(Point2(3.0, 3.0), 1.0);
  const Eigen::Vector2i p = local.WorldToCell(Point2(3.01, 3.01));
  EXPECT_GT(local.at(p.x(), p.y()), 0.3);
  layers.keep_out->Clear();
  EXPECT_EQ(CostAt(c.Global(), 3.0, 3.0), kFreeCost);
}

TEST(LayeredCostmap, LocalWindowDistanceField) {
  FusedMap fused;
  ImagineSquare(fused);
  Layers layers(fused);
  LayeredCostmap& c = layers.c;
  const GridF with = c.LocalDistance(Point2(2.0, 2.0), 2.0);
  c.SetMode("imagination", LayerMode::kSoft);  // a soft layer is not an obstacle locally
  const GridF without = c.LocalDistance(Point2(2.0, 2.0), 2.0);
  EXPECT_EQ(with.width(), 40);
  const Eigen::Vector2i p = with.WorldToCell(Point2(2.51, 2.01));
  const double x = with.CellCenter(p.x(), p.y()).x();
  // Centre to centre: the wall's last cell centre is x = 1.075, the imagined square's first 2.775.
  EXPECT_NEAR(without.at(p.x(), p.y()), x - 1.075, 1e-5);
  EXPECT_NEAR(with.at(p.x(), p.y()), 2.775 - x, 1e-5);
}

}  // namespace
}  // namespace imaginav::mapping
