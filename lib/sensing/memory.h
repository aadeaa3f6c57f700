// Observation kinds and the semantic memory.
//
// An imagination model declares the observation it was trained on (model metadata
// `observation:`):
//   scan    the labels of the current scan alone (ObservationGrid), in a window of `size` cells
//   memory  the labels of every scan of the last `memory_s` seconds, kept in the odometry frame
//           with the pose each scan was taken at and rendered into the egocentric window at the
//           current pose: a cell holds the label of its most recent observation, so a later
//           scan's free ray through a remembered return clears it, and a cell not observed for
//           longer than `memory_s` is unknown again. Within one scan the rules of
//           ObservationGrid hold (returns over free, the larger return label wins).
//
// The memory is a fixed torus of cells on the global 0.05 m lattice (`side` x `side`, 12.8 m for
// 256): each slot remembers which lattice cell it holds, so it never grows with the episode and
// cells that alias are at least side cells apart, further than any scan of the memory reaches
// from the window. Insertion costs one traversal per beam; rendering one lookup per cell.
//
// Odometry drift (`pose_noise`): scans enter the memory at the pose the robot believes it is at,
// and the window is rendered through the transform from the believed to the true current pose.
// With no drift both poses are equal and the rendering is an exact lattice lookup.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/grid2d.h"
#include "sensing/observation.h"
#include "sensing/semantic_laser.h"

namespace imaginav::sensing {

class SemanticMemory {
 public:
  explicit SemanticMemory(double memory_s, int side = 256);
  double memory_s() const { return memory_s_; }
  // Adds `scan`, taken at time `t` [s] from the believed pose `odom` (the scan's own pose is the
  // true one and is not used). Times must not decrease.
  void Insert(const Scan& scan, double t, const Pose2& odom);
  // The labels of the size x size window around `truth` at time `t`: every cell observed within
  // the last memory_s seconds, located through the believed pose `odom` of the same instant.
  Grid8 Render(const Pose2& truth, const Pose2& odom, double t, int size) const;
  // The same with the believed pose equal to the true one (no drift).
  Grid8 Render(const Pose2& pose, double t, int size) const { return Render(pose, pose, t, size); }
  void Clear();

 private:
  struct Slot {
    std::int32_t gx = 0, gy = 0;  // the lattice cell held
    std::int32_t scan = -1;       // the scan that last wrote it (-1: never)
    double t = 0.0;               // that scan's time
    std::uint8_t label = 0;
  };
  size_t Index(int gx, int gy) const;  // the slot of a lattice cell on the torus
  Slot& At(int gx, int gy) { return slots_[Index(gx, gy)]; }
  const Slot* Find(int gx, int gy) const;

  double memory_s_;
  int side_;
  int mask_;  // side - 1 for a power-of-two side, else -1
  std::vector<Slot> slots_;
  std::int32_t scans_ = 0;
  double last_t_ = -HUGE_VAL;
};

// What a model sees, built from the scans as they arrive: the current scan's window for the kind
// `scan`, the semantic memory rendered at the pose for `memory`. The episode and the ROS node feed
// their agents through this one class, so both build the same observation from the same scans.
class ObservationBuilder {
 public:
  explicit ObservationBuilder(const ObservationSpec& spec);
  const ObservationSpec& spec() const { return spec_; }
  // Adds `scan`, taken at time `t` [s] from the believed pose `odom`. Times must not decrease.
  // A scan-kind builder keeps nothing.
  void Add(const Scan& scan, double t, const Pose2& odom);
  // The observation at `truth` (believed `odom`) at time `t`; `scan` is the last one added.
  Grid8 Observe(const Scan& scan, const Pose2& truth, const Pose2& odom, double t) const;
  Grid8 Observe(const Scan& scan, double t) const { return Observe(scan, scan.pose, scan.pose, t); }
  void Clear();

 private:
  ObservationSpec spec_;
  std::unique_ptr<SemanticMemory> memory_;  // kind memory only
};

// Odometry drift: the pose the robot believes it is at, drifting by `rate` metres and radians per
// metre driven. At the start a direction and a sign are drawn from the generator; each step
// then adds rate x distance to the position error along that direction (turned with the
// believed heading) and to the heading error with that sign. rate 0 keeps the true pose.
class OdometryDrift {
 public:
  OdometryDrift(double rate, const Pose2& start, std::mt19937_64& rng);
  // The robot moved to `truth`; returns the believed pose.
  Pose2 Update(const Pose2& truth);
  const Pose2& believed() const { return believed_; }

 private:
  double rate_;
  double direction_ = 0.0, sign_ = 1.0;
  Pose2 last_truth_, believed_;
};

}  // namespace imaginav::sensing
