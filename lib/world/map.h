// World maps: the object catalog and the map files of maps/ (format in DESIGN.md, "Map file
// format"), loaded and validated into shapes in the map frame.
//
// An object is an instance of a catalog type at a pose. Its legs are what a 2D laser at 0.2 m
// sees; its top (table top, chair seat and back) is invisible to the laser. Its footprint is the
// union of legs and top, kept as the list of its shapes (containment = any shape contains).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "world/shape.h"

namespace imaginav::world {

// The rule for every name a map gives (the map's, its paths') and every catalog type name, at
// every reader and writer: letters, digits, '_', '-' or '.', not starting with '.', without
// '__', 1 to 100 characters. Names become file names (the Flatland models, the experiments'
// episode files <map>__<path>__<agent>__<seed>), so they can neither leave a folder nor collide.
bool IsSafeName(const std::string& name);
extern const char* const kSafeNameRule;  // the rule in words, for error lines

enum class ObjectClass { kTable, kChair };
const char* ClassName(ObjectClass c);
// Map roles: train (training data), dev (the only maps settings are tuned on), test and heldout
// (judged on only).
bool IsMapRole(const std::string& role);

struct ObjectType {
  std::string name;  // e.g. "table4"
  int id = 0;        // numeric type id (1..10 in the shipped catalog)
  ObjectClass cls = ObjectClass::kTable;
  std::vector<Shape> top;   // object frame
  std::vector<Shape> legs;  // object frame
};

struct Catalog {
  std::string file;
  std::map<std::string, ObjectType> types;
  // Loads and validates a catalog file. Throws InputError naming file, entry and value.
  static Catalog Load(const std::string& path, std::vector<std::string>* warnings = nullptr);
};

struct Object {
  int index = 0;  // position in Map::objects()
  std::string type;
  int type_id = 0;
  ObjectClass cls = ObjectClass::kTable;
  Pose2 pose;
  std::vector<Shape> legs;  // map frame
  std::vector<Shape> top;   // map frame
  Box2 bounds;              // of the footprint

  bool FootprintContains(const Point2& p) const;
  bool LegsContain(const Point2& p) const;
  bool TopContains(const Point2& p) const;
  double LegDistance(const Point2& p) const;
  double TopDistance(const Point2& p) const;
};

struct MapPath {
  std::string name;
  Pose2 start;
  std::vector<Point2> goals;
};

// Limits on a map's extent, so that every grid over it (rasters, costmaps, the fused OctoMap,
// whose keys reach about 1,638 m from the origin at 0.05 m) stays bounded: coordinates within
// kMaxMapCoordinate of the origin, at most kMaxMapCells cells of 0.05 m inside the bounds (200 m
// x 200 m), and walls at most kWallMargin outside the bounds.
constexpr double kMaxMapCoordinate = 1000.0;  // [m]
constexpr double kMaxMapCells = 16e6;         // at 0.05 m
constexpr double kWallMargin = 10.0;          // [m]

class Map {
 public:
  // Loads a map file, its catalog (relative to the file) and validates everything: shapes,
  // objects inside `bounds`, path points in bounds and outside legs, walls and tops.
  static Map Load(const std::string& path);
  // The same for map text that is (or will be) the file `path`; the catalog resolves against it.
  // With `catalog`, the map's catalog entry names that catalog instead of a file read from disk.
  static Map Parse(const std::string& text, const std::string& path,
                   const Catalog* catalog = nullptr);

  const std::string& file() const { return file_; }
  const std::string& name() const { return name_; }
  const std::string& role() const { return role_; }
  const Box2& bounds() const { return bounds_; }
  // Bounds of everything, walls included.
  const Box2& extent() const { return extent_; }
  const std::vector<Shape>& walls() const { return walls_; }
  const std::vector<Object>& objects() const { return objects_; }
  const std::vector<MapPath>& paths() const { return paths_; }
  const Catalog& catalog() const { return catalog_; }
  const std::string& catalog_file() const { return catalog_file_; }  // "" when built from parts
  const std::vector<std::string>& warnings() const { return warnings_; }
  const MapPath* FindPath(const std::string& name) const;

  // Distance from p to the nearest leg or wall (0 inside one).
  double ObstacleDistance(const Point2& p) const;
  // Distance from p to the nearest object top.
  double TopDistance(const Point2& p) const;
  bool InsideObstacle(const Point2& p) const { return ObstacleDistance(p) <= 0.0; }
  bool InsideTop(const Point2& p) const { return TopDistance(p) <= 0.0; }
  // Describes what a point is inside of ("wall 2", "leg of object 5 (table4)", "top of ..."),
  // or returns "" when it is free.
  std::string Blocker(const Point2& p, double radius = 0.0, bool tops = true) const;

  // The one pose and goal validator of every tool (scan, imagine, plan, render through the map
  // loader, navigate and experiments through the episode):
  // - a robot pose is valid when the robot disk of `radius` at it lies in bounds and overlaps
  //   no leg and no wall (tops are allowed: a robot can be under one);
  // - a path's start (navigate, plan, experiments) is a valid robot pose that is not under a
  //   top either (scan and imagine take observation poses under tops, as the dataset does);
  // - a goal is valid when it lies in bounds and inside no wall, leg or top.
  // The *Problem functions say why not ("" when valid); the Check* ones throw ValidationError
  // naming the map file, `field` and the value.
  std::string RobotPoseProblem(const Point2& position, double radius) const;
  std::string StartProblem(const Point2& position, double radius) const;
  std::string GoalProblem(const Point2& goal) const;
  void CheckRobotPose(const Pose2& pose, double radius, const std::string& field) const;
  void CheckStart(const Pose2& pose, double radius, const std::string& field) const;
  void CheckGoal(const Point2& goal, const std::string& field) const;

  // Builds a map programmatically (tests, generated maps); validates like Load.
  static Map FromParts(std::string name, const Box2& bounds, std::vector<Shape> walls,
                       const Catalog& catalog,
                       const std::vector<std::pair<std::string, Pose2>>& objects,
                       std::vector<MapPath> paths = {});

 private:
  void Finish();
  std::string file_, name_, role_, catalog_file_;
  Box2 bounds_, extent_;
  std::vector<Shape> walls_;
  std::vector<Object> objects_;
  std::vector<MapPath> paths_;
  Catalog catalog_;
  std::vector<std::string> warnings_;
};

}  // namespace imaginav::world
