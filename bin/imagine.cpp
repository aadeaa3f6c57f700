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

struct Args {
  std::string model, models, map_path, pose_text, out_dir, scan_file;
  std::string postprocess = "calibrated", precision = "auto";
  unsigned long long seed = 1;
  ImaginerOptions io;
  sensing::LaserOptions laser;
};

void AddFlags(CLI::App& app, Args& a) {
  app.add_option("--model", a.model,
                 "model file path/NAME.pt (NAME.yaml beside it), a model NAME of --models, or an "
                 "agent preset that runs a model (agents/NAME.yaml beside --models; its "
                 "imagination options under the flags given)")
      ->required();
  app.add_option("--models", a.models, "folder of NAME.pt / NAME.yaml for a model named by name")
      ->default_str("./models if it exists, else the repository's models/");
  app.add_option("--map", a.map_path, "map file (YAML)")->required();
  app.add_option("--pose", a.pose_text, "robot pose x,y,theta [m, m, rad]")->required();
  app.add_option("--out", a.out_dir, "output folder")->required();
  app.add_option("--seed", a.seed, "laser noise seed");
  app.add_option("--postprocess", a.postprocess,
                 "calibrated (the model's mask and threshold), paper (Gaussian mask sigma 5 px, "
                 "31 x 31 kernel, threshold 0.2) or none (no mask, threshold 0.5)");
  app.add_option("--threshold", a.io.threshold,
                 "override the threshold of --postprocess, in (0, 1)")
      ->default_str("--postprocess's");
  app.add_option("--mask-sigma", a.io.mask_sigma, "override the mask sigma of --postprocess [px]")
      ->default_str("--postprocess's");
  app.add_option("--mask-kernel", a.io.mask_kernel,
                 "override the mask kernel of --postprocess [px, odd]")
      ->default_str("--postprocess's");
  app.add_option("--threads", a.io.threads, "intra-op threads");
  app.add_option("--precision", a.precision,
                 "network arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)");
  tools::AddLaserFlags(app, a.laser);
  app.add_option("--scan", a.scan_file,
                 "imagine this scan instead of casting one: a sensor_msgs/LaserScan as YAML, as "
                 "`rostopic echo -n 1 /scan` prints it (class codes in intensities: 0 none, 1 "
                 "wall, 2 chair, 3 table), taken at --pose; for single-scan models");
}

// The model as --model names it, with a preset's imagination options under the flags given.
tools::NamedModel ResolveOptions(Args& a, const CLI::App& app) {
  static const std::map<std::string, std::string> kFlagOf = {
      {"imaginer.threshold", "--threshold"},     {"imaginer.mask_sigma", "--mask-sigma"},
      {"imaginer.mask_kernel", "--mask-kernel"}, {"imaginer.threads", "--threads"},
      {"postprocess", "--postprocess"},          {"precision", "--precision"}};
  a.io.precision = imagination::ParsePrecision(a.precision, "--precision");
  a.io.postprocess = imagination::ParsePostProcessing(a.postprocess, "--postprocess");
  imagination::AgentOptions ao;
  ao.imaginer = a.io;
  tools::NamedModel named = tools::ResolveModel(
      a.model, tools::ModelsDir(a.models), ao,
      [&](const std::string& field) {
        const auto it = kFlagOf.find(field);
        return it != kFlagOf.end() && app.count(it->second) > 0;
      },
      "--model");
  a.io = ao.imaginer;
  a.laser.Validate();
  a.io.Validate();
  return named;
}

// What the model sees at the pose, and the current scan's returns in its window.
struct Observed {
  Grid8 obs, seen;
};

// A memory model: what the robot saw on its way here, the dataset's approach (a shortest
// collision-free path from a start 2 to 4 m away, drawn from --seed), ending at the pose.
Observed MemoryObservation(const Args& a, const world::Map& map, const Pose2& pose,
                           const sensing::SemanticLaser& sensor, const ModelInfo& info,
                           std::mt19937_64& rng) {
  const sensing::ObservationSpec& spec = info.observation;
  DatasetOptions d;
  d.memory_s = spec.memory_s;
  d.laser = a.laser;
  auto approach = ApproachPoses(ApproachFreeCells(map, d.robot_radius), pose, d, rng);
  if (approach.empty())
    throw ValidationError("command line", "--pose", a.pose_text,
                          "model " + info.name +
                              " sees a memory, and no collision-free approach of 2 to 4 m ends "
                              "at this pose");
  approach.back().theta = pose.theta;  // the heading asked for
  const DatasetSample s = MakeHistorySample(map, 0, sensor, approach, d, rng);
  auto window = [&](const std::vector<std::uint8_t>& cells) {
    Grid8 full = sensing::MakeWindow(pose.position(), sensing::kLargeSize);
    full.data() = cells;
    return sensing::CentreCrop(full, info.size);
  };
  return {window(s.Observation(spec, sensing::kLargeSize, spec.memory_s, info.name)),
          window(s.scan100)};
}

Observed Observe(const Args& a, const world::Map& map, const Pose2& pose, const ModelInfo& info) {
  const sensing::SemanticLaser sensor(map, a.laser);
  std::mt19937_64 rng(a.seed);
  const sensing::ObservationSpec& spec = info.observation;
  if (spec.kind == sensing::ObservationKind::kMemory) {
    if (!a.scan_file.empty())
      throw ValidationError("command line", "--scan", a.scan_file,
                            "gives one scan; model " + info.name + " sees a " + spec.Describe() +
                                " (observation.kind)");
    return MemoryObservation(a, map, pose, sensor, info, rng);
  }
  const sensing::Scan scan =
      a.scan_file.empty()
          ? sensor.Cast(pose, &rng)
          : sensing::ScanFromLaserScan(sensing::ReadLaserScanYaml(a.scan_file), pose, a.scan_file);
  return {sensing::EmbedObservation(sensing::ObservationGrid(scan, spec.size), info.size),
          sensing::ObservationGrid(scan, info.size)};
}

// The figure like the paper's Fig. 7: truth, scan (a 60 x 60 observation boxed in the 100 x 100
// figure), what the model sees, mask, raw imagination and result.
Bytes Figure(const Observed& o, const Imagination& im, const Grid8& gt, const ModelInfo& info) {
  const sensing::ObservationSpec& spec = info.observation;
  const int size = info.size;
  cv::Mat laser_panel = ScanPanel(o.seen);
  if (size > spec.size) {
    const int b = (size - spec.size) / 2;
    cv::rectangle(laser_panel, cv::Rect(b, b, spec.size, spec.size), cv::Scalar(0, 0, 230));
  }
  const bool memory = spec.kind == sensing::ObservationKind::kMemory;
  return EncodePng(
      FigureRow({{"ground truth", MaskPanel(gt)},
                 {size > spec.size ? "laser scan (box: observed)" : "laser scan", laser_panel},
                 {memory ? "semantic memory" : "semantic scan", LabelPanel(o.obs)},
                 {"mask", ProbabilityPanel(im.mask)},
                 {"raw imagination", ProbabilityPanel(im.raw)},
                 {"result", MaskPanel(im.occupied)}},
                size == 60 ? 4 : 3));
}

// run.yaml with the post-processing actually used (--postprocess's values unless overridden).
std::string RunYaml(const CLI::App& app, const Imaginer& imaginer, const Args& a,
                    const tools::NamedModel& named) {
  const bool masked = imaginer.mask_kernel() != 0;
  return RunMetadataYaml(app, {}, true) +
         "used:\n  postprocess: " + PostProcessingName(imaginer.postprocess()) +
         "\n  threshold: " + FormatValue(imaginer.threshold()) +
         "\n  mask_sigma: " + (masked ? FormatValue(imaginer.mask_sigma()) : std::string("none")) +
         "\n  mask_kernel: " +
         (masked ? std::to_string(imaginer.mask_kernel()) : std::string("none")) +
         "\n  erode: " + std::to_string(a.io.erode) + "\n  agent: " + named.label +
         "\n  model: " + named.file + "\n";
}

void Run(Args& a, const CLI::App& app) {
  const tools::NamedModel named = ResolveOptions(a, app);
  const Pose2 pose = ParsePose(a.pose_text, "--pose");
  CheckOutputDir(a.out_dir);
  const world::Map map = tools::LoadMap(a.map_path);
  map.CheckRobotPose(pose, RobotDescription{}.radius, "--pose");
  const Imaginer imaginer(named.file, a.io);
  const ModelInfo& info = imaginer.info();
  const Observed o = Observe(a, map, pose, info);
  const Imagination im = imaginer.Run(o.obs);
  const Grid8 gt = sensing::GroundTruth(map, pose.position(), info.OutputSize(), info.extended);
  OutputSet out(a.out_dir);
  out.Add("raw.pgm", ProbabilityPgm(im.raw));
  out.Add("mask.pgm", ProbabilityPgm(im.mask));
  out.Add("probability.pgm", ProbabilityPgm(im.result));
  out.Add("result.pgm", EncodePgm(im.occupied, true));
  out.Add("gt.pgm", EncodePgm(gt, true));
  out.Add("figure.png", Figure(o, im, gt, info));
  out.Add("run.yaml", RunYaml(app, imaginer, a, named));
  out.Commit();
  std::fprintf(stderr, "imaginav-imagine: wrote %s\n", a.out_dir.c_str());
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
  Args a;
  AddFlags(app, a);
  return RunTool(app, argc, argv, [&] { Run(a, app); });
}
