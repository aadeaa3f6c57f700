// imaginav-scan: one semantic laser scan at a pose, its egocentric inputs and ground truths.
#include <cmath>

#include "bin/common.h"
#include "core/io.h"
#include "sensing/egocentric.h"
#include "sensing/scene.h"

using namespace imaginav;

namespace {

std::string ScanCsv(const sensing::Scan& scan) {
  CsvWriter csv({"beam", "angle_rad", "range_m", "hit", "class", "type_id", "object"});
  for (size_t i = 0; i < scan.beams.size(); ++i) {
    const auto& b = scan.beams[i];
    const bool obj = b.kind == sensing::HitKind::kObject;
    csv.Col(static_cast<long long>(i)).Col(b.angle).Col(b.range);
    csv.Col(b.kind == sensing::HitKind::kNone ? "none" : obj ? "object" : "wall");
    csv.Col(obj ? world::ClassName(b.cls) : "").Col(b.type_id).Col(obj ? b.index : -1);
    csv.EndRow();
  }
  return csv.str();
}

// The egocentric inputs (one PGM per channel, 60 x 60 and 100 x 100) and the four truths.
void AddInputsAndTruths(const world::Map& map, const Pose2& pose, const sensing::Scan& scan,
                        OutputSet& out) {
  const Grid8 obs60 = sensing::ObservationGrid(scan, sensing::kObservedSize);
  const Grid8 obs100 = sensing::EmbedObservation(obs60, sensing::kLargeSize);
  for (const auto* g : {&obs60, &obs100}) {
    for (int c = 0; c < sensing::kNumChannels; ++c) {
      Grid8 ch(g->width(), g->height(), g->resolution(), g->origin(), 0);
      for (size_t i = 0; i < ch.size(); ++i) ch.data()[i] = g->data()[i] == c;
      out.Add("input" + std::to_string(g->width()) + "_" + sensing::kChannelNames[c] + ".pgm",
              EncodePgm(ch, true));
    }
  }
  for (int size : {sensing::kObservedSize, sensing::kLargeSize})
    for (bool ext : {false, true})
      out.Add("gt" + std::to_string(size) + (ext ? "ext" : "") + ".pgm",
              EncodePgm(sensing::GroundTruth(map, pose.position(), size, ext), true));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Casts one semantic laser scan and writes scan.csv, the egocentric 60x60 and\n"
      "100x100 inputs (one PGM per channel), the four ground truths and scene.png.",
      "imaginav-scan");
  app.footer(
      "Example: imaginav-scan --map maps/test/scenario6.yaml --pose 3.8,6.2,1.5708 --out "
      "/tmp/scan");
  std::string map_path, pose_text, out_dir;
  unsigned long long seed = 1;
  double robot_radius = RobotDescription{}.radius;
  sensing::LaserOptions laser;
  app.add_option("--map", map_path, "map file (YAML)")->required();
  app.add_option("--pose", pose_text, "robot pose x,y,theta [m, m, rad]")->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--seed", seed, "noise seed");
  app.add_option("--robot-radius", robot_radius, "robot radius for the pose check [m]");
  tools::AddLaserFlags(app, laser);

  return RunTool(app, argc, argv, [&] {
    laser.Validate();
    const Pose2 pose = ParsePose(pose_text, "--pose");
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    map.CheckRobotPose(pose, robot_radius, "--pose");

    const sensing::SemanticLaser sensor(map, laser);
    std::mt19937_64 rng(seed);
    const sensing::Scan scan = sensor.Cast(pose, &rng);

    OutputSet out(out_dir);
    out.Add("scan.csv", ScanCsv(scan));
    AddInputsAndTruths(map, pose, scan, out);
    out.Add("scene.png", EncodePng(sensing::RenderScene(map, scan)));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
    std::fprintf(stderr, "imaginav-scan: wrote %s (%zu beams)\n", out_dir.c_str(),
                 scan.beams.size());
  });
}
