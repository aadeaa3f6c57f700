// The layered costmap of an episode (after Nav2's layered costmap). Layers, bottom to top:
//   static       the walls, known in advance like a static map (0/1 over the whole map)
//   laser        the fused map's laser slice
//   imagination  the fused map's imagination slice: lethal, or soft at kMaxNonLethalCost so that a
//                fallback plan crosses as little imagination as it must
//   keep-out     disks the supervisor blocks for the global planner where the robot stalled
// It produces the inflated global costmap for A* (ROS cost values, costmap.h) on the walls'
// grid, and the local rolling window's distance field for the local planner.
#pragma once

#include "core/grid2d.h"
#include "mapping/costmap.h"
#include "mapping/fused_map.h"

namespace imaginav::mapping {

class LayeredCostmap {
 public:
  enum class Imagination { kIgnore, kLethal, kSoft };

  // `walls`: 0/1 over the map's grid (its geometry is the global costmap's); `fused` must outlive
  // this; `global` are the inflation options of the global costmap.
  LayeredCostmap(Grid8 walls, const FusedMap& fused, CostmapOptions global);

  const Grid8& walls() const { return walls_; }
  const CostmapOptions& global_options() const { return global_; }

  // Keep-out layer: blocks the cells whose centres lie within `radius` of `center`.
  void AddKeepOut(const Point2& center, double radius);
  void ClearKeepOuts();

  // 0/1 obstacles on the walls' grid: walls, the laser slice and, when asked, the imagination.
  Grid8 Obstacles(bool imagination) const;
  // The inflated global costmap. kLethal: imagination is an obstacle; kSoft: obstacles are the
  // laser's, and imagined cells cost at least kMaxNonLethalCost; kIgnore: no imagination.
  // `keep_out` adds the keep-out layer as obstacles (not with kSoft).
  Grid8 Global(Imagination imagination, bool keep_out) const;
  // The imagination slice alone (0/1) on the walls' grid.
  Grid8 ImaginationSlice() const;
  // The local rolling window of side `size_m` around `center` on the global lattice: the
  // distance [m] from each cell to the nearest wall, laser or (when asked) imagined obstacle.
  GridF LocalDistance(const Point2& center, double size_m, bool imagination) const;

 private:
  Grid8 walls_;
  const FusedMap* fused_;
  CostmapOptions global_;
  Grid8 keep_out_;
};

}  // namespace imaginav::mapping
