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

const char* GlobalPlannerName(GlobalPlannerKind kind) {
  return kind == GlobalPlannerKind::kDijkstra ? "dijkstra" : "astar";
}

const char* LocalPlannerName(LocalPlannerKind kind) {
  return kind == LocalPlannerKind::kDwa ? "dwa" : "band";
}

std::vector<std::string> GlobalPlannerNames() { return {"astar", "dijkstra"}; }
std::vector<std::string> LocalPlannerNames() { return {"band", "dwa"}; }

GlobalPlannerKind ParseGlobalPlanner(const std::string& name, const std::string& field) {
  RequireOneOf("episode options", field, name, GlobalPlannerNames());
  return name == "dijkstra" ? GlobalPlannerKind::kDijkstra : GlobalPlannerKind::kAStar;
}

LocalPlannerKind ParseLocalPlanner(const std::string& name, const std::string& field) {
  RequireOneOf("episode options", field, name, LocalPlannerNames());
  return name == "dwa" ? LocalPlannerKind::kDwa : LocalPlannerKind::kBand;
}

std::unique_ptr<GlobalPlanner> MakeGlobalPlanner(GlobalPlannerKind kind,
                                                 const AStarOptions& astar) {
  AStarOptions o = astar;
  if (kind == GlobalPlannerKind::kDijkstra) o.heuristic = false;
  return std::make_unique<Search>(o);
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
  if (kind == LocalPlannerKind::kDwa) return std::make_unique<Dwa>(options.dwa);
  return std::make_unique<ElasticBand>(options.band);
}

}  // namespace imaginav::planning
