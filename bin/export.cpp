// imaginav-export: a map as a Flatland / arena-rosnav world, so the same scenario runs in the
// paper's simulator: map.yaml + map.pgm (walls), map.world.yaml (the objects as models),
// models/<id>_<type>.model.yaml per catalog type and scenario.json (the paths).
#include "bin/common.h"
#include "scenario/interchange.h"

using namespace imaginav;

int main(int argc, char** argv) {
  CLI::App app("Exports a map as a Flatland / arena-rosnav world.", "imaginav-export");
  app.footer("Example: imaginav-export flatland maps/test/scenario8.yaml --out flatland/scenario8");
  app.require_subcommand(1);
  std::string map_path, out_dir;
  scenario::FlatlandOptions o;
  auto* fl = app.add_subcommand("flatland", "Flatland world, models and scenario JSON");
  fl->add_option("map", map_path, "map file (YAML)")->required();
  fl->add_option("--out", out_dir, "output folder")->required();
  fl->add_option("--resolution", o.resolution, "map image cell size [m]");
  fl->add_option("--laser-layer", o.laser_layer, "the legs' layer (what the laser sees)");
  fl->add_option("--top-layer", o.top_layer, "the tops' layer");
  return RunTool(app, argc, argv, [&] {
    RequireRange("command line", "--resolution", o.resolution, 0.005, 1.0);
    if (o.laser_layer.empty() || o.laser_layer == o.top_layer)
      throw ValidationError("command line", "--laser-layer", o.laser_layer,
                            "needs a name other than --top-layer");
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    WriterLock lock(out_dir, "imaginav-export");
    OutputSet out(out_dir);
    scenario::ExportFlatland(map, o, out);
    out.Add("run.yaml", RunMetadataYaml(app));
    out.RefuseOverwriting({map.file(), map.catalog_file()}, "--out");
    out.Commit();
    lock.Replace(out);  // an earlier export's files the new one lacks (another map's models)
    std::fprintf(stderr, "imaginav-export: wrote %s\n", out_dir.c_str());
  });
}
