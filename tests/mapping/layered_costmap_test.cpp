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

namespace imaginav::mapping {
namespace {

// A hand-made imagination of known probability: a 1 m square imagined once (p = 0.7), a second
// 1 m square imagined three times (p = 0.93, above the lethal level 0.9). The documented costs:
// once imagined, cost_max * L(0.7) / L(0.9) = 200 * 0.847 / 2.197 = 77; three times, lethal
// farther than the truth margin from the imagination's free cells (254 in the costmap), the
// margin itself graded at cost_max (200); around the graded cells their inflation
// c * exp(-k d) up to the layer's radius; a model without margin keeps every confident cell
// lethal; the lethal mode of the paper makes both squares lethal.
TEST(ImaginationCostLayer, AHandMadeImaginationGivesTheDocumentedCosts) {
  FusedMap fused;
  // Each window holds its square only (x in [0.5, 1.5) and [3, 4), y in [1, 2)), so that one
  // does not clear the other.
  const Grid8 once(20, 20, 0.05, Point2(0.5, 1.0), 1), thrice(20, 20, 0.05, Point2(3.0, 1.0), 1);
  const GridF mask(20, 20, 0.05, Point2(0.5, 1.0), 1.f), mask3(20, 20, 0.05, Point2(3.0, 1.0), 1.f);
  fused.InsertImagination(once, mask);
  for (int k = 0; k < 3; ++k) fused.InsertImagination(thrice, mask3);
  EXPECT_NEAR(fused.Probability(FusedMap::Slice::kImagination, {1.0, 1.5}), 0.7, 1e-3);
  EXPECT_GT(fused.Probability(FusedMap::Slice::kImagination, {3.5, 1.5}), 0.9);

  const Grid8 lattice(100, 60, 0.05, Point2(0.0, 0.0), 0);
  CostmapOptions global;
  global.inscribed_radius = 0.15;
  ImaginationCostOptions o;  // lethal at 0.9, cost_max 200, radius 0.3, k 8
  auto costs_with = [&](double margin) {
    LayeredCostmap c(lattice, global);
    c.Add(std::make_unique<ImaginationCostLayer>("imagination", fused, o, margin),
          LayerMode::kLethal);
    return c.Global();
  };
  const Grid8 ext = costs_with(0.25);
  const double l07 = std::log(0.7 / 0.3), l09 = std::log(0.9 / 0.1);
  const int graded = static_cast<int>(std::lround(200.0 * l07 / l09));
  EXPECT_EQ(graded, 77);
  EXPECT_EQ(CostAt(ext, 1.0, 1.5), graded);      // inside the square imagined once
  EXPECT_EQ(CostAt(ext, 0.525, 1.025), graded);  // its corner cell: graded, not lethal
  // Outside it, the graded cost decays: 0.1 m from its edge, 77 * exp(-8 * 0.1) at level 2 of 4
  // (the levels are cost_max / 4 apart: cells below 100 inflate from the 50 level).
  const unsigned char beside = CostAt(ext, 0.425, 1.5);  // 0.075 m left of the edge cells' centres
  EXPECT_GT(beside, 0);
  EXPECT_LT(beside, graded);
  EXPECT_EQ(CostAt(ext, 0.0, 0.2), 0);  // beyond the radius
  // The square imagined three times: lethal in its core, 0.3 m and more inside its edge.
  EXPECT_EQ(CostAt(ext, 3.5, 1.5), kLethalCost);
  EXPECT_EQ(CostAt(ext, 3.025, 1.5), 200);  // the margin: graded at cost_max
  EXPECT_GE(CostAt(ext, 3.225, 1.5), 200);  // within the lethal core's inflation
  // Without a margin (a model of the footprint truth) the whole confident square is lethal.
  const Grid8 plain = costs_with(0.0);
  EXPECT_EQ(CostAt(plain, 3.025, 1.5), kLethalCost);
  EXPECT_EQ(CostAt(plain, 1.0, 1.5), graded);
  // Every cell stays crossable except the lethal core and its inscribed ring.
  for (size_t i = 0; i < ext.size(); ++i) EXPECT_NE(ext.data()[i], kUnknownCost);
  // The paper's lethal imagination: both squares lethal.
  LayeredCostmap lethal(lattice, global);
  lethal.Add(std::make_unique<FusedLayer>("imagination", fused, FusedLayer::Slice::kImagination),
             LayerMode::kLethal);
  const Grid8 paper = lethal.Global();
  EXPECT_EQ(CostAt(paper, 1.0, 1.5), kLethalCost);
  EXPECT_EQ(CostAt(paper, 3.025, 1.5), kLethalCost);
  // The level below the threshold: nothing.
  ImaginationCostLayer layer("imagination", fused, o, 0.25);
  EXPECT_EQ(layer.GradedCost(0.0), 0.0);
  EXPECT_NEAR(layer.GradedCost(l07), 200.0 * l07 / l09, 1e-9);
  EXPECT_EQ(layer.GradedCost(5.0), 200.0);
}

}  // namespace
}  // namespace imaginav::mapping
