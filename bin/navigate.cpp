// imaginav-navigate: runs navigation episodes on a map's paths with one agent and writes
// episodes.csv (one row per path) and a trajectory figure per path.
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "bin/common.h"
#include "core/io.h"
#include "sim/episode.h"
#include "world/render.h"

using namespace imaginav;

int main(int argc, char** argv) {
  CLI::App app(
      "Runs navigation episodes (scan, imagination, OctoMap fusion, A*, Ceres elastic\n"
      "band, diff-drive robot) and writes episodes.csv and <path>.png.",
      "imaginav-navigate");
  std::string map_path, path_name = "all", agent_name = "none", models = "models", out_dir;
  sim::EpisodeOptions o;
  app.add_option("--map", map_path, "map file (YAML)")->required();
  app.add_option("--path", path_name, "path name, or all");
  app.add_option("--agent", agent_name, "none, dilate, oracle, or a model name (unet60, ...)");
  app.add_option("--models", models, "folder of NAME.pt / NAME.yaml for model agents");
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--seed", o.seed, "laser noise seed");
  app.add_option("--timeout", o.timeout, "simulated seconds per episode");
  app.add_option("--scan-rate", o.scan_rate, "scans per second");
  app.add_option("--control-rate", o.control_rate, "control cycles per second");
  app.add_option("--dilate-radius", o.dilate_radius, "radius of the dilate agent [m]");

  return RunTool(app, argc, argv, [&] {
    o.Validate();
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    std::vector<const world::MapPath*> paths;
    if (path_name == "all") {
      for (const auto& p : map.paths()) paths.push_back(&p);
      if (paths.empty()) throw ValidationError(map_path, "paths", "", "the map has no paths");
    } else {
      const world::MapPath* p = map.FindPath(path_name);
      if (!p) throw ValidationError(map_path, "--path", path_name, "no such path in the map");
      paths.push_back(p);
    }
    std::unique_ptr<imagination::Imaginer> model;
    sim::Agent agent{agent_name, nullptr};
    if (agent_name != "none" && agent_name != "dilate" && agent_name != "oracle") {
      if (agent_name.rfind("unet", 0) != 0)
        throw ValidationError(
            "command line", "--agent", agent_name,
            "unknown agent (none, dilate, oracle, unet60, unet60ext, unet100, unet100ext)");
      const std::string file = (std::filesystem::path(models) / (agent_name + ".pt")).string();
      model = std::make_unique<imagination::Imaginer>(file);
      agent.model = model.get();
    }
    CsvWriter csv({"map", "path", "agent", "seed", "success", "reason", "goals_reached",
                   "path_length_m", "duration_s", "average_velocity_mps", "time_under_objects_s",
                   "share_under_objects", "collisions", "min_clearance_m", "replans", "recoveries",
                   "compute_mean_ms", "compute_p95_ms"});
    OutputSet out(out_dir);
    for (const auto* p : paths) {
      const sim::EpisodeResult r = sim::RunEpisode(map, *p, agent, o);
      std::fprintf(stderr, "%s %s %s: %s after %.1f s, %.2f m, under objects %.1f%%\n",
                   map.name().c_str(), p->name.c_str(), agent_name.c_str(), r.reason.c_str(),
                   r.duration, r.path_length, 100.0 * r.share_under_objects);
      csv.Col(map.name()).Col(p->name).Col(agent_name).Col(static_cast<long long>(o.seed));
      csv.Col(r.success ? 1 : 0).Col(r.reason).Col(r.goals_reached).Col(r.path_length);
      csv.Col(r.duration).Col(r.average_velocity).Col(r.time_under_objects);
      csv.Col(r.share_under_objects).Col(r.collisions).Col(r.min_clearance).Col(r.replans);
      csv.Col(r.recoveries).Col(r.compute_mean_ms).Col(r.compute_p95_ms).EndRow();
      world::View view{map.extent(), 30.0};
      cv::Mat img = world::RenderMap(map, view, false);
      for (size_t i = 1; i < r.trajectory.size(); ++i)
        cv::line(img, view.ToPixel(r.trajectory[i - 1].position()),
                 view.ToPixel(r.trajectory[i].position()), cv::Scalar(0, 0, 230), 2, cv::LINE_AA);
      for (const auto& g : p->goals) cv::circle(img, view.ToPixel(g), 5, world::kPathColor, -1);
      out.Add(p->name + ".png", EncodePng(img));
    }
    out.Add("episodes.csv", csv.str());
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
  });
}
