// A* on a costmap: 8-connected, cost-aware, octile heuristic. A step between neighbouring
// cells costs its length (res or res * sqrt 2) times (1 + w * c / 252), c the cost of the cell
// entered; cells with cost >= 253 (inscribed, lethal) are blocked and unknown (255) counts as
// free. The heuristic (octile distance, multiplier 1) never overestimates, so the path is
// optimal; with `heuristic` off the same search is Dijkstra's algorithm. A blocked goal fails
// the search unless `goal_tolerance` > 0: then the plan ends at the unblocked cell nearest to the
// goal within that distance (move_base's global planner calls it default_tolerance).
#pragma once

#include <vector>

#include "core/grid2d.h"
#include "core/options.h"

namespace imaginav::planning {

struct AStarOptions {
  double cost_weight = 2.0;  // w, [0, 100]
  bool heuristic = true;     // off: Dijkstra
  bool smooth = false;       // shortcut the path where the straight line stays as cheap
  // A blocked goal: plan to the unblocked cell whose centre is nearest to it within this
  // distance [m], [0, 1]; ties go to the first in row-major order. 0: the goal's cell only.
  double goal_tolerance = 0.0;
  void Declare(OptionTable& t);
  void Validate() const;
};

enum class PlanStatus { kOk, kStartBlocked, kGoalBlocked, kOutOfMap, kNoPath };
const char* StatusName(PlanStatus s);

struct Plan {
  PlanStatus status = PlanStatus::kNoPath;
  // Cell centres from the start to the goal's cell (or the one goal_tolerance chose), world frame.
  std::vector<Point2> path;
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
