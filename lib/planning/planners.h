// The planners an episode can be built with, chosen by name (after Ceres' strategy factories):
//   global   astar     A* with the octile heuristic (planning/astar.h)
//            dijkstra  the same search without a heuristic, as move_base's NavFn plans: the same
//                      costmap and step costs, so the same optimal cost, more cells expanded
//   local    band      the timed elastic band on Ceres (planning/elastic_band.h)
//            dwa       the dynamic window approach (planning/dwa.h)
// Each planner keeps its own options group; the factories read only the chosen one.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mapping/costmap.h"
#include "planning/astar.h"
#include "planning/dwa.h"
#include "planning/elastic_band.h"
#include "planning/local_planner.h"

namespace imaginav::planning {

enum class GlobalPlannerKind { kAStar, kDijkstra };
enum class LocalPlannerKind { kBand, kDwa };

// Names and parsing; a bad name throws ValidationError naming `field`, the value and the choices.
const char* GlobalPlannerName(GlobalPlannerKind kind);
const char* LocalPlannerName(LocalPlannerKind kind);
GlobalPlannerKind ParseGlobalPlanner(const std::string& name, const std::string& field);
LocalPlannerKind ParseLocalPlanner(const std::string& name, const std::string& field);
std::vector<std::string> GlobalPlannerNames();
std::vector<std::string> LocalPlannerNames();

class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  virtual Plan MakePlan(const Grid8& costmap, const Point2& start, const Point2& goal) const = 0;
};

std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(GlobalPlannerKind kind, const AStarOptions& astar);

// How an episode plans globally: the global costmap's lattice and inflation and the planner.
// sim::EpisodeOptions::GlobalPlanning() gives an episode's; the generator checks its paths with
// the same. The defaults are those of the default episode.
struct GlobalPlanningOptions {
  double resolution = 0.05;  // the global costmap's cell size [m]
  mapping::CostmapOptions costmap = [] {
    mapping::CostmapOptions c;
    c.inscribed_radius = 0.15;  // the elastic band's minimum obstacle distance
    return c;
  }();
  GlobalPlannerKind planner = GlobalPlannerKind::kAStar;
  AStarOptions astar;
  std::unique_ptr<GlobalPlanner> MakePlanner() const { return MakeGlobalPlanner(planner, astar); }
};

// Every local planner's options, a group each (the experiment keys "band.*" and "dwa.*"); the
// factory reads the chosen planner's. A new local planner adds its group, its kind and its
// factory line here and in planners.cpp.
struct LocalPlannerOptions {
  ElasticBandOptions band;
  DwaOptions dwa;
  void Declare(OptionTable& t);
  // The robot's limits and footprint, the control period [s] and the costmap's inflation, into
  // every planner's group.
  void Apply(const RobotDescription& robot, double control_period,
             const mapping::CostmapOptions& costmap);
  void Validate() const;
};

std::unique_ptr<LocalPlanner> MakeLocalPlanner(LocalPlannerKind kind,
                                               const LocalPlannerOptions& options);

// The registries: every planner by name, with what it is and how it is built. The names, the
// parsing, the choices of the options `global_planner` and `local_planner` and the factories
// above all read them. A new planner is its own files, its kind, for a local planner its options
// group in LocalPlannerOptions, and one line in its registry (planners.cpp).
struct GlobalPlannerEntry {
  GlobalPlannerKind kind;
  const char* name;
  const char* what;
  std::unique_ptr<GlobalPlanner> (*make)(const AStarOptions& astar);
};
struct LocalPlannerEntry {
  LocalPlannerKind kind;
  const char* name;
  const char* what;
  std::unique_ptr<LocalPlanner> (*make)(const LocalPlannerOptions& options);
};
const std::vector<GlobalPlannerEntry>& GlobalPlanners();
const std::vector<LocalPlannerEntry>& LocalPlanners();

}  // namespace imaginav::planning
