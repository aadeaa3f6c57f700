// imaginav-train: trains one imagination U-Net on a dataset file and writes NAME.pt (fp16),
// NAME.yaml (metadata) and NAME.train.csv (loss and validation IoU per epoch). A checkpoint
// (NAME.ckpt) is written after every epoch; --resume continues from it.
#include "imagination/train.h"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "bin/common.h"
#include "core/io.h"
#include "imagination/agent.h"
#include "imagination/calibration.h"
#include "imagination/dataset_format.h"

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
  bool keep_checkpoint = false;
  app.add_flag("--keep-checkpoint", keep_checkpoint,
               "keep NAME.ckpt once the model is written (by default it goes: the model is the "
               "result, and a finished run needs no resume)");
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
    imagination::CheckModelFileName(out, "command line", "--out");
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
      CalibrateModel(model, data, o, split.val, info, true);
      info.val_maps = split.val_maps;
      info.val_samples = static_cast<long long>(split.val.size());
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
      const std::string tmp_model = TempName(out, true);
      if (restamp) {
        restamp->Save(tmp_model, true, recorded);
        WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
      }
      calibrate_into(restamp ? tmp_model : out, info);
      // The one tool that updates its input by design: --calibrate-only's model.
      ForgetInput(out);
      ForgetInput(ModelInfo::PathFor(out));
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
    const std::string tmp_model = TempName(out, true);
    r.network.Save(tmp_model, true, {o.Window(), true, o.observation, o.size});
    WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
    if (calibrate) calibrate_into(tmp_model, info);
    WriteFileAtomic(log_path, LogCsv(r.log));
    WriteFileAtomic(ModelInfo::PathFor(out), info.ToYaml());
    std::filesystem::rename(tmp_model, out);
    std::filesystem::remove(ModelInfo::PathFor(tmp_model));
    if (!keep_checkpoint) std::filesystem::remove(o.checkpoint);
    const std::string mask =
        info.mask_kernel > 0 ? "mask sigma " + FormatValue(info.mask_sigma) + " px" : "no mask";
    std::fprintf(stderr, "imaginav-train: wrote %s (%s, threshold %.3f, validation IoU %.4f)\n",
                 out.c_str(), mask.c_str(), info.threshold, info.val_iou_post);
  });
}
