#include "planning/planners.h"

#include <algorithm>

#include "core/error.h"
#include "core/options.h"

namespace imaginav::planning {

namespace {

class Search : public GlobalPlanner {
 public:
  explicit Search(AStarOptions options) : options_(options) { options_.Validate(); }
  Plan MakePlan(const Grid8& costmap, const Point2& start, const Point2& goal) const override {
    return PlanPath(costmap, start, goal, options_);
  }

 private:
  AStarOptions options_;
};

}  // namespace

const std::vector<GlobalPlannerEntry>& GlobalPlanners() {
  static const std::vector<GlobalPlannerEntry> entries = {
      {GlobalPlannerKind::kAStar, "astar", "A* with the octile heuristic",
       [](const AStarOptions& astar) -> std::unique_ptr<GlobalPlanner> {
         return std::make_unique<Search>(astar);
       }},
      {GlobalPlannerKind::kDijkstra, "dijkstra",
       "the same search without a heuristic, as move_base's NavFn plans",
       [](const AStarOptions& astar) -> std::unique_ptr<GlobalPlanner> {
         AStarOptions o = astar;
         o.heuristic = false;
         return std::make_unique<Search>(o);
       }},
  };
  return entries;
}

const std::vector<LocalPlannerEntry>& LocalPlanners() {
  static const std::vector<LocalPlannerEntry> entries = {
      {LocalPlannerKind::kBand, "band", "the timed elastic band on Ceres",
       [](const LocalPlannerOptions& o) -> std::unique_ptr<LocalPlanner> {
         return std::make_unique<ElasticBand>(o.band);
       }},
      {LocalPlannerKind::kDwa, "dwa", "the dynamic window approach",
       [](const LocalPlannerOptions& o) -> std::unique_ptr<LocalPlanner> {
         return std::make_unique<Dwa>(o.dwa);
       }},
  };
  return entries;
}

namespace {

template <class Entry, class Kind>
const Entry& Find(const std::vector<Entry>& entries, Kind kind) {
  for (const Entry& e : entries)
    if (e.kind == kind) return e;
  IMAGINAV_CHECK(false, "a planner kind without a registry entry");
  return entries.front();
}

template <class Entry>
std::vector<std::string> Names(const std::vector<Entry>& entries) {
  std::vector<std::string> names;
  names.reserve(entries.size());
  for (const Entry& e : entries) names.emplace_back(e.name);
  return names;
}

template <class Entry>
const Entry& Parse(const std::vector<Entry>& entries, const std::string& name,
                   const std::string& field) {
  RequireOneOf("episode options", field, name, Names(entries));
  for (const Entry& e : entries)
    if (name == e.name) return e;
  return entries.front();  // not reached: RequireOneOf threw
}

}  // namespace

const char* GlobalPlannerName(GlobalPlannerKind kind) { return Find(GlobalPlanners(), kind).name; }
const char* LocalPlannerName(LocalPlannerKind kind) { return Find(LocalPlanners(), kind).name; }
std::vector<std::string> GlobalPlannerNames() { return Names(GlobalPlanners()); }
std::vector<std::string> LocalPlannerNames() { return Names(LocalPlanners()); }

GlobalPlannerKind ParseGlobalPlanner(const std::string& name, const std::string& field) {
  return Parse(GlobalPlanners(), name, field).kind;
}

LocalPlannerKind ParseLocalPlanner(const std::string& name, const std::string& field) {
  return Parse(LocalPlanners(), name, field).kind;
}

std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(GlobalPlannerKind kind,
                                                 const AStarOptions& astar) {
  return Find(GlobalPlanners(), kind).make(astar);
}

void LocalPlannerOptions::Declare(OptionTable& t) { t.Group("band", band).Group("dwa", dwa); }

void LocalPlannerOptions::Apply(const RobotDescription& robot, double control_period,
                                const mapping::CostmapOptions& costmap) {
  band.ApplyRobot(robot);
  dwa.ApplyRobot(robot);
  dwa.sim_period = control_period;
  dwa.inflation_radius = std::max(costmap.inflation_radius, robot.radius);
  dwa.cost_scaling = costmap.cost_scaling;
}

void LocalPlannerOptions::Validate() const {
  band.Validate();
  dwa.Validate();
}

std::unique_ptr<LocalPlanner> MakeLocalPlanner(LocalPlannerKind kind,
                                               const LocalPlannerOptions& options) {
  return Find(LocalPlanners(), kind).make(options);
}

}  // namespace imaginav::planning
