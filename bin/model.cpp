// imaginav-model: moves models between this project and PyTorch. `export --to pytorch` writes a
// model's weights as a state dict Python's torch.load reads, with its metadata; `import --from
// pytorch` makes a model agent from such a state dict and its metadata (docs/pytorch.md).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "bin/common.h"
#include "core/io.h"
#include "core/npz.h"
#include "core/version.h"
#include "imagination/agent.h"
#include "imagination/dataset_format.h"
#include "imagination/imaginer.h"
#include "imagination/model_info.h"
#include "imagination/network.h"

extern char** environ;

using namespace imaginav;
using namespace imaginav::imagination;
namespace fs = std::filesystem;

namespace {

void Export(const std::string& model, const std::string& out_dir, const CLI::App& app) {
  const ModelFiles files = ModelFiles::Read(model);
  const ModelInfo info = ModelInfo::Parse(files.metadata, files.metadata_path());
  const Network net = Network::FromBytes(files.weights, files.weights_path);
  CheckOutputDir(out_dir);
  WriterLock lock(out_dir, "imaginav-model");
  OutputSet out(out_dir);
  out.Add("state_dict.pt", net.StateDict());
  out.Add("meta.yaml", files.metadata);
  out.Add("run.yaml", RunMetadataYaml(app));
  out.set_field("OUT_DIR");
  out.Commit();
  lock.Replace(out);
  std::fprintf(stderr, "imaginav-model: exported %s (%s, %zu parameters) to %s\n",
               info.name.c_str(), info.observation.Describe().c_str(), net.ParameterCount(),
               out_dir.c_str());
}

// Runs imaginav-train (beside this program) to calibrate `model` on its validation maps.
void Calibrate(const std::string& model, const std::string& data, const ModelInfo& info) {
  const fs::path train = fs::read_symlink("/proc/self/exe").parent_path() / "imaginav-train";
  std::vector<std::string> args = {train.string(), "--calibrate-only",
                                   "--data",       data,
                                   "--out",        model,
                                   "--size",       std::to_string(info.OutputSize()),
                                   "--truth",      info.extended ? "ext" : "normal"};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw IoError(train.string(), "", "", "cannot start it to calibrate");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw ValidationError("command line", "--calibrate", data,
                          "the calibration failed (imaginav-train said why above); the model "
                          "was imported uncalibrated");
}

void Import(const std::string& state_dict, const std::string& meta, const std::string& out,
            const std::string& calibrate) {
  const fs::path outp(out);
  CheckModelFileName(out, "command line", "--out");
  ModelInfo info = ModelInfo::Parse(ReadInput(meta), meta);
  if (info.channels.size() != 5)
    throw ValidationError(meta, "channels", std::to_string(info.channels.size()),
                          "the network reads the 5 cell labels");
  const Network net = Network::FromStateDict(ReadInput(state_dict), state_dict,
                                             static_cast<int>(info.channels.size()), info.base);
  info.name = outp.stem().string();
  info.provenance["imported_from"] = fs::absolute(state_dict).lexically_normal().string();
  info.provenance["imported_by"] = std::string("imaginav-model import, revision ") + GitRevision();
  const std::string dir = outp.parent_path().empty() ? "." : outp.parent_path().string();
  CheckOutputDir(dir);
  // The folder lock: a second import (or another set writer) into the folder is refused while
  // this one writes. No writer list is kept: a models folder holds many imports.
  const WriterLock lock(dir, "imaginav-model");
  // Both targets pass the writer rule before either is written (a folder named X.pt, a device,
  // the tool's own inputs), so a refusal leaves neither.
  CheckWriteTarget(out, "--out");
  CheckWriteTarget(ModelInfo::PathFor(out), "--out");
  // Both files under temporary names, then renamed: a failure leaves neither.
  const std::string tmp = TempName(out);
  net.Save(tmp, true, {info.size, true, info.observation, info.OutputSize()});
  try {
    WriteFileAtomic(ModelInfo::PathFor(out), info.ToYaml());
    fs::rename(tmp, out);
  } catch (...) {
    fs::remove(tmp);
    throw;
  }
  std::fprintf(stderr, "imaginav-model: imported %s as %s (%s, imagining %d x %d)\n",
               state_dict.c_str(), out.c_str(), info.observation.Describe().c_str(),
               info.OutputSize(), info.OutputSize());
  if (!calibrate.empty()) Calibrate(out, calibrate, info);
}

// The C++ Imaginer on the first `n` samples of a dataset: raw probabilities in the network's
// window and the post-processed windows, as the Python check reads them.
void Predict(const std::string& model, const std::string& dataset, int n,
             const std::string& postprocess, const std::string& out, const CLI::App& app) {
  ImaginerOptions io;
  io.postprocess = ParsePostProcessing(postprocess, "--postprocess");
  const Imaginer imaginer(model, io);
  const ModelInfo& info = imaginer.info();
  const DatasetReader data(std::filesystem::is_directory(dataset)
                               ? (std::filesystem::path(dataset) / "dataset.bin").string()
                               : dataset);
  RequireIntRange("command line", "--samples", n, 1, 1000000);
  const size_t count = std::min(static_cast<size_t>(n), data.size());
  std::string raw, occupied;
  for (size_t i = 0; i < count; ++i) {
    Grid8 labels(info.size, info.size, 0.05, Point2(0, 0));
    labels.data() =
        data.Get(i).Observation(info.observation, info.size, data.header().memory_s, data.path());
    const Imagination im = imaginer.Run(labels);
    raw.append(reinterpret_cast<const char*>(im.raw.data().data()), im.raw.size() * 4);
    occupied.append(reinterpret_cast<const char*>(im.occupied.data().data()), im.occupied.size());
  }
  // The raw probabilities of the whole network window (Run cuts them to the output).
  NpzWriter npz;
  const auto s = static_cast<size_t>(info.OutputSize());
  npz.Add("raw", "<f4", {count, s, s}, raw);
  npz.Add("occupied", "|u1", {count, s, s}, occupied);
  const std::filesystem::path p(out);
  OutputSet set(p.parent_path().empty() ? "." : p.parent_path().string());
  set.Add(p.filename().string(), npz.bytes());
  set.Commit();  // the writer rule: never a device, a FIFO, a link, the model or the dataset
  std::fprintf(stderr, "imaginav-model: %s on %zu samples of %s -> %s\n", info.name.c_str(), count,
               dataset.c_str(), out.c_str());
  (void)app;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Moves imagination models between imaginav and PyTorch (docs/pytorch.md).\n"
      "  export --to pytorch MODEL.pt OUT_DIR   OUT_DIR/state_dict.pt (torch.load reads it) and\n"
      "                                         OUT_DIR/meta.yaml (the model's metadata)\n"
      "  import --from pytorch STATE_DICT.pt --meta META.yaml --out models/NAME.pt\n"
      "                                         a model agent from a Python state dict\n"
      "  predict MODEL.pt DATASET --out PRED.npz the C++ Imaginer on a dataset's first samples\n"
      "                                         (raw probabilities and windows, for comparisons)",
      "imaginav-model");
  app.footer(
      "Example: imaginav-model export --to pytorch models/unet60ext.pt /tmp/unet60ext\n"
      "         imaginav-model import --from pytorch /tmp/unet60ext/state_dict.pt --meta "
      "/tmp/unet60ext/meta.yaml --out /tmp/models/mine.pt");
  app.require_subcommand(1);
  std::string to = "pytorch", from = "pytorch", model, out_dir, state_dict, meta, out, calibrate;
  CLI::App* exp = app.add_subcommand("export", "write a model as a PyTorch state dict");
  exp->add_option("--to", to, "the format: pytorch");
  exp->add_option("MODEL", model, "the model file models/NAME.pt (NAME.yaml beside it)")
      ->required();
  exp->add_option("OUT_DIR", out_dir, "the folder to write")->required();
  CLI::App* imp = app.add_subcommand("import", "make a model agent from a PyTorch state dict");
  imp->add_option("--from", from, "the format: pytorch");
  imp->add_option("STATE_DICT", state_dict, "a state dict written by torch.save")->required();
  imp->add_option("--meta", meta,
                  "the model's metadata (as models/NAME.yaml; python/train.py writes one)")
      ->required();
  imp->add_option("--out", out, "the model file to write, models/NAME.pt")->required();
  imp->add_option("--calibrate", calibrate,
                  "then calibrate the mask and threshold on this dataset's samples of the "
                  "metadata's validation maps (imaginav-train --calibrate-only)");
  CLI::App* pred =
      app.add_subcommand("predict", "run the model (C++) on a dataset's first samples");
  std::string dataset, postprocess = "calibrated";
  int samples = 20;
  pred->add_option("MODEL", model, "the model file models/NAME.pt")->required();
  pred->add_option("DATASET", dataset, "a dataset.bin (or its folder)")->required();
  pred->add_option("--out", out, "the .npz to write: raw (probabilities) and occupied")->required();
  pred->add_option("--samples", samples, "how many samples, from the first");
  pred->add_option("--postprocess", postprocess, "calibrated, paper or none");
  return RunTool(app, argc, argv, [&] {
    if (pred->parsed()) {
      Predict(model, dataset, samples, postprocess, out, app);
    } else if (exp->parsed()) {
      if (to != "pytorch") throw ValidationError("command line", "--to", to, "expected pytorch");
      Export(model, out_dir, app);
    } else {
      if (from != "pytorch")
        throw ValidationError("command line", "--from", from, "expected pytorch");
      Import(state_dict, meta, out, calibrate);
    }
  });
}
