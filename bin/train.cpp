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
namespace fs = std::filesystem;

namespace {

struct Args {
  TrainOptions o;
  std::string truth = "normal", out;
  bool calibrate = true, calibrate_only = false, keep_checkpoint = false;
};

void AddFlags(CLI::App& app, Args& a) {
  a.o.precision = Precision::kAuto;  // the tool's default: bf16 where the CPU has bf16 units
  app.add_option("--data", a.o.data, "dataset file (dataset.bin) or the folder holding it")
      ->required();
  app.add_option("--truth", a.truth, "ground truth: normal or ext")->required();
  app.add_option("--out", a.out, "model file models/NAME.pt")->required();
  app.add_option("--val-maps", a.o.val_maps,
                 "validate and calibrate on the samples of these dataset maps (names, or a "
                 "comma-separated list), and train on none of them; without it the last "
                 "--val-fraction of the samples validates")
      ->delimiter(',');
  app.add_option("--exclude-maps", a.o.exclude_maps,
                 "dataset maps to neither train nor validate on (another model's validation "
                 "maps)")
      ->delimiter(',');
  app.add_option("--seed", a.o.seed, "seed");
  app.add_option("--init", a.o.init, "start from these weights (fine-tuning)");
  app.add_flag("--resume", a.o.resume, "continue from the checkpoint NAME.ckpt");
  app.add_flag("--keep-checkpoint", a.keep_checkpoint,
               "keep NAME.ckpt once the model is written (by default it goes: the model is the "
               "result, and a finished run needs no resume)");
  app.add_option("--calibrate", a.calibrate, "pick the threshold on the validation split");
  app.add_flag("--calibrate-only", a.calibrate_only,
               "no training: recalibrate the mask and threshold of the existing --out model on "
               "its validation maps (or --val-maps), recording the calibration in its metadata");
  // The training's options from their declarations (docs/options.md).
  tools::AddFieldFlags(app, tools::FieldsOf(a.o, ""), "Training options");
  app.get_option("--size")->required();
  tools::AddOptionsTableFlag(
      app, [&a] { return tools::FieldsOf(a.o, ""); }, "the training's options");
}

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

// Checks the flags and fills in what follows from them: the truth, the dataset file, the
// checkpoint beside --out.
void Prepare(Args& a) {
  RequireOneOf("command line", "--truth", a.truth, {"normal", "ext"});
  a.o.extended = a.truth == "ext";
  if (fs::is_directory(a.o.data)) a.o.data = (fs::path(a.o.data) / "dataset.bin").string();
  imagination::CheckModelFileName(a.out, "command line", "--out");
  const fs::path outp(a.out);
  const std::string out_dir = outp.parent_path().empty() ? "." : outp.parent_path().string();
  CheckOutputDir(out_dir);
  fs::create_directories(out_dir);
  a.o.checkpoint = fs::path(outp).replace_extension(".ckpt").string();
  a.o.Validate();
}

// --calibrate-only: the existing model's metadata, whose validation maps (without --val-maps),
// observation and size the calibration takes.
ModelInfo ExistingModel(Args& a) {
  ModelInfo existing = ModelInfo::Load(ModelInfo::PathFor(a.out));
  if (a.o.val_maps.empty()) a.o.val_maps = existing.val_maps;
  a.o.observation = existing.observation;  // the model's, whatever the flags say
  a.o.size = existing.OutputSize();
  if (a.o.extended != existing.extended)
    throw ValidationError("command line", "--truth", a.truth,
                          ModelInfo::PathFor(a.out) + " was trained on the " +
                              (existing.extended ? "ext" : "normal") + " truth");
  if (a.o.val_maps.empty())
    throw ValidationError(ModelInfo::PathFor(a.out), "validation.maps", "",
                          "records no validation maps: give --val-maps");
  return existing;
}

// Picks the mask sigma and threshold with the best pooled validation IoU after post-processing,
// on the validation maps, and records the search in the metadata.
void CalibrateInto(const std::string& model, const DatasetReader& data, const TrainOptions& o,
                   const Split& split, ModelInfo& info) {
  CalibrateModel(model, data, o, split.val, info, true);
  info.val_maps = split.val_maps;
  info.val_samples = static_cast<long long>(split.val.size());
}

// A model file from before observations were recorded reads as a model of the current 60 x 60
// scan; one whose metadata declares another observation is written again under a temporary
// name with the observation recorded, beside the same weights, so that it loads. Returns that
// name, or "" when the model needs no restamp.
std::string Restamped(const std::string& out, const ModelInfo& info) {
  const TrainedFor recorded = {info.size, true, info.observation, info.OutputSize()};
  Network net = Network::Load(out);
  const TrainedFor& t = net.trained();
  const TrainedFor legacy = TrainedFor::Legacy(t.size);
  if (t.has_observation || (t.size != 0 && recorded.observation == legacy.observation &&
                            recorded.output == legacy.output))
    return "";
  std::string tmp_model = TempName(out, true);
  net.Save(tmp_model, true, recorded);
  WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
  return tmp_model;
}

void Recalibrate(const Args& a, const DatasetReader& data, const Split& split, ModelInfo info) {
  const std::string restamp = Restamped(a.out, info);
  CalibrateInto(restamp.empty() ? a.out : restamp, data, a.o, split, info);
  // The one tool that updates its input by design: --calibrate-only's model.
  ForgetInput(a.out);
  ForgetInput(ModelInfo::PathFor(a.out));
  WriteFileAtomic(ModelInfo::PathFor(a.out), info.ToYaml());
  if (!restamp.empty()) {
    fs::rename(restamp, a.out);
    fs::remove(ModelInfo::PathFor(restamp));
    std::fprintf(stderr, "imaginav-train: recorded the %s observation in %s\n",
                 info.observation.Describe().c_str(), a.out.c_str());
  }
  std::fprintf(stderr,
               "imaginav-train: recalibrated %s (sigma %.0f px, threshold %.3f, IoU %.4f)\n",
               a.out.c_str(), info.mask_sigma, info.threshold, info.val_iou_post);
}

// The metadata of a trained model: what it was trained on and how, and its validation.
ModelInfo TrainedInfo(const TrainOptions& o, const DatasetReader& data, const Split& split,
                      const TrainResult& r, const std::string& name) {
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
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(data.header().checksum));
  info.dataset_hash = hash;
  info.epochs = o.epochs;
  info.init = o.init;
  auto in = [](const std::vector<std::string>& v, const std::string& m) {
    return std::find(v.begin(), v.end(), m) != v.end();
  };
  info.training.maps = split.train_maps;
  for (const auto& m : data.header().maps)
    if (!in(split.train_maps, m) && !in(split.val_maps, m))
      info.training.excluded_maps.push_back(m);
  info.training.samples = static_cast<long long>(split.train.size());
  info.training.batch = o.batch;
  info.training.lr = o.lr;
  info.training.lr_min = o.lr_min;
  info.training.schedule = "cosine";
  info.training.seed = o.seed;
  info.training.precision = PrecisionName(Resolved(o.precision));
  info.training.threads = o.threads;
  info.training.augmentation = "8 symmetries of the square";
  info.val_maps = split.val_maps;
  info.val_samples = static_cast<long long>(split.val.size());
  info.val_loss = r.log.back().val_loss;
  info.val_iou = r.log.back().val_iou;
  for (const auto& l : r.log) info.train_seconds += l.seconds;
  info.revision = GitRevision();
  return info;
}

void TrainAndWrite(const Args& a, const DatasetReader& data, const Split& split) {
  const fs::path outp(a.out);
  const std::string name = outp.stem().string();
  std::optional<Progress> progress;  // created at the first step, when the total is known
  TrainResult r = Train(
      a.o,
      [&](long long done, long long total) {
        if (!progress) progress.emplace("imaginav-train " + name, total);
        progress->Update(done);
      },
      [&](const EpochLog& l) {
        std::fprintf(stderr,
                     "\nepoch %d: lr %.2e train_loss %.4f val_loss %.4f val_iou %.4f (%.0f s)\n",
                     l.epoch, l.lr, l.train_loss, l.val_loss, l.val_iou, l.seconds);
      });
  ModelInfo info = TrainedInfo(a.o, data, split, r, name);
  // Write under temporary names first: the model and metadata appear together.
  const std::string tmp_model = TempName(a.out, true);
  r.network.Save(tmp_model, true, {a.o.Window(), true, a.o.observation, a.o.size});
  WriteFileAtomic(ModelInfo::PathFor(tmp_model), info.ToYaml());
  if (a.calibrate) CalibrateInto(tmp_model, data, a.o, split, info);
  WriteFileAtomic((outp.parent_path() / (name + ".train.csv")).string(), LogCsv(r.log));
  WriteFileAtomic(ModelInfo::PathFor(a.out), info.ToYaml());
  fs::rename(tmp_model, a.out);
  fs::remove(ModelInfo::PathFor(tmp_model));
  if (!a.keep_checkpoint) fs::remove(a.o.checkpoint);
  const std::string mask =
      info.mask_kernel > 0 ? "mask sigma " + FormatValue(info.mask_sigma) + " px" : "no mask";
  std::fprintf(stderr, "imaginav-train: wrote %s (%s, threshold %.3f, validation IoU %.4f)\n",
               a.out.c_str(), mask.c_str(), info.threshold, info.val_iou_post);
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
  Args a;
  AddFlags(app, a);
  return RunTool(app, argc, argv, [&] {
    Prepare(a);
    const DatasetReader data(a.o.data);  // checks the file before any work
    std::optional<ModelInfo> existing;
    if (a.calibrate_only) existing = ExistingModel(a);
    const Split split = TrainValSplit(data, a.o);
    if (a.o.val_maps.empty())
      std::fprintf(stderr,
                   "imaginav-train: warning: validating on the last %.0f %% of the samples, from "
                   "the training maps themselves; --val-maps validates on maps of their own\n",
                   100.0 * a.o.val_fraction);
    if (existing)
      Recalibrate(a, data, split, *existing);
    else
      TrainAndWrite(a, data, split);
  });
}
