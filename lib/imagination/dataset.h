// Dataset generation: robot poses sampled near objects of the given maps, a noisy semantic scan
// at each, its 60 x 60 observation and the four ground truths (60, 60ext, 100, 100ext).
//
// Sample i draws everything from its own generator seeded by (seed, i), so the dataset is the
// same whatever the number of jobs. A pose: pick an object uniformly among all objects of all
// maps, then a point within `max_object_distance` of that object's footprint, inside bounds,
// whose robot disk is clear of every leg, wall and top; a uniform heading.
#pragma once

#include <functional>
#include <string>
#include <vector>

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
  sensing::LaserOptions laser;                      // the sensor (noise included)

  void Validate() const;
};

// One sample at a given pose (also used by evaluation).
DatasetSample MakeSample(const world::Map& map, int map_index, const sensing::SemanticLaser& laser,
                         const Pose2& pose, std::mt19937_64& rng);

// Generates the dataset; `progress(done)` is called from the calling thread.
std::vector<DatasetSample> GenerateDataset(const std::vector<const world::Map*>& maps,
                                           const DatasetOptions& options,
                                           const std::function<void(long long)>& progress = {});

}  // namespace imaginav::imagination
