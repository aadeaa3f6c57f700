// Maps users already have, in and out: ROS map_server maps (PGM/PNG + YAML), furniture placements,
// paths from YAML or arena-rosnav scenario JSON, and Flatland worlds (map.world.yaml, one model
// YAML per catalog type with the legs on the laser's layer and the top on its own layer).
// Every reader is strict: a bad file, field or value throws InputError naming them.
// JSON is read and written with yaml-cpp (JSON is a subset of YAML 1.2).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/io.h"
#include "world/map_writer.h"

namespace imaginav::scenario {

using Placements = std::vector<std::pair<std::string, Pose2>>;

// Walls and bounds of a map_server map: occupied cells (minus those under `clear`, the legs of
// placed furniture) become wall polygons, traced with OpenCV contours and simplified to within
// one cell; a blob with holes or one that does not trace to a simple polygon becomes boxes of
// whole cells. Bounds: the box of the free cells.
struct WallsImport {
  Box2 bounds;
  std::vector<world::Shape> walls;
  int occupied_cells = 0;
};
WallsImport ImportMapServerWalls(const std::string& yaml_path, const Placements& clear,
                                 const world::Catalog& catalog);

// {objects: [{type, pose: [x, y, theta]}]}; types must be in `catalog`.
Placements ReadPlacements(const std::string& path, const world::Catalog& catalog);
// {paths: [{name, start: [x, y, theta], goals: [[x, y], ...]}]}, as in a map file.
std::vector<world::MapPath> ReadPathsYaml(const std::string& path);
// arena-rosnav scenario JSON: robot_paths[].initial_pos [x, y(, theta)] and subgoals [[x, y]..];
// an optional name per path, else p1, p2, ...
std::vector<world::MapPath> ReadScenarioJson(const std::string& path);
std::string ScenarioJson(const std::vector<world::MapPath>& paths, const std::string& map_path);

struct FlatlandOptions {
  double resolution = 0.05;            // of the exported map image [m/cell]
  std::string laser_layer = "1level";  // the legs' layer: what the laser sees
  std::string top_layer = "2level";    // the tops' layer
};

// map.yaml + map.pgm (walls), map.world.yaml, models/<id>_<type>.model.yaml per catalog type and
// scenario.json, added to `out`.
void ExportFlatland(const world::Map& map, const FlatlandOptions& o, OutputSet& out);

// A Flatland model YAML as a catalog type: footprints on the laser layer are legs, the others
// the top. Name, id and class come from the file name (<id>_<name>[_...].yaml, class chair when
// the name starts with "chair", else table).
world::ObjectType ReadFlatlandModel(const std::string& path, const FlatlandOptions& o);
std::string FlatlandModelYaml(const world::ObjectType& type, const FlatlandOptions& o);
// The catalog YAML of the types, in the project's format.
std::string CatalogYaml(const std::vector<world::ObjectType>& types);

struct FlatlandImport {
  WallsImport walls;
  std::vector<world::ObjectType> types;  // of the models the world places
  Placements objects;
};
// `models_dir`: where model files are looked up by file name ("" = as the world file says).
FlatlandImport ImportFlatland(const std::string& world_path, const std::string& models_dir,
                              const FlatlandOptions& o);

}  // namespace imaginav::scenario
