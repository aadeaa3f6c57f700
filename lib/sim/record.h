// An episode recorded in full, for looking at it over time (`imaginav-navigate --record`,
// `episode: {record: true}` in an experiment; `imaginav-replay` turns it into an animation). A
// record is a folder of plain files, every time in simulated seconds from the start:
//
//   record.yaml       the map (name, file, content hash), path, agent, seed, the global costmap's
//                     geometry, the end (time, reason, pose) and the counts of each file's rows
//   cycles.csv        per control cycle: true and odometry pose, velocities, command, under an
//                     object, and the wall-clock ms of each stage (sense .. safety)
//   band.csv          per cycle the local planner's motion (the band's poses, DWA's rollout)
//   plans.csv         every global plan: its number, time, fallback (0/1) and its points
//   scans.csv         per scan the pose and every return: beam angle, range, class
//   imagination.csv   per imagination step the window: origin, size and its cells in one string,
//                     row 0 at the bottom ('1' imagined, '0' free under the mask, '-' unknown)
//   fused/NNNNN.png   the fused map, the first of every `fused_period` s, over the global costmap's
//   cells, row 0
//                     at the top: 0 laser and imagination occupied, 80 laser only, 160
//                     imagination only, 255 neither (fused.csv: index, time, file)
//   events.csv        goals, fallback plans, keep-out zones, recoveries, safety stops, no path
//
// The recorder is an EpisodeObserver: the episode's results are the same with and without it.
#pragma once

#include <string>
#include <vector>

#include "core/io.h"
#include "sim/episode.h"

namespace imaginav::sim {

struct RecordOptions {
  double fused_period = 0.5;  // simulated seconds between two fused-map images, > 0
  void Validate() const;      // throws ValidationError naming the field
};

// Who ran the episode, written into record.yaml.
struct RecordHeader {
  std::string map_file;  // the map file as given (its absolute path is recorded)
  std::string path, agent;
  unsigned long long seed = 0;
  double control_rate = 10.0;   // [Hz]
  double robot_radius = 0.105;  // [m]
  // The header of `episode`'s record (its resolved options give seed, rate and robot).
  static RecordHeader Of(const Episode& episode, const std::string& map_file,
                         const std::string& path, const std::string& agent);
};

class EpisodeRecorder : public EpisodeObserver {
 public:
  EpisodeRecorder(RecordHeader header, RecordOptions options = {});

  // The record's files (names relative to the record folder); complete after the episode ended.
  std::vector<std::pair<std::string, std::string>> Files() const;
  // Adds the files under `folder` of the set (navigate: "record").
  void AddTo(OutputSet& out, const std::string& folder) const;
  // Writes the record as the folder `dir`, whole or not at all: into a temporary folder beside
  // it that is renamed into place (an earlier record there is replaced). Throws IoError.
  void WriteFolder(const std::string& dir) const;

  void OnStart(const world::Map& map, const Grid8& walls) override;
  void OnScan(double t, const sensing::Scan& scan) override;
  void OnFused(double t, const mapping::FusedMap& fused) override;
  void OnImagination(double t, const imagination::ImaginationWindow& window) override;
  void OnGlobalPlan(double t, const std::vector<Point2>& path, bool fallback) override;
  void OnCycle(double t, const Cycle& cycle) override;
  void OnEvent(double t, EpisodeEvent event, const std::string& detail) override;
  void OnEnd(double t, EndReason reason, const Pose2& pose) override;

 private:
  RecordHeader header_;
  RecordOptions options_;
  std::string map_name_, map_hash_;
  Grid8 geometry_;
  std::string cycles_, band_, plans_, scans_, imagination_, fused_index_;
  CsvWriter events_{{"t", "event", "detail"}};
  std::vector<Bytes> fused_;
  long n_cycles_ = 0, n_plans_ = 0, n_scans_ = 0, n_steps_ = 0, n_events_ = 0;
  long last_slot_ = -1;  // the period of the last fused image
  double end_t_ = 0.0;
  EndReason reason_ = EndReason::kTimeout;
  Pose2 end_pose_;
  bool ended_ = false;
};

// A record read back (imaginav-replay). Throws ParseError / ValidationError naming the file, the
// field and the value when a file is missing, malformed or of another format version.
struct EpisodeRecord {
  struct Plan {
    double t = 0.0;
    bool fallback = false;
    std::vector<Point2> points;
  };
  struct ScanReturns {
    double t = 0.0;
    Pose2 pose;
    std::vector<Point2> points;  // map frame
    std::vector<int> classes;    // 1 wall, 2 chair, 3 table
  };
  struct Window {
    double t = 0.0;
    Grid8 cells;  // 1 imagined, 0 free under the mask, 255 unknown
  };
  struct Fused {
    double t = 0.0;
    std::string file;  // absolute
  };
  struct Event {
    double t = 0.0;
    std::string kind, detail;
  };
  std::string dir, map_name, map_file, map_hash, path, agent;
  unsigned long long seed = 0;
  double robot_radius = 0.105;
  Grid8 geometry;  // the global costmap's cells (contents unused)
  double end_t = 0.0;
  std::string end_reason;
  Pose2 end_pose;
  std::vector<Cycle> cycles;
  std::vector<Plan> plans;
  std::vector<ScanReturns> scans;
  std::vector<Window> windows;
  std::vector<Fused> fused;
  std::vector<Event> events;

  static EpisodeRecord Load(const std::string& dir);
  // The fused image in force at `t` (the last one at or before it); empty before the first.
  cv::Mat FusedAt(double t) const;
};

// The content hash that record.yaml holds of a map file (FNV-1a 64 of its bytes, hex).
std::string MapFileHash(const std::string& map_file);

}  // namespace imaginav::sim
