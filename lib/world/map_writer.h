// Writing maps in the project's format (docs/maps.md): the generator and the importers build a
// MapSpec and write it with MapYaml. Numbers are written as the shortest text that reads back as
// the same double, so a written map loads into exactly the shapes and poses it was written from.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "world/map.h"

namespace imaginav::world {

struct MapSpec {
  std::string name;
  std::string role;                   // "" or a role of IsMapRole
  std::string catalog;                // as written: relative to the map file
  std::vector<std::string> comments;  // header lines, written as "# ..."
  Box2 bounds;
  std::vector<Shape> walls;
  std::vector<std::pair<std::string, Pose2>> objects;  // catalog type, pose
  std::vector<MapPath> paths;
};

std::string MapYaml(const MapSpec& spec);

// The spec of a loaded map, its catalog written as `catalog`.
MapSpec SpecOf(const Map& map, const std::string& catalog);

// {box: [...]} for an axis-aligned rectangle, else {polygon: [...]} or {circle: [...]}.
std::string ShapeYaml(const Shape& shape);

}  // namespace imaginav::world
