// Dataset generation: robot poses sampled near objects of the given maps, a noisy semantic scan
// at each, its 60 x 60 observation and the four ground truths (60, 60ext, 100, 100ext).
//
// Sample i draws everything from its own generator seeded by (seed, i), so the dataset is the
// same whatever the number of jobs. A pose: pick an object among all objects of all maps (tables
// whose top is longer than 1.5 m weigh `long_table_weight`, rotated objects `rotated_weight`,
// the rest 1), then a point within `max_object_distance` of that object's footprint, inside
// bounds, whose robot disk is clear of every leg, wall and top; a uniform heading. A share
// `hard_share` of the poses is drawn from the hard cases instead, half each: beside a top whose
// legs are all more than 1.2 m away (a long table crossed in its middle: the legs are at the
// window's edge or outside it), and with the object only partly in view (its footprint 1.0 to
// 1.6 m away, the 60 x 60 window reaching 1.5 m). Where a case has no such point, the plain rule
// draws the pose. hard_share 0 and both weights 1 give the uniform rule.
//
// With history (memory_s > 0) a sample is a pose and how the robot got there: the shortest
// collision-free path (8-connected, on the true walls and footprints, the robot disk clear by
// one cell more than its radius) from a start drawn uniformly among the cells `approach_min` to
// `approach_max` metres of path away, driven at `approach_speed` with a scan every
// 1 / scan_rate seconds, the heading along the path (smoothed over 0.3 m). The scans of the
// last memory_s seconds fill a semantic memory (sensing/memory.h); the sample keeps the current
// scan's 60 x 60 and 100 x 100 windows and the memory's 100 x 100 window (dataset version 2).
// The sample's heading is the heading of arrival. A pose without such a path is drawn again,
// from a new object.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/grid2d.h"
#include "core/robot.h"
#include "imagination/dataset_format.h"
#include "sensing/semantic_laser.h"
#include "world/map.h"

namespace imaginav::imagination {

struct DatasetOptions {
  int samples = 10000;               // number of samples [1, 10000000]
  unsigned long long seed = 1;       // master seed
  int jobs = 1;                      // worker threads [1, 256]
  double max_object_distance = 2.0;  // pose distance to the chosen object's footprint [m], > 0
  double robot_radius = RobotDescription{}.radius;  // clearance to legs, walls and tops [m], >= 0
  // The defaults are the uniform rule (evaluation sets use it); make models asks for
  // hard_share 0.5, long_table_weight 3, rotated_weight 2.
  double hard_share = 0.0;         // share of hard-case poses [0, 1]
  double long_table_weight = 1.0;  // weight of tables longer than 1.5 m, >= 1
  double rotated_weight = 1.0;     // weight of rotated objects, >= 1
  sensing::LaserOptions laser;     // the sensor (noise included)
  // History (memory datasets); memory_s 0: none (dataset version 1).
  double memory_s = 0.0;                             // [s], [0, 60]
  double approach_min = 2.0, approach_max = 4.0;     // path length of the approach [m]
  double approach_speed = RobotDescription{}.v_max;  // [m/s], > 0
  double scan_rate = 5.0;                            // scans per second along it, > 0

  // Every field but the seed (core/options.h); the laser is the group "laser".
  void Declare(OptionTable& t);
  void Validate() const;
};

// One sample at a given pose (also used by evaluation).
DatasetSample MakeSample(const world::Map& map, int map_index, const sensing::SemanticLaser& laser,
                         const Pose2& pose, std::mt19937_64& rng);

// The cells where the robot's centre may be on an approach: 1 where the true walls and
// footprints are more than `radius` plus one cell away, on the map's grid (world::MapGrid).
Grid8 ApproachFreeCells(const world::Map& map, double radius);
// The poses of an approach that ends at `goal`'s position, oldest first, one per scan of the
// last memory_s seconds (memory_s x scan_rate + 1 poses); the last is at the goal, with the
// heading of arrival. Empty when no start is within the approach's lengths.
std::vector<Pose2> ApproachPoses(const Grid8& free, const Pose2& goal, const DatasetOptions& o,
                                 std::mt19937_64& rng);
// One sample with history along `approach` (ApproachPoses).
DatasetSample MakeHistorySample(const world::Map& map, int map_index,
                                const sensing::SemanticLaser& laser,
                                const std::vector<Pose2>& approach, const DatasetOptions& o,
                                std::mt19937_64& rng);

// Generates the dataset; `progress(done)` is called from the calling thread.
std::vector<DatasetSample> GenerateDataset(const std::vector<const world::Map*>& maps,
                                           const DatasetOptions& options,
                                           const std::function<void(long long)>& progress = {});

}  // namespace imaginav::imagination
