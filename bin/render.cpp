// imaginav-render: a whole map as map_server PGM + YAML and as a coloured PNG.
#include "world/render.h"

#include "bin/common.h"
#include "core/io.h"
#include "core/options.h"
#include "world/raster.h"

using namespace imaginav;

int main(int argc, char** argv) {
  CLI::App app(
      "Writes map.pgm + map.yaml (map_server: walls and legs occupied) and map.png\n"
      "(walls, legs, tops by class, paths).",
      "imaginav-render");
  app.footer("Example: imaginav-render --map maps/test/scenario6.yaml --out /tmp/render");
  std::string map_path, out_dir;
  double resolution = 0.05, ppm = 40.0;
  app.add_option("--map", map_path, "map file (YAML)")->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--resolution", resolution, "map_server resolution [m/cell]");
  app.add_option("--pixels-per-meter", ppm, "scale of map.png");

  return RunTool(app, argc, argv, [&] {
    RequireRange("command line", "--resolution", resolution, 0.005, 1.0);
    RequireRange("command line", "--pixels-per-meter", ppm, 1.0, 400.0);
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    OutputSet out(out_dir);
    AddMapServer(out, "map", world::OccupancyMap(map, resolution));
    const world::View view{map.extent(), ppm};
    cv::Mat img = world::RenderMap(map, view, true);
    std::vector<world::LegendRow> legend = world::MapLegend(map);
    if (!map.paths().empty()) {
      legend.push_back({"path start (named)", world::kStartColor, world::LegendMark::kSquare});
      legend.push_back({"goal", world::kGoalColor, world::LegendMark::kDisc});
      legend.push_back({"straight legs of a path", world::kPathColor, world::LegendMark::kLine});
    }
    world::DrawScaleBar(img, view);
    img = world::WithLegend(img, legend);
    out.Add("map.png", EncodePng(img));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.RefuseOverwriting({map.file(), map.catalog_file()}, "--out");
    out.Commit();
    std::fprintf(stderr, "imaginav-render: wrote %s\n", out_dir.c_str());
  });
}
