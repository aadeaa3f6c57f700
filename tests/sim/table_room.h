// The small room the episode tests drive through.
#pragma once

#include "test_util.h"
#include "world/map.h"

namespace imaginav::sim::testing_rooms {

// A 7 m x 4 m room with one table5 (square top 1.6 m, four corner legs 1 m apart, centred at
// (3.5, 2)) on the straight line between the start (1, 2) and the goal.
inline world::Map TableRoom(const Point2& goal = {6.0, 2.0}) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  std::vector<world::Shape> walls = {world::Shape::Box(-1, -1, 8, 0),
                                     world::Shape::Box(-1, 4, 8, 5), world::Shape::Box(-1, 0, 0, 4),
                                     world::Shape::Box(7, 0, 8, 4)};
  world::MapPath path{"p1", {1.0, 2.0, 0.0}, {goal}};
  return world::Map::FromParts("table_room", {{0, 0}, {7, 4}}, walls, cat,
                               {{"table5", {3.5, 2.0, 0.0}}}, {path});
}

}  // namespace imaginav::sim::testing_rooms
