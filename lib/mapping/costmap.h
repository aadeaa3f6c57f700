// Costmaps with ROS costmap_2d values: 0 free, 1..252 inflated, 253 inscribed, 254 lethal,
// 255 unknown (imaginav plans through unknown as free, so it does not write 255 itself).
// Inflation: a cell at distance d from the nearest lethal cell (centre to centre, exact
// Euclidean distance transform from OpenCV) costs 254 at d = 0, 253 for d <= r_inscribed,
// 252 * exp(-k (d - r_inscribed)) for d <= inflation_radius, and 0 beyond.
#pragma once

#include "core/grid2d.h"
#include "core/robot.h"

namespace imaginav::mapping {

constexpr unsigned char kFreeCost = 0;
constexpr unsigned char kMaxNonLethalCost = 252;  // the highest cost A* still crosses
constexpr unsigned char kInscribedCost = 253;
constexpr unsigned char kLethalCost = 254;
constexpr unsigned char kUnknownCost = 255;

struct CostmapOptions {
  double inscribed_radius = RobotDescription{}.radius;  // the robot radius [m], >= 0
  double inflation_radius = 0.35;                       // [m], >= inscribed_radius
  double cost_scaling = 8.0;                            // k [1/m], > 0
  void Declare(OptionTable& t);
  void Validate() const;
  // The inscribed radius is the robot's.
  void ApplyRobot(const RobotDescription& robot) { inscribed_radius = robot.radius; }
};

// Cost of a cell at distance d [m] from the nearest lethal cell.
unsigned char InflatedCost(double d, const CostmapOptions& o);

// `lethal`: 1 where an obstacle is. Returns the inflated costmap of the same geometry.
Grid8 Inflate(const Grid8& lethal, const CostmapOptions& o);

// Distance [m] from every cell to the nearest lethal cell (HUGE_VAL-like large values when none).
GridF DistanceField(const Grid8& lethal);

// A rolling window of `size_m` x `size_m` around `center`, on the global lattice of `like`.
Grid8 WindowAround(const Point2& center, double size_m, double resolution);

}  // namespace imaginav::mapping
