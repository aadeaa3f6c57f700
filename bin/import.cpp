// imaginav-import: a map in the project's format from a ROS map_server map (PGM/PNG + YAML) or a
// Flatland world, with furniture from placements or Flatland models and paths from YAML or an
// arena-rosnav scenario JSON. The result is validated like a hand-written map before it is written.
#include <filesystem>

#include "bin/common.h"
#include "scenario/interchange.h"
#include "world/map_writer.h"

using namespace imaginav;
namespace fs = std::filesystem;

namespace {

struct Inputs {
  std::string source, placements, paths, scenario, out, name, role, catalog, models;
  scenario::FlatlandOptions flatland;
};

std::vector<world::MapPath> ReadPaths(const Inputs& in) {
  if (!in.paths.empty()) return scenario::ReadPathsYaml(in.paths);
  if (!in.scenario.empty()) return scenario::ReadScenarioJson(in.scenario);
  return {};
}

// Validates the map text like a hand-written map, then writes it (and a catalog) as one set.
void Write(const Inputs& in, const world::MapSpec& spec, const world::Catalog& catalog,
           const std::string& catalog_text) {
  const std::string text = world::MapYaml(spec);
  const world::Map map = world::Map::Parse(text, in.out, &catalog);
  OutputSet out(fs::path(in.out).parent_path().empty() ? "."
                                                       : fs::path(in.out).parent_path().string());
  out.Add(fs::path(in.out).filename().string(), text);
  if (!catalog_text.empty()) out.Add(fs::path(spec.catalog).filename().string(), catalog_text);
  out.RefuseOverwriting({in.source, in.placements, in.paths, in.scenario, in.catalog}, "--out");
  out.Commit();
  std::fprintf(stderr, "imaginav-import: wrote %s: %zu walls, %zu objects, %zu paths\n",
               in.out.c_str(), map.walls().size(), map.objects().size(), map.paths().size());
}

// The map's name: --name, or the --out file's stem.
std::string MapName(const Inputs& in) {
  return in.name.empty() ? fs::path(in.out).stem().string() : in.name;
}

// The map's name follows the name rule, before any work.
void CheckName(const Inputs& in) {
  const std::string name = MapName(in);
  if (!world::IsSafeName(name))
    throw ValidationError("command line", in.name.empty() ? "--out" : "--name", name,
                          std::string("the map's name ") + world::kSafeNameRule);
}

world::MapSpec BaseSpec(const Inputs& in, const scenario::WallsImport& walls) {
  world::MapSpec spec;
  spec.name = MapName(in);
  spec.role = in.role;
  spec.bounds = walls.bounds;
  spec.walls = walls.walls;
  return spec;
}

void ImportMapServer(const Inputs& in) {
  CheckName(in);
  // One writer at a time in the folder of --out (the list of what it wrote is not kept: several
  // imports into one maps folder are each their own file).
  const std::string folder =
      fs::path(in.out).parent_path().empty() ? "." : fs::path(in.out).parent_path().string();
  const WriterLock lock(folder, "imaginav-import");
  const world::Catalog catalog = world::Catalog::Load(in.catalog);
  const scenario::Placements placed = in.placements.empty()
                                          ? scenario::Placements{}
                                          : scenario::ReadPlacements(in.placements, catalog);
  world::MapSpec spec = BaseSpec(in, scenario::ImportMapServerWalls(in.source, placed, catalog));
  spec.catalog = RelativePath(in.catalog, fs::absolute(in.out).parent_path().string());
  spec.objects = placed;
  spec.paths = ReadPaths(in);
  spec.comments = {"imported by imaginav-import from the map_server map " + in.source};
  if (placed.empty()) {
    spec.comments.emplace_back(
        "no furniture classes: every occupied cell is a wall (add --placements for objects)");
    std::fprintf(stderr,
                 "imaginav-import: note: %s carries no furniture classes; its occupied cells "
                 "became walls (give --placements to place catalog objects)\n",
                 in.source.c_str());
  }
  Write(in, spec, catalog, "");
}

void ImportFlatland(const Inputs& in) {
  CheckName(in);
  // One writer at a time in the folder of --out (the list of what it wrote is not kept: several
  // imports into one maps folder are each their own file).
  const std::string folder =
      fs::path(in.out).parent_path().empty() ? "." : fs::path(in.out).parent_path().string();
  const WriterLock lock(folder, "imaginav-import");
  scenario::FlatlandImport f = scenario::ImportFlatland(in.source, in.models, in.flatland);
  world::Catalog catalog;
  for (const auto& t : f.types) catalog.types[t.name] = t;
  if (!in.placements.empty()) f.objects = scenario::ReadPlacements(in.placements, catalog);
  world::MapSpec spec = BaseSpec(in, f.walls);
  spec.catalog = fs::path(in.out).stem().string() + ".objects.yaml";
  catalog.file = (fs::path(in.out).parent_path() / spec.catalog).string();
  spec.objects = f.objects;
  spec.paths = ReadPaths(in);
  spec.comments = {"imported by imaginav-import from the Flatland world " + in.source};
  Write(in, spec, catalog, scenario::CatalogYaml(f.types));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Imports a map_server map or a Flatland world as a map in the project's format.",
               "imaginav-import");
  app.footer(
      "Examples:\n"
      "  imaginav-import map-server slam/map.yaml --placements furniture.yaml --scenario s.json "
      "--out maps/mine/room.yaml\n"
      "  imaginav-import flatland out/map.world.yaml --scenario out/scenario.json --out room.yaml");
  app.require_subcommand(1);
  Inputs in;
  auto* ms = app.add_subcommand("map-server", "a ROS map_server map: PGM or PNG + YAML");
  ms->add_option("map", in.source, "map_server YAML")->required();
  ms->add_option("--catalog", in.catalog, "object catalog of the placements")
      ->default_str("maps/objects.yaml here, else the repository's");
  auto* fl = app.add_subcommand("flatland", "a Flatland world: map.world.yaml and model YAMLs");
  fl->add_option("world", in.source, "Flatland world YAML")->required();
  fl->add_option("--models", in.models, "folder of the model YAMLs (default: as the world says)");
  fl->add_option("--laser-layer", in.flatland.laser_layer, "the layer of the legs");
  for (auto* sub : {ms, fl}) {
    sub->add_option("--placements", in.placements, "furniture: {objects: [{type, pose}]}");
    auto* p = sub->add_option("--paths", in.paths, "paths YAML: {paths: [{name, start, goals}]}");
    sub->add_option("--scenario", in.scenario, "arena-rosnav scenario JSON (robot_paths)")
        ->excludes(p);
    sub->add_option("--out", in.out, "the map file to write")->required();
    sub->add_option("--name", in.name, "map name (default: the --out file's stem)");
    sub->add_option("--role", in.role, "map role: train, dev, test or heldout");
  }
  return RunTool(app, argc, argv, [&] {
    in.catalog = tools::CatalogPath(in.catalog);
    if (!in.role.empty() && !world::IsMapRole(in.role))
      throw ValidationError("command line", "--role", in.role,
                            "expected train, dev, test or heldout");
    if (fs::path(in.out).extension() != ".yaml")
      throw ValidationError("command line", "--out", in.out, "the map file must end in .yaml");
    if (ms->parsed())
      ImportMapServer(in);
    else
      ImportFlatland(in);
  });
}
