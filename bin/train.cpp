// imaginav-train: trains one imagination U-Net on a dataset file and writes NAME.pt (fp16),
// NAME.yaml (metadata) and NAME.train.csv (loss and validation IoU per epoch). A checkpoint
// (NAME.ckpt) is written after every epoch; --resume continues from it.
#include "imagination/train.h"

#include <filesystem>
#include <optional>

#include "bin/common.h"
#include "core/io.h"
#include "imagination/dataset_format.h"
#include "imagination/imaginer.h"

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

// Pooled IoU of the post-processed imagination on the validation split, for each threshold,
// with the Gaussian mask of the given sigma (kernel 6 sigma + 1).
std::vector<double> CalibrationIoU(const std::string& model, const DatasetReader& data, int size,
                                   bool extended, size_t begin, size_t end,
                                   const std::vector<double>& thresholds, double sigma,
                                   int threads) {
  ImaginerOptions io;
  io.threads = threads;
  io.mask_sigma = sigma;
  io.mask_kernel = 2 * static_cast<int>(std::lround(3 * sigma)) + 1;
  const Imaginer imaginer(model, io);
  std::vector<double> inter(thresholds.size(), 0), uni(thresholds.size(), 0);
  for (size_t i = begin; i < end; ++i) {
    const DatasetSample s = data.Get(i);
    Grid8 labels(size, size, 0.05, Point2(0, 0));
    labels.data() = size == kIn ? s.labels : s.Input100();
    const Imagination im = imaginer.Run(labels);
    const auto& gt = s.Truth(size, extended);
    for (size_t k = 0; k < thresholds.size(); ++k)
      for (size_t c = 0; c < gt.size(); ++c) {
        const bool p = im.result.data()[c] > thresholds[k];
        inter[k] += p && gt[c];
        uni[k] += p || gt[c];
      }
  }
  std::vector<double> iou(thresholds.size());
  for (size_t k = 0; k < iou.size(); ++k) iou[k] = uni[k] > 0 ? inter[k] / uni[k] : 1.0;
  return iou;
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
  app.add_option("--size", o.size, "window size: 60 or 100")->required();
  app.add_option("--truth", truth, "ground truth: normal or ext")->required();
  app.add_option("--out", out, "model file models/NAME.pt")->required();
  app.add_option("--epochs", o.epochs, "epochs");
  app.add_option("--batch", o.batch, "batch size");
  app.add_option("--lr", o.lr, "initial learning rate (cosine schedule)");
  app.add_option("--lr-min", o.lr_min, "final learning rate");
  app.add_option("--val-fraction", o.val_fraction, "share of samples held out for validation");
  app.add_option("--max-samples", o.max_samples, "use at most this many samples (0: all)");
  app.add_option("--seed", o.seed, "seed");
  app.add_option("--threads", o.threads, "intra-op threads");
  app.add_option("--init", o.init, "start from these weights (fine-tuning)");
  app.add_flag("--resume", o.resume, "continue from the checkpoint NAME.ckpt");
  app.add_option("--calibrate", calibrate, "pick the threshold on the validation split");
  app.add_flag("--calibrate-only", calibrate_only,
               "no training: recalibrate the threshold of the existing --out model");

  return RunTool(app, argc, argv, [&] {
    if (truth != "normal" && truth != "ext")
      throw ValidationError("command line", "--truth", truth, "must be normal or ext");
    o.extended = truth == "ext";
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

    const std::vector<double> th = {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.25,
                                    0.3,   0.35, 0.4,  0.45, 0.5,  0.6,  0.7, 0.8,  0.9};
    const Split split = TrainValSplit(data.size(), o);
    // Picks the mask sigma and threshold with the best pooled validation IoU after
    // post-processing (sigma 5 px with a 31 px kernel is the paper's).
    auto calibrate_into = [&](const std::string& model, ModelInfo& info) {
      double best_iou = -1;
      for (const double sigma : {5.0, 10.0, 20.0, 40.0}) {
        const auto iou = CalibrationIoU(model, data, o.size, o.extended, split.train,
                                        split.train + split.val, th, sigma, o.threads);
        for (size_t k = 0; k < th.size(); ++k) {
          std::fprintf(stderr, "sigma %.0f px, threshold %.3f: validation IoU %.4f\n", sigma, th[k],
                       iou[k]);
          if (iou[k] > best_iou) {
            best_iou = iou[k];
            info.threshold = th[k];
            info.mask_sigma = sigma;
            info.mask_kernel = sigma == 5.0 ? 31 : 2 * static_cast<int>(std::lround(3 * sigma)) + 1;
          }
        }
      }
      info.val_iou_post = best_iou;
    };
    if (calibrate_only) {
      ModelInfo info = ModelInfo::Load(ModelInfo::PathFor(out));
      calibrate_into(out, info);
      WriteFileAtomic(ModelInfo::PathFor(out), info.ToYaml());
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
    info.size = o.size;
    info.extended = o.extended;
    info.dataset = o.data;
    info.maps = data.header().maps;
    info.samples = data.size();
    info.seed = data.header().seed;
    info.epochs = o.epochs;
    info.init = o.init;
    info.val_loss = r.log.back().val_loss;
    info.val_iou = r.log.back().val_iou;
    info.train_seconds = seconds;
    info.revision = GitRevision();
    // Write under temporary names first: the model and metadata appear together.
    const std::string tmp_model = (outp.parent_path() / ("." + name + ".new.pt")).string();
    r.network.Save(tmp_model, true, o.size);
    WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
    if (calibrate) calibrate_into(tmp_model, info);
    WriteFileAtomic(log_path, LogCsv(r.log));
    WriteFileAtomic(ModelInfo::PathFor(out), info.ToYaml());
    std::filesystem::rename(tmp_model, out);
    std::filesystem::remove(ModelInfo::PathFor(tmp_model));
    std::fprintf(stderr, "imaginav-train: wrote %s (threshold %.2f, validation IoU %.4f)\n",
                 out.c_str(), info.threshold, info.val_iou_post);
  });
}
