// imaginav-train: trains one imagination U-Net on a dataset file and writes NAME.pt (fp16),
// NAME.yaml (metadata) and NAME.train.csv (loss and validation IoU per epoch). A checkpoint
// (NAME.ckpt) is written after every epoch; --resume continues from it.
#include "imagination/train.h"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "bin/common.h"
#include "core/io.h"
#include "imagination/dataset_format.h"
#include "imagination/imaginer.h"
#include "sensing/egocentric.h"

using namespace imaginav;
using namespace imaginav::imagination;

namespace {

std::string LogCsv(const std::vector<EpochLog>& log) {
  CsvWriter csv({"epoch", "lr", "train_loss", "val_loss", "val_iou", "seconds"});
  for (const auto& l : log)
    csv.Col(l.epoch)
        .Col(l.lr)
        .Col(l.train_loss)
        .Col(l.val_loss)
        .Col(l.val_iou)
        .Col(l.seconds)
        .EndRow();
  return csv.str();
}

// The calibration grid: mask sigmas [px] (kernel 6 sigma + 1, the paper's 31 for 5 px) and
// thresholds. The paper's post-processing (5 px, 31, 0.2) is one of its points, and so is no mask
// at all (every threshold). The sigmas start at kSigmas and double while the best lies on the
// largest, up to kMaxSigma, so the optimum is never the edge of the search unless the edge is
// that large (a mask that wide is flat over the window: no mask, which is searched too).
const std::vector<double> kSigmas = {5.0, 10.0, 20.0, 40.0};
constexpr double kMaxSigma = 640.0;
const std::vector<double> kThresholds = {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.25,
                                         0.3,   0.35, 0.4,  0.45, 0.5,  0.6,  0.7, 0.8,  0.9};
int KernelFor(double sigma) {
  return sigma == 5.0 ? 31 : 2 * static_cast<int>(std::lround(3 * sigma)) + 1;
}

struct CalibrationGrid {
  std::vector<double> sigmas;            // searched; 0 stands for no mask
  std::vector<std::vector<double>> iou;  // [sigma][threshold], pooled over the samples
  double none_iou = 0;                   // raw probability > 0.5, no mask
  double paper_iou = 0;                  // the paper's post-processing (PaperMask, 0.2)
};

// Pooled IoU of the post-processed imagination on the validation samples for every sigma and
// threshold of the grid: the network runs once per sample, the masks are applied after.
CalibrationGrid Calibrate(const std::string& model, const DatasetReader& data,
                          const TrainOptions& o, const std::vector<size_t>& samples) {
  ImaginerOptions io;
  io.threads = o.threads;
  io.precision = o.precision;
  io.postprocess = PostProcessing::kNone;
  const Imaginer imaginer(model, io);
  const int window = o.Window(), out = o.size, off = (window - out) / 2;
  // The network's probabilities, the window's object hits and the truth, once per sample.
  std::vector<GridF> raws;
  std::vector<Grid8> hits;
  std::vector<std::vector<std::uint8_t>> truths;
  Progress progress("calibration", static_cast<long long>(samples.size()));
  for (size_t j = 0; j < samples.size(); ++j) {
    const DatasetSample s = data.Get(samples[j]);
    Grid8 labels(window, window, 0.05, Point2(0, 0));
    labels.data() = s.Observation(o.observation, window, data.header().memory_s, o.data);
    raws.push_back(imaginer.Run(labels).raw);
    hits.push_back(sensing::ObjectHits(labels));
    truths.push_back(s.Truth(out, o.extended));
    progress.Update(static_cast<long long>(j) + 1);
  }
  progress.Finish();
  const size_t nt = kThresholds.size();
  CalibrationGrid g;
  // One row of the grid: sigma 0 is no mask.
  auto row = [&](double sigma) {
    std::vector<double> inter(nt, 0), uni(nt, 0);
    for (size_t j = 0; j < raws.size(); ++j) {
      const GridF mask = sigma > 0 ? GaussianHitMask(hits[j], KernelFor(sigma), sigma) : GridF();
      const auto& gt = truths[j];
      for (int iy = 0; iy < out; ++iy)
        for (int ix = 0; ix < out; ++ix) {
          const size_t c = static_cast<size_t>(iy) * out + ix;
          const double m = sigma > 0 ? mask.at(ix + off, iy + off) : 1.0;
          const double v = raws[j].data()[c] * m;
          for (size_t k = 0; k < nt; ++k) {
            const bool p = v > kThresholds[k];
            inter[k] += p && gt[c];
            uni[k] += p || gt[c];
          }
        }
    }
    std::vector<double> iou(nt, 1.0);
    for (size_t k = 0; k < nt; ++k)
      if (uni[k] > 0) iou[k] = inter[k] / uni[k];
    g.sigmas.push_back(sigma);
    g.iou.push_back(iou);
  };
  row(0.0);
  for (double sigma : kSigmas) row(sigma);
  // Extend while the best mask is the widest searched.
  for (;;) {
    size_t best = 0;
    double best_iou = -1;
    for (size_t a = 0; a < g.sigmas.size(); ++a)
      for (size_t k = 0; k < nt; ++k)
        if (g.iou[a][k] > best_iou) best_iou = g.iou[a][k], best = a;
    const double widest = g.sigmas.back();
    if (g.sigmas[best] != widest || widest * 2 > kMaxSigma) break;
    row(widest * 2);
  }
  const size_t half = static_cast<size_t>(std::find(kThresholds.begin(), kThresholds.end(), 0.5) -
                                          kThresholds.begin());
  g.none_iou = g.iou[0][half];
  double inter = 0, uni = 0;
  for (size_t j = 0; j < raws.size(); ++j) {
    const GridF mask = PaperMask(hits[j]);
    for (int iy = 0; iy < out; ++iy)
      for (int ix = 0; ix < out; ++ix) {
        const size_t c = static_cast<size_t>(iy) * out + ix;
        const bool p = raws[j].data()[c] * mask.at(ix + off, iy + off) > 0.2;
        inter += p && truths[j][c];
        uni += p || truths[j][c];
      }
  }
  g.paper_iou = uni > 0 ? inter / uni : 1.0;
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Trains an imagination U-Net (weighted BCE with W_alpha, Adam, 8-fold symmetry\n"
      "augmentation) and writes the model, its metadata and a CSV log.",
      "imaginav-train");
  app.footer(
      "Example: imaginav-train --data data/train --size 60 --truth ext --out models/mine.pt "
      "--epochs 5");
  TrainOptions o;
  std::string truth = "normal", out;
  bool calibrate = true, calibrate_only = false;
  app.add_option("--data", o.data, "dataset file (dataset.bin) or the folder holding it")
      ->required();
  app.add_option("--size", o.size, "the window it imagines (output): 60 or 100")->required();
  std::string observation = "scan";
  int observation_size = 60;
  app.add_option("--observation", observation,
                 "what it sees: scan (the current scan) or memory (the semantic memory of the "
                 "last --memory-s seconds; needs a dataset with history)");
  app.add_option("--observation-size", observation_size,
                 "the observed window: 60 or 100 (60 in a 100 output is embedded in unknown "
                 "cells; 100 with a 60 output imagines the centre)");
  app.add_option("--memory-s", o.observation.memory_s, "memory: seconds of scans (the dataset's)");
  app.add_option("--truth", truth, "ground truth: normal or ext")->required();
  app.add_option("--out", out, "model file models/NAME.pt")->required();
  app.add_option("--epochs", o.epochs, "epochs");
  app.add_option("--batch", o.batch, "batch size");
  app.add_option("--lr", o.lr, "initial learning rate (cosine schedule)");
  app.add_option("--lr-min", o.lr_min, "final learning rate");
  app.add_option("--val-fraction", o.val_fraction, "share of samples held out for validation");
  app.add_option("--max-samples", o.max_samples, "train on at most this many samples (0: all)");
  app.add_option("--max-val-samples", o.max_val_samples,
                 "validate and calibrate on at most this many samples (0: all)");
  app.add_option("--val-maps", o.val_maps,
                 "validate and calibrate on the samples of these dataset maps (names, or a "
                 "comma-separated list), and train on none of them; without it the last "
                 "--val-fraction of the samples validates")
      ->delimiter(',');
  app.add_option("--exclude-maps", o.exclude_maps,
                 "dataset maps to neither train nor validate on (another model's validation "
                 "maps)")
      ->delimiter(',');
  app.add_option("--seed", o.seed, "seed");
  app.add_option("--threads", o.threads, "intra-op threads");
  std::string precision = "auto";
  app.add_option("--precision", precision,
                 "training arithmetic: fp32, bf16 (mixed precision: bf16 convolutions, fp32 "
                 "weights) or auto (bf16 where the CPU has bf16 units)");
  app.add_option("--init", o.init, "start from these weights (fine-tuning)");
  app.add_flag("--resume", o.resume, "continue from the checkpoint NAME.ckpt");
  app.add_option("--calibrate", calibrate, "pick the threshold on the validation split");
  app.add_flag("--calibrate-only", calibrate_only,
               "no training: recalibrate the mask and threshold of the existing --out model on "
               "its validation maps (or --val-maps), recording the calibration in its metadata");

  return RunTool(app, argc, argv, [&] {
    if (truth != "normal" && truth != "ext")
      throw ValidationError("command line", "--truth", truth, "must be normal or ext");
    o.extended = truth == "ext";
    o.observation.kind =
        sensing::ParseObservationKind(observation, "command line", "--observation");
    o.observation.size = observation_size;
    o.precision = ParsePrecision(precision, "--precision");
    if (std::filesystem::is_directory(o.data))
      o.data = (std::filesystem::path(o.data) / "dataset.bin").string();
    const std::filesystem::path outp(out);
    if (outp.extension() != ".pt")
      throw ValidationError("command line", "--out", out, "must end in .pt");
    const std::string out_dir = outp.parent_path().empty() ? "." : outp.parent_path().string();
    CheckOutputDir(out_dir);
    std::filesystem::create_directories(out_dir);
    std::filesystem::path ckpt = outp;
    ckpt.replace_extension(".ckpt");
    o.checkpoint = ckpt.string();
    o.Validate();
    const DatasetReader data(o.data);  // checks the file before any work
    const std::string name = outp.stem().string();
    const std::string log_path = (outp.parent_path() / (name + ".train.csv")).string();

    // --calibrate-only without --val-maps calibrates on the model's own validation maps.
    std::optional<ModelInfo> existing;
    if (calibrate_only) {
      existing = ModelInfo::Load(ModelInfo::PathFor(out));
      if (o.val_maps.empty()) o.val_maps = existing->val_maps;
      o.observation = existing->observation;  // the model's, whatever the flags say
      o.size = existing->OutputSize();
      if (o.extended != existing->extended)
        throw ValidationError("command line", "--truth", truth,
                              ModelInfo::PathFor(out) + " was trained on the " +
                                  (existing->extended ? "ext" : "normal") + " truth");
      if (o.val_maps.empty())
        throw ValidationError(ModelInfo::PathFor(out), "validation.maps", "",
                              "records no validation maps: give --val-maps");
    }
    const Split split = TrainValSplit(data, o);
    if (o.val_maps.empty())
      std::fprintf(stderr,
                   "imaginav-train: warning: validating on the last %.0f %% of the samples, from "
                   "the training maps themselves; --val-maps validates on maps of their own\n",
                   100.0 * o.val_fraction);
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(data.header().checksum));
    // Picks the mask sigma and threshold with the best pooled validation IoU after
    // post-processing, on the validation maps, and records the search in the metadata.
    auto calibrate_into = [&](const std::string& model, ModelInfo& info) {
      const CalibrationGrid g = Calibrate(model, data, o, split.val);
      double best_iou = -1;
      // No mask first: a mask must be strictly better to be chosen.
      for (size_t a = 0; a < g.sigmas.size(); ++a)
        for (size_t k = 0; k < kThresholds.size(); ++k) {
          std::fprintf(stderr, "sigma %.0f px%s, threshold %.3f: validation IoU %.4f\n",
                       g.sigmas[a], g.sigmas[a] == 0 ? " (no mask)" : "", kThresholds[k],
                       g.iou[a][k]);
          if (g.iou[a][k] > best_iou) {
            best_iou = g.iou[a][k];
            info.threshold = kThresholds[k];
            info.mask_sigma = g.sigmas[a];
            info.mask_kernel = g.sigmas[a] > 0 ? KernelFor(g.sigmas[a]) : 0;
          }
        }
      info.val_iou_post = best_iou;
      info.val_maps = split.val_maps;
      info.val_samples = static_cast<long long>(split.val.size());
      info.calibration.revision = GitRevision();
      info.calibration.sigmas = g.sigmas;
      info.calibration.thresholds = kThresholds;
      info.calibration.paper_iou = g.paper_iou;
      info.calibration.none_iou = g.none_iou;
    };
    if (calibrate_only) {
      ModelInfo& info = *existing;
      // A model file from before observations were recorded reads as a model of the current
      // 60 x 60 scan; one whose metadata declares another observation gets it recorded here,
      // beside the same weights, so that it loads.
      const TrainedFor recorded = {info.size, true, info.observation, info.OutputSize()};
      std::optional<Network> restamp;
      {
        Network net = Network::Load(out);
        const TrainedFor& t = net.trained();
        const TrainedFor legacy = TrainedFor::Legacy(t.size);
        if (!t.has_observation && (t.size == 0 || recorded.observation != legacy.observation ||
                                   recorded.output != legacy.output))
          restamp = std::move(net);
      }
      const std::string tmp_model = (outp.parent_path() / ("." + name + ".new.pt")).string();
      if (restamp) {
        restamp->Save(tmp_model, true, recorded);
        WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
      }
      calibrate_into(restamp ? tmp_model : out, info);
      WriteFileAtomic(ModelInfo::PathFor(out), info.ToYaml());
      if (restamp) {
        std::filesystem::rename(tmp_model, out);
        std::filesystem::remove(ModelInfo::PathFor(tmp_model));
        std::fprintf(stderr, "imaginav-train: recorded the %s observation in %s\n",
                     info.observation.Describe().c_str(), out.c_str());
      }
      std::fprintf(stderr,
                   "imaginav-train: recalibrated %s (sigma %.0f px, threshold %.3f, IoU %.4f)\n",
                   out.c_str(), info.mask_sigma, info.threshold, info.val_iou_post);
      return;
    }

    std::optional<Progress> progress;  // created at the first step, when the total is known
    TrainResult r = Train(
        o,
        [&](long long done, long long total) {
          if (!progress) progress.emplace("imaginav-train " + name, total);
          progress->Update(done);
        },
        [&](const EpochLog& l) {
          std::fprintf(stderr,
                       "\nepoch %d: lr %.2e train_loss %.4f val_loss %.4f val_iou %.4f (%.0f s)\n",
                       l.epoch, l.lr, l.train_loss, l.val_loss, l.val_iou, l.seconds);
        });
    double seconds = 0;
    for (const auto& l : r.log) seconds += l.seconds;

    ModelInfo info;
    info.name = name;
    info.size = o.Window();
    info.observation = o.observation;
    info.output = o.size;
    info.extended = o.extended;
    info.dataset = o.data;
    info.maps = data.header().maps;
    info.samples = static_cast<long long>(data.size());
    info.seed = data.header().seed;
    info.dataset_hash = hash;
    info.epochs = o.epochs;
    info.init = o.init;
    info.training.maps = split.train_maps;
    for (const auto& m : data.header().maps)
      if (std::find(split.train_maps.begin(), split.train_maps.end(), m) ==
              split.train_maps.end() &&
          std::find(split.val_maps.begin(), split.val_maps.end(), m) == split.val_maps.end())
        info.training.excluded_maps.push_back(m);
    info.training.samples = static_cast<long long>(split.train.size());
    info.training.batch = o.batch;
    info.training.lr = o.lr;
    info.training.lr_min = o.lr_min;
    info.training.schedule = "cosine";
    info.training.seed = o.seed;
    info.training.precision = PrecisionName(o.precision);
    info.training.threads = o.threads;
    info.training.augmentation = "8 symmetries of the square";
    info.val_maps = split.val_maps;
    info.val_samples = static_cast<long long>(split.val.size());
    info.val_loss = r.log.back().val_loss;
    info.val_iou = r.log.back().val_iou;
    info.train_seconds = seconds;
    info.revision = GitRevision();
    // Write under temporary names first: the model and metadata appear together.
    const std::string tmp_model = (outp.parent_path() / ("." + name + ".new.pt")).string();
    r.network.Save(tmp_model, true, {o.Window(), true, o.observation, o.size});
    WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
    if (calibrate) calibrate_into(tmp_model, info);
    WriteFileAtomic(log_path, LogCsv(r.log));
    WriteFileAtomic(ModelInfo::PathFor(out), info.ToYaml());
    std::filesystem::rename(tmp_model, out);
    std::filesystem::remove(ModelInfo::PathFor(tmp_model));
    std::fprintf(stderr, "imaginav-train: wrote %s (threshold %.3f, validation IoU %.4f)\n",
                 out.c_str(), info.threshold, info.val_iou_post);
  });
}
