// imaginav-imagine: one imagination at a pose: the network's raw probability, the Gaussian mask,
// the post-processed result, the ground truth and a figure like the paper's Fig. 7.
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>

#include "bin/common.h"
#include "core/error.h"
#include "core/io.h"
#include "imagination/dataset.h"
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
      "Runs a trained U-Net at one pose (a model that sees a memory: at the end of a seeded\n"
      "collision-free approach to it) and writes raw.pgm (the network's probability x 255),\n"
      "mask.pgm (the post-processing mask x 255), probability.pgm (raw x mask x 255), result.pgm\n"
      "(255 where probability > threshold: the imagination the agent fuses), gt.pgm (255 =\n"
      "object), figure.png and run.yaml (with the threshold and mask used).",
      "imaginav-imagine");
  app.footer(
      "Example: imaginav-imagine --model models/unet60ext.pt --map maps/test/scenario8.yaml --pose "
      "15,2.5,1.5708 --out /tmp/imagine");
  std::string model, map_path, pose_text, out_dir;
  unsigned long long seed = 1;
  ImaginerOptions io;
  sensing::LaserOptions laser;
  std::string models;
  app.add_option("--model", model,
                 "model file path/NAME.pt (NAME.yaml beside it), a model NAME of --models, or an "
                 "agent preset that runs a model (agents/NAME.yaml beside --models; its "
                 "imagination options under the flags given)")
      ->required();
  app.add_option("--models", models, "folder of NAME.pt / NAME.yaml for a model named by name")
      ->default_str("./models if it exists, else the repository's models/");
  app.add_option("--map", map_path, "map file (YAML)")->required();
  app.add_option("--pose", pose_text, "robot pose x,y,theta [m, m, rad]")->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--seed", seed, "laser noise seed");
  std::string postprocess = "calibrated";
  app.add_option("--postprocess", postprocess,
                 "calibrated (the model's mask and threshold), paper (Gaussian mask sigma 5 px, "
                 "31 x 31 kernel, threshold 0.2) or none (no mask, threshold 0.5)");
  app.add_option("--threshold", io.threshold, "override the threshold of --postprocess, in (0, 1)")
      ->default_str("--postprocess's");
  app.add_option("--mask-sigma", io.mask_sigma, "override the mask sigma of --postprocess [px]")
      ->default_str("--postprocess's");
  app.add_option("--mask-kernel", io.mask_kernel,
                 "override the mask kernel of --postprocess [px, odd]")
      ->default_str("--postprocess's");
  app.add_option("--threads", io.threads, "intra-op threads");
  std::string precision = "auto";
  app.add_option("--precision", precision,
                 "network arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)");
  tools::AddLaserFlags(app, laser);
  std::string scan_file;
  app.add_option("--scan", scan_file,
                 "imagine this scan instead of casting one: a sensor_msgs/LaserScan as YAML, as "
                 "`rostopic echo -n 1 /scan` prints it (class codes in intensities: 0 none, 1 "
                 "wall, 2 chair, 3 table), taken at --pose; for single-scan models");

  return RunTool(app, argc, argv, [&] {
    static const std::map<std::string, std::string> kFlagOf = {
        {"imaginer.threshold", "--threshold"},     {"imaginer.mask_sigma", "--mask-sigma"},
        {"imaginer.mask_kernel", "--mask-kernel"}, {"imaginer.threads", "--threads"},
        {"postprocess", "--postprocess"},          {"precision", "--precision"}};
    imagination::AgentOptions ao;
    ao.imaginer = io;
    const tools::NamedModel named = tools::ResolveModel(
        model, tools::ModelsDir(models), ao, postprocess, precision,
        [&](const std::string& field) {
          const auto it = kFlagOf.find(field);
          return it != kFlagOf.end() && app.count(it->second) > 0;
        },
        "--model");
    io = ao.imaginer;
    io.precision = imagination::ParsePrecision(precision, "--precision");
    io.postprocess = imagination::ParsePostProcessing(postprocess, "--postprocess");
    laser.Validate();
    io.Validate();
    const Pose2 pose = ParsePose(pose_text, "--pose");
    CheckOutputDir(out_dir);
    const world::Map map = tools::LoadMap(map_path);
    map.CheckRobotPose(pose, RobotDescription{}.radius, "--pose");
    const Imaginer imaginer(named.file, io);
    const sensing::SemanticLaser sensor(map, laser);
    std::mt19937_64 rng(seed);
    const ModelInfo& info = imaginer.info();
    const int size = info.size, output = info.OutputSize();
    const sensing::ObservationSpec& spec = info.observation;
    Grid8 obs, seen;  // what the model sees; the current scan's returns in its window
    if (!scan_file.empty()) {
      if (spec.kind == sensing::ObservationKind::kMemory)
        throw ValidationError("command line", "--scan", scan_file,
                              "gives one scan; model " + info.name + " sees a " + spec.Describe() +
                                  " (observation.kind)");
      const sensing::Scan scan =
          sensing::ScanFromLaserScan(sensing::ReadLaserScanYaml(scan_file), pose, scan_file);
      obs = sensing::EmbedObservation(sensing::ObservationGrid(scan, spec.size), size);
      seen = sensing::ObservationGrid(scan, size);
    } else if (spec.kind == sensing::ObservationKind::kMemory) {
      // What the robot saw on its way here: the dataset's approach (a shortest collision-free
      // path from a start 2 to 4 m away, drawn from --seed), ending at --pose.
      DatasetOptions d;
      d.memory_s = spec.memory_s;
      d.laser = laser;
      auto approach = ApproachPoses(ApproachFreeCells(map, d.robot_radius), pose, d, rng);
      if (approach.empty())
        throw ValidationError("command line", "--pose", pose_text,
                              "model " + info.name +
                                  " sees a memory, and no collision-free approach of 2 to 4 m "
                                  "ends at this pose");
      approach.back().theta = pose.theta;  // the heading asked for
      const DatasetSample s = MakeHistorySample(map, 0, sensor, approach, d, rng);
      auto window = [&](const std::vector<std::uint8_t>& cells) {
        Grid8 full = sensing::MakeWindow(pose.position(), sensing::kLargeSize);
        full.data() = cells;
        return sensing::CentreCrop(full, size);
      };
      obs = window(s.Observation(spec, sensing::kLargeSize, spec.memory_s, info.name));
      seen = window(s.scan100);
    } else {
      const sensing::Scan scan = sensor.Cast(pose, &rng);
      obs = sensing::EmbedObservation(sensing::ObservationGrid(scan, spec.size), size);
      seen = sensing::ObservationGrid(scan, size);
    }
    // The laser panel shows every return in the window; a 60 x 60 observation is boxed in the
    // 100 x 100 figure.
    cv::Mat laser_panel = ScanPanel(seen);
    if (size > spec.size) {
      const int o = (size - spec.size) / 2;
      cv::rectangle(laser_panel, cv::Rect(o, o, spec.size, spec.size), cv::Scalar(0, 0, 230));
    }
    const Imagination im = imaginer.Run(obs);
    const Grid8 gt = sensing::GroundTruth(map, pose.position(), output, info.extended);

    OutputSet out(out_dir);
    out.Add("raw.pgm", ProbabilityPgm(im.raw));
    out.Add("mask.pgm", ProbabilityPgm(im.mask));
    out.Add("probability.pgm", ProbabilityPgm(im.result));
    out.Add("result.pgm", EncodePgm(im.occupied, true));
    out.Add("gt.pgm", EncodePgm(gt, true));
    out.Add(
        "figure.png",
        EncodePng(FigureRow(
            {{"ground truth", MaskPanel(gt)},
             {size > spec.size ? "laser scan (box: observed)" : "laser scan", laser_panel},
             {spec.kind == sensing::ObservationKind::kMemory ? "semantic memory" : "semantic scan",
              LabelPanel(obs)},
             {"mask", ProbabilityPanel(im.mask)},
             {"raw imagination", ProbabilityPanel(im.raw)},
             {"result", MaskPanel(im.occupied)}},
            size == 60 ? 4 : 3)));
    // The post-processing actually used (--postprocess's values unless overridden).
    const bool masked = imaginer.mask_kernel() != 0;
    out.Add("run.yaml",
            RunMetadataYaml(app, {}, true) +
                "used:\n  postprocess: " + PostProcessingName(imaginer.postprocess()) +
                "\n  threshold: " + FormatValue(imaginer.threshold()) + "\n  mask_sigma: " +
                (masked ? FormatValue(imaginer.mask_sigma()) : std::string("none")) +
                "\n  mask_kernel: " +
                (masked ? std::to_string(imaginer.mask_kernel()) : std::string("none")) +
                "\n  erode: " + std::to_string(io.erode) + "\n  agent: " + named.label +
                "\n  model: " + named.file + "\n");
    out.Commit();
    std::fprintf(stderr, "imaginav-imagine: wrote %s\n", out_dir.c_str());
  });
}
