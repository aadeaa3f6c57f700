// An episode as a ROS 1 bag, in simulated time: /scan (the class of each beam in `intensities`:
// 0 none, 1 wall, 2 chair, 3 table), /odom, /tf (map -> odom -> base_link), /map (the true
// footprints, latched), /fused_map, /imagination, /global_plan and /local_plan
// (nav_msgs/Path), /cmd_vel, and /under_object and /collision markers.
//
// The bag is written by python/imaginav/rosbag_writer.py with the rosbag Python API (Debian's
// python3-rosbag; the C++ rosbag does not build against Debian's ROS packages). The recorder
// starts it with /usr/bin/python3 and streams the episode to it over a socket while the episode
// runs, so the writing runs beside the episode on another core. The bag is written under a
// temporary name and renamed into place by Finish: an interrupted episode leaves no bag.
#pragma once

#include <string>

#include "sim/episode.h"

namespace imaginav::sim {

struct BagOptions {
  double fused_period = 1.0;  // simulated seconds between two /fused_map messages, > 0
  double time_offset = 1.0;   // added to the simulated time for the stamps [s] (tf reads 0 as
                              // "latest"), >= 0
  void Validate() const;
};

// The true map as ROS occupancy over `geometry`'s cells: 100 on walls and every object's whole
// footprint, 0 elsewhere (the bag's and the simulation bridge's /map).
std::vector<signed char> TrueOccupancy(const world::Map& map, const Grid8& geometry);

class BagRecorder : public EpisodeObserver {
 public:
  // Starts the writer for `bag_path`; it imports its packages while the episode begins. Throws
  // IoError naming the bag, here or at the first record it cannot take, when the writer cannot
  // start (python3, the ROS Python packages), with the writer's own one-line reason.
  explicit BagRecorder(std::string bag_path, BagOptions options = {});
  // Without Finish: stops the writer and removes the partial bag.
  ~BagRecorder() override;
  BagRecorder(const BagRecorder&) = delete;
  BagRecorder& operator=(const BagRecorder&) = delete;

  // Ends the stream, waits for the writer and renames the bag into place. Throws IoError naming
  // the bag with the writer's last line when it failed.
  void Finish();
  const std::string& path() const { return path_; }

  void OnStart(const world::Map& map, const Grid8& walls) override;
  void OnScan(double t, const sensing::Scan& scan) override;
  void OnFused(double t, const mapping::FusedMap& fused) override;
  void OnImagination(double t, const imagination::ImaginationWindow& window) override;
  void OnGlobalPlan(double t, const std::vector<Point2>& path, bool fallback) override;
  void OnCycle(double t, const Cycle& cycle) override;
  void OnEnd(double t, EndReason reason, const Pose2& pose) override;

  // The folder of the Python package the writer is in, found at run time: $IMAGINAV_PYTHON_DIR,
  // beside the program (share/imaginav/python of an install, python/ of the tree above a build
  // folder), or the tree it was built from. Throws IoError naming every place it looked.
  static std::string PythonDir();

 private:
  void Put(const void* data, size_t n);
  template <typename T>
  void Put(T value) {
    Put(&value, sizeof value);
  }
  void Head(unsigned char kind, double t);
  void PutGrid(const Grid8& cells, const std::vector<signed char>& values);
  void Flush();
  void AwaitReady();
  [[noreturn]] void Fail(const std::string& what);
  // Closes both streams, stops the writer when `kill` (else waits for it) and returns its status.
  int Reap(bool kill);
  void Stop();

  std::string path_, partial_, err_file_;
  BagOptions options_;
  int fd_ = -1;        // the stream to the writer
  int pid_ = -1;       // the writer
  int ready_fd_ = -1;  // the writer's `ready` line, until read
  std::string buffer_;
  Grid8 geometry_;  // the global costmap's cells, for /fused_map
  double last_fused_ = -HUGE_VAL;
  bool finished_ = false;
};

}  // namespace imaginav::sim
