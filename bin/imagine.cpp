// imaginav-imagine: one imagination at a pose: the network's raw probability, the Gaussian mask,
// the post-processed result, the ground truth and a figure like the paper's Fig. 7.
#include "bin/common.h"
#include "core/io.h"
#include "imagination/figure.h"
#include "imagination/imaginer.h"
#include "sensing/egocentric.h"

using namespace imaginav;
using namespace imaginav::imagination;

namespace {

Bytes ProbabilityPgm(const GridF& p) {
  Grid8 q(p.width(), p.height(), p.resolution(), p.origin(), 0);
  for (size_t i = 0; i < q.size(); ++i)
    q.data()[i] =
        static_cast<unsigned char>(std::lround(255.0 * std::clamp(p.data()[i], 0.f, 1.f)));
  return EncodePgm(q);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Runs a trained U-Net at one pose and writes raw.pgm, mask.pgm, result.pgm\n"
      "(probabilities x 255), gt.pgm (255 = object) and figure.png.",
      "imaginav-imagine");
  std::string model, map_path, pose_text, out_dir;
  unsigned long long seed = 1;
  ImaginerOptions io;
  sensing::LaserOptions laser;
  app.add_option("--model", model, "model file models/NAME.pt (NAME.yaml beside it)")->required();
  app.add_option("--map", map_path, "map file (YAML)")->required();
  app.add_option("--pose", pose_text, "robot pose x,y,theta")->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--seed", seed, "laser noise seed");
  app.add_option("--threshold", io.threshold, "override the model's threshold");
  app.add_option("--mask-sigma", io.mask_sigma,
                 "override the model's mask sigma [px] (the paper's: 5, with --mask-kernel 31)");
  app.add_option("--mask-kernel", io.mask_kernel, "override the model's mask kernel [px, odd]");
  app.add_option("--threads", io.threads, "intra-op threads");
  std::string precision = "auto";
  app.add_option("--precision", precision,
                 "network arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)");
  tools::AddLaserFlags(app, laser);

  return RunTool(app, argc, argv, [&] {
    io.precision = imagination::ParsePrecision(precision, "--precision");
    laser.Validate();
    io.Validate();
    const Pose2 pose = ParsePose(pose_text, "--pose");
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    map.CheckRobotPose(pose, RobotDescription{}.radius, "--pose");
    const Imaginer imaginer(model, io);
    const sensing::SemanticLaser sensor(map, laser);
    std::mt19937_64 rng(seed);
    const sensing::Scan scan = sensor.Cast(pose, &rng);
    const int size = imaginer.info().size;
    const Grid8 obs = sensing::EmbedObservation(sensing::ObservationGrid(scan), size);
    const Imagination im = imaginer.Run(obs);
    const Grid8 gt = sensing::GroundTruth(map, pose.position(), size, imaginer.info().extended);

    OutputSet out(out_dir);
    out.Add("raw.pgm", ProbabilityPgm(im.raw));
    out.Add("mask.pgm", ProbabilityPgm(im.mask));
    out.Add("result.pgm", ProbabilityPgm(im.result));
    out.Add("gt.pgm", EncodePgm(gt, true));
    out.Add("figure.png", EncodePng(FigureRow({{"ground truth", MaskPanel(gt)},
                                               {"laser scan", ScanPanel(obs)},
                                               {"semantic scan", LabelPanel(obs)},
                                               {"mask", ProbabilityPanel(im.mask)},
                                               {"raw imagination", ProbabilityPanel(im.raw)},
                                               {"result", MaskPanel(im.occupied)}},
                                              size == 60 ? 4 : 3)));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
    std::fprintf(stderr, "imaginav-imagine: wrote %s\n", out_dir.c_str());
  });
}
