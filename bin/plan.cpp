// imaginav-plan: A* on a map's static obstacles (walls and legs, inflated like the global
// costmap) from a start to a goal. Writes path.csv and path.png; a start or goal that is blocked
// and an unreachable goal are input errors (exit 2).
#include <opencv2/imgproc.hpp>

#include "bin/common.h"
#include "core/io.h"
#include "mapping/costmap.h"
#include "planning/astar.h"
#include "world/raster.h"
#include "world/render.h"

using namespace imaginav;

namespace {

// The plan as path.csv (x, y and the length along it) and its length.
std::string PathCsv(const planning::Plan& plan, double& length) {
  length = 0.0;
  CsvWriter csv({"x", "y", "s"});
  for (size_t i = 0; i < plan.path.size(); ++i) {
    if (i > 0) length += (plan.path[i] - plan.path[i - 1]).norm();
    csv.Col(plan.path[i].x()).Col(plan.path[i].y()).Col(length).EndRow();
  }
  return csv.str();
}

// path.png: the map with the plan, the start, the goal, a scale bar and the legend.
Bytes PathFigure(const world::Map& map, const planning::Plan& plan, const Point2& start,
                 const Point2& goal) {
  const world::View view{map.extent(), 40.0};
  cv::Mat img = world::RenderMap(map, view, false);
  const cv::Scalar path_color(200, 60, 0);
  for (size_t i = 1; i < plan.path.size(); ++i)
    cv::line(img, view.ToPixel(plan.path[i - 1]), view.ToPixel(plan.path[i]), path_color, 2,
             cv::LINE_AA);
  world::DrawStart(img, view, start);
  world::DrawGoal(img, view, goal);
  std::vector<world::LegendRow> legend = {{"A* path", path_color, world::LegendMark::kLine},
                                          {"start", world::kStartColor, world::LegendMark::kSquare},
                                          {"goal", world::kGoalColor, world::LegendMark::kDisc}};
  for (auto& r : world::MapLegend(map)) legend.push_back(r);
  world::DrawScaleBar(img, view);
  return EncodePng(world::WithLegend(img, legend));
}

// A plan that did not reach the goal, as the input error it is.
void RefuseFailed(const planning::Plan& plan, const std::string& map_path,
                  const std::string& start_text, const std::string& goal_text) {
  if (plan.status == planning::PlanStatus::kStartBlocked)
    throw ValidationError(map_path, "--start", start_text, "start is blocked by an obstacle");
  if (plan.status == planning::PlanStatus::kGoalBlocked)
    throw ValidationError(map_path, "--goal", goal_text, "goal is blocked by an obstacle");
  if (plan.status == planning::PlanStatus::kOutOfMap)
    throw ValidationError(map_path, "--start/--goal", start_text + " " + goal_text,
                          "outside the map");
  if (plan.status != planning::PlanStatus::kOk)
    throw ValidationError(map_path, "--goal", goal_text, "unreachable from the start");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Plans an 8-connected, cost-aware A* path on a map's walls and legs.",
               "imaginav-plan");
  app.footer(
      "Example: imaginav-plan --map maps/test/scenario6.yaml --start 1,1 --goal 8,6 --out "
      "/tmp/plan");
  std::string map_path, start_text, goal_text, out_dir;
  double resolution = 0.05;
  mapping::CostmapOptions costmap;
  costmap.inscribed_radius = 0.15;  // the robot radius plus the elastic band's margin
  planning::AStarOptions astar;
  app.add_option("--map", map_path, "map file (YAML)")->required();
  app.add_option("--start", start_text, "start x,y [m]")->required();
  app.add_option("--goal", goal_text, "goal x,y [m]")->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--resolution", resolution, "costmap cell size [m]");
  // The costmap's and A*'s options, named as the episode's; the former spellings warn.
  tools::AddFieldFlags(app, tools::FieldsOf(costmap, "costmap", true), "Costmap",
                       {{"costmap.inscribed_radius", "--inscribed-radius"},
                        {"costmap.inflation_radius", "--inflation-radius"},
                        {"costmap.cost_scaling", "--cost-scaling"}});
  tools::AddFieldFlags(app, tools::FieldsOf(astar, "astar"), "A*",
                       {{"astar.cost_weight", "--cost-weight"}});
  bool smooth = false;  // the former flag without a value
  app.add_flag("--smooth", smooth, "the former spelling of --astar-smooth true")->group("");
  DeprecateFlag("--smooth", "--astar-smooth true");

  return RunTool(app, argc, argv, [&] {
    if (smooth) astar.smooth = true;
    const Point2 start = ParsePoint(start_text, "--start"), goal = ParsePoint(goal_text, "--goal");
    RequireRange("command line", "--resolution", resolution, 0.005, 1.0);
    costmap.inflation_radius = std::max(costmap.inflation_radius, costmap.inscribed_radius);
    costmap.Validate();
    astar.Validate();
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    // The shared validator: what navigate and scan accept as a start and a goal.
    map.CheckStart(Pose2{start.x(), start.y(), 0.0}, costmap.inscribed_radius, "--start");
    map.CheckGoal(goal, "--goal");
    Grid8 lethal = world::MapGrid(map, resolution);
    world::RasteriseLayer(map, world::Layer::kWalls, lethal, 1);
    world::RasteriseLayer(map, world::Layer::kLegs, lethal, 1);
    const planning::Plan plan =
        planning::PlanPath(mapping::Inflate(lethal, costmap), start, goal, astar);
    RefuseFailed(plan, map_path, start_text, goal_text);
    double length = 0.0;
    const std::string csv = PathCsv(plan, length);
    std::fprintf(stderr, "path: %zu points, %.2f m, cost %.2f, %zu cells expanded\n",
                 plan.path.size(), length, plan.cost, plan.expanded);
    OutputSet out(out_dir);
    out.Add("path.csv", csv);
    out.Add("path.png", PathFigure(map, plan, start, goal));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
  });
}
