// FusedMap: one octomap::OcTree at 0.05 m holding two horizontal slices of voxels:
//  - the laser slice, the voxel layer containing the laser height (default 0.2 m): scan returns
//    are hits, the cells their beams cross are misses; beams without return only clear, up to
//    max range (OctoMap's insertPointCloud with its default sensor model and clamping);
//  - the imagination slice, the voxel layer just above: object footprints the laser cannot see.
// Laser misses never touch the imagination slice: a beam passing under a table top clears the
// floor but not the imagined top. Imagination updates are log-odds updates with their own
// probabilities and clamping: cells the model calls occupied gain log(p_hit / (1 - p_hit)),
// cells it calls free where the Gaussian mask exceeds `imagination_mask_min` lose
// log(p_miss / (1 - p_miss)), so a wrong imagination from afar is corrected from nearby.
// Points and origins lie at the centre height of their slice (voxel boundaries lie on
// multiples of the resolution). The fused occupancy is occupied where either slice is.
#pragma once

#include <memory>
#include <vector>

#include "core/grid2d.h"
#include "core/options.h"

namespace imaginav::mapping {

struct FusedMapOptions {
  double resolution = 0.05;             // voxel size [m], (0, 1]
  double laser_height = 0.2;            // height of the laser [m], [0, 10]
  double laser_hit = 0.7;               // P(occupied | return), (0.5, 1)
  double laser_miss = 0.4;              // P(occupied | crossed), (0, 0.5)
  double laser_clamp_min = 0.1192;      // clamping of the laser slice, (0, 0.5)
  double laser_clamp_max = 0.971;       // (0.5, 1)
  double max_range = 3.5;               // beams without return clear up to here [m], > 0
  double imagination_hit = 0.7;         // P(occupied | imagined occupied), (0.5, 1)
  double imagination_miss = 0.4;        // P(occupied | imagined free inside the mask), (0, 0.5)
  double imagination_clamp_min = 0.12;  // (0, 0.5)
  double imagination_clamp_max = 0.97;  // (0.5, 1)
  double imagination_mask_min = 0.05;   // free cells count only where mask > this, [0, 1)
  double occupancy_threshold = 0.5;     // occupied above this probability, (0, 1)

  void Declare(OptionTable& t);
  void Validate() const;
};

class FusedMap {
 public:
  explicit FusedMap(FusedMapOptions options = {});
  ~FusedMap();
  FusedMap(FusedMap&&) noexcept;
  const FusedMapOptions& options() const { return options_; }

  // One scan from `origin` (x, y; the heading is not needed): `hits` are return points,
  // `clear_ends` the end points (at max range) of beams without return.
  void InsertScan(const Point2& origin, const std::vector<Point2>& hits,
                  const std::vector<Point2>& clear_ends);
  // One post-processed imagination window: `occupied` (0/1) and `mask` share one geometry.
  void InsertImagination(const Grid8& occupied, const GridF& mask);

  enum class Slice { kLaser, kImagination };
  // Occupancy probability of the cell containing p (0.5 when never observed).
  double Probability(Slice slice, const Point2& p) const;
  bool Known(Slice slice, const Point2& p) const;
  double LogOdds(Slice slice, const Point2& p) const;  // 0 when unknown

  // Occupancy over a grid's geometry: 1 where the laser slice, the imagination slice (when
  // `imagination`) or either is occupied; unknown cells are 0. Painted from the tree's leaves.
  void Rasterize(Grid8& grid, bool laser, bool imagination) const;
  // The same, setting the occupied cells to 1 and leaving the others as they are.
  void Mark(Grid8& grid, bool laser, bool imagination) const;
  // The log-odds of one slice over a grid's geometry (0 where never observed): the voxel that
  // contains each cell's centre.
  void LogOddsGrid(GridF& grid, Slice slice) const;
  // ROS occupancy (nav_msgs/OccupancyGrid) over a grid's geometry, row 0 at the bottom: 100 where
  // either slice is occupied (as Rasterize), 0 where a slice has observed the cell, -1 where
  // neither has. With the dense mirror a cell whose log-odds are exactly 0 reads as unobserved.
  std::vector<signed char> Occupancy(const Grid8& geometry) const;
  // Keeps a dense copy of both slices over `box` (set before the first insertion), so that
  // Rasterize reads cells instead of walking the tree; results are the same either way.
  void SetExtent(const Box2& box);

  size_t NodeCount() const;

 private:
  struct Impl;
  FusedMapOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace imaginav::mapping
