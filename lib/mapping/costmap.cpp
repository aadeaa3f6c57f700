#include "mapping/costmap.h"

#include <cmath>

#include "core/distance.h"
#include "core/options.h"

namespace imaginav::mapping {

void CostmapOptions::Declare(OptionTable& t) {
  t.Number("inscribed_radius", inscribed_radius, "m", Range::NonNegative(),
           "cells within this of an obstacle are blocked (the global costmap's is at least "
           "band.min_obstacle_dist)")
      .DerivedFrom("robot.radius")
      .Number("inflation_radius", inflation_radius, "m", Range::NonNegative(),
              "inflation radius; >= the inscribed radius")
      .Number("cost_scaling", cost_scaling, "1/m", Range::Positive(), "inflation decay k");
}

void CostmapOptions::Validate() const {
  const std::string o = "costmap options";
  ValidateDeclared(*this, o);
  if (inflation_radius < inscribed_radius)
    throw ValidationError(o, "inflation_radius", FormatValue(inflation_radius),
                          "must be >= inscribed_radius");
}

unsigned char InflatedCost(double d, const CostmapOptions& o) {
  if (d <= 0.0) return kLethalCost;
  if (d <= o.inscribed_radius) return kInscribedCost;
  if (d > o.inflation_radius) return kFreeCost;
  return static_cast<unsigned char>(
      std::lround(252.0 * std::exp(-o.cost_scaling * (d - o.inscribed_radius))));
}

GridF DistanceField(const Grid8& lethal) {
  GridF out = DistanceToSetCells(lethal);
  const float res = static_cast<float>(lethal.resolution());
  for (auto& v : out.data()) v *= res;
  return out;
}

Grid8 Inflate(const Grid8& lethal, const CostmapOptions& o) {
  o.Validate();
  const GridF dist = DistanceField(lethal);
  Grid8 cost(lethal.width(), lethal.height(), lethal.resolution(), lethal.origin(), kFreeCost);
  for (size_t i = 0; i < cost.size(); ++i) cost.data()[i] = InflatedCost(dist.data()[i], o);
  return cost;
}

Grid8 WindowAround(const Point2& center, double size_m, double resolution) {
  const int n = static_cast<int>(std::lround(size_m / resolution));
  return Grid8(n, n, resolution, CenteredWindowOrigin(center, n, resolution), 0);
}

}  // namespace imaginav::mapping
