// A* on a costmap: 8-connected, cost-aware, octile heuristic. A step between neighbouring
// cells costs its length (res or res * sqrt 2) times (1 + w * c / 252), c the cost of the cell
// entered; cells with cost >= 253 (inscribed, lethal) are blocked and unknown (255) counts as
// free. The heuristic (octile distance, multiplier 1) never overestimates, so the path is
// optimal; with `heuristic` off the same search is Dijkstra's algorithm.
#pragma once

#include <vector>

#include "core/grid2d.h"
#include "core/options.h"

namespace imaginav::planning {

struct AStarOptions {
  double cost_weight = 2.0;  // w, [0, 100]
  bool heuristic = true;     // off: Dijkstra
  bool smooth = false;       // shortcut the path where the straight line stays as cheap
  void Declare(OptionTable& t);
  void Validate() const;
};

enum class PlanStatus { kOk, kStartBlocked, kGoalBlocked, kOutOfMap, kNoPath };
const char* StatusName(PlanStatus s);

struct Plan {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Point2> path;  // cell centres from start to goal (world frame)
  std::vector<Eigen::Vector2i> cells;
  double cost = 0.0;  // accumulated step cost
  size_t expanded = 0;
};

Plan PlanPath(const Grid8& costmap, const Point2& start, const Point2& goal,
              const AStarOptions& options = {});

// Accumulated cost of a cell path under the same step model (used to check optimality).
double PathCost(const Grid8& costmap, const std::vector<Eigen::Vector2i>& cells,
                double cost_weight);

}  // namespace imaginav::planning
