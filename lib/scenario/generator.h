// Procedural rooms: rectangular rooms with walls, optional partitions with doorways, and
// furniture groups from the catalog (tables with chairs facing them, rows of joined tables,
// chair rows, free-standing pieces) at any orientation. Every map is checked like a hand-written
// one (it is written, parsed and validated by world::Map), its objects never overlap (exact
// shape distances), and its paths are reachable on the true footprints by the global costmap and
// planner an episode uses (GeneratorOptions::planning), with at least
// `crossing_share` of them such that the shortest laser-only plan passes under a top.
// The same options, seed and index give byte-identical map text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/options.h"
#include "planning/planners.h"
#include "world/map.h"

namespace imaginav::scenario {

struct GeneratorOptions {
  std::string role = "train";     // role written into the maps (world::IsMapRole)
  std::string prefix = "room";    // map names: <prefix><index, 4 digits>
  double room_min = 7.0;          // room side length, drawn in [room_min, room_max] [m]
  double room_max = 14.0;         // [m]
  double partition_share = 0.3;   // probability of an inner partition with a doorway
  double doorway = 1.2;           // doorway width [m]
  double density = 0.15;          // target share of the room's area under furniture footprints
  int min_groups = 2;             // furniture groups every map must hold
  double clearance = 0.6;         // free gap between groups, and to walls and partitions [m]
  double max_table_length = 8.0;  // longest row of joined tables [m]
  // Relative frequencies of the furniture groups.
  double weight_table_chairs = 0.4, weight_long_table = 0.25, weight_chair_row = 0.15,
         weight_single = 0.2;
  int paths = 3;                   // paths per map
  double min_path_distance = 3.0;  // start to goal, straight line [m]
  double crossing_share = 0.5;     // least share of paths whose laser-only plan passes under a top
  double robot_clearance = 0.25;   // start and goal: free of walls, legs and tops within [m]
  double resolution = 0.05;        // grid of the manifest's areas [m]
  // The global costmap and planner of the episodes that will drive the paths: every path is
  // planned with them on the true footprints, and the laser-only plan on walls and legs.
  planning::GlobalPlanningOptions planning;
  int attempts = 40;  // rooms tried for one map before the options are unsatisfiable

  // Every option a user sets (the flags of imaginav-generate, docs/options.md); `resolution` and
  // `planning` are not among them (the episode's options give the planning).
  void Declare(OptionTable& t);
  // Throws ValidationError naming `owner`, the field and the rule: the declared ranges, then the
  // rules that tie fields together.
  void Validate(const std::string& owner) const;
};

// One row of manifest.csv.
struct ManifestRow {
  std::string file;  // map file name
  std::string name;
  int objects = 0, tables = 0, chairs = 0;
  double free_area = 0.0;      // bounds minus walls and footprints [m^2]
  double top_area = 0.0;       // under tops [m^2]
  double longest_table = 0.0;  // longest connected table top (joined rows count as one) [m]
  int paths = 0;
  double crossing_share = 0.0;  // share of paths whose laser-only plan passes under a top
  int attempts = 0;             // rooms drawn until this one satisfied every rule
};

struct GeneratedMap {
  std::string file;  // <name>.yaml
  std::string text;  // the map file
  ManifestRow row;
};

// Map `index` of the set drawn with `seed`. `catalog_path` is the catalog file; the map refers
// to it relative to `out_dir`. Throws InputError when the options cannot be satisfied within
// `attempts` rooms, saying which rule failed.
GeneratedMap GenerateMap(const GeneratorOptions& options, const std::string& catalog_path,
                         const std::string& out_dir, std::uint64_t seed, int index);

// manifest.csv for the rows, in order.
std::string ManifestCsv(const std::vector<ManifestRow>& rows);

// The manifest figures of a map (paths: whether each laser-only plan passes under a top).
ManifestRow DescribeMap(const world::Map& map, const GeneratorOptions& options);

// Whether the episode's global planner (options.planning) finds a plan from `start` to `goal` on
// the global costmap of the true walls, legs and tops: the generator's reachability check.
bool PathReachable(const world::Map& map, const Point2& start, const Point2& goal,
                   const GeneratorOptions& options);

// Whether the shortest plan around walls and legs only (what a laser sees) from `start` to `goal`
// passes under an object top; false when there is no such plan.
bool LaserPlanCrossesTop(const world::Map& map, const Point2& start, const Point2& goal,
                         const GeneratorOptions& options);

}  // namespace imaginav::scenario
