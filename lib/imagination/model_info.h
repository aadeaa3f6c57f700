// Model metadata (models/NAME.yaml), written by imaginav-train next to NAME.pt and checked by
// the Imaginer against the input it is given.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sensing/observation.h"

namespace imaginav::imagination {

struct ModelInfo {
  std::string name;
  int size = 60;          // the network's window [cells]: 60 or 100, the larger of the two below
  bool extended = false;  // trained on the extended ground truth
  // How far the truth it was trained on reaches beyond the footprints [m]: the extended truth's
  // dilation (sensing::kExtendPixels cells), else 0.
  double TruthMargin() const;
  // What it sees (`observation: {kind, size, memory_s}`; absent: the current scan, 60 x 60) and
  // the window it imagines (`output: {size}`; absent: `size`). An observation smaller than the
  // network's window is embedded in unknown cells; an output smaller than it is the window's
  // centre.
  sensing::ObservationSpec observation;
  int output = 0;  // 0: `size`
  int OutputSize() const { return output > 0 ? output : size; }
  std::vector<std::string> channels = {"unknown", "free", "wall", "chair", "table"};
  int base = 32;
  double threshold = 0.2;   // occupied where mask x probability > threshold
  double mask_sigma = 5.0;  // Gaussian mask sigma [px] (the paper: 5); 0 with kernel 0: no mask
  int mask_kernel = 31;     // Gaussian mask kernel size [px], odd (the paper: 31)
  std::string dataset;      // dataset file it was trained on
  std::vector<std::string> maps;  // maps of that dataset
  long long samples = 0;          // samples in the dataset
  unsigned long long seed = 0;    // dataset seed
  std::string dataset_hash;       // the dataset file's record checksum (FNV-1a 64, hex)
  int epochs = 0;
  std::string init;  // weights it was fine-tuned from ("" = from scratch)
  // How it was trained: the maps and samples actually used, the schedule and the arithmetic.
  struct Training {
    std::vector<std::string> maps;           // maps whose samples trained
    std::vector<std::string> excluded_maps;  // dataset maps neither trained nor validated on
    long long samples = 0;                   // training samples used per epoch
    int batch = 0;
    double lr = 0, lr_min = 0;
    std::string schedule;  // "cosine" (per step, lr -> lr_min)
    unsigned long long seed = 0;
    std::string precision;  // fp32 | bf16 (mixed)
    int threads = 0;
    std::string augmentation;  // "8 symmetries of the square"
  } training;
  std::vector<std::string> val_maps;  // maps of the validation (and calibration) samples
  long long val_samples = 0;
  double val_loss = 0, val_iou = 0, val_iou_post = 0;  // last epoch; iou_post at `threshold`
  // The calibration that picked threshold / mask_sigma / mask_kernel (imaginav-train, also
  // --calibrate-only): on the validation maps above, pooled IoU, the grid it searched, and the
  // IoU the paper's post-processing gets there.
  struct Calibration {
    std::string revision;
    std::vector<double> sigmas, thresholds;
    double paper_iou = 0;  // sigma 5 px, 31 x 31 kernel, threshold 0.2
    double none_iou = 0;   // raw probability > 0.5, no mask
  } calibration;
  double train_seconds = 0;
  std::string revision;
  // Where and by what a model made elsewhere was trained (`provenance:` in NAME.yaml, text
  // values; e.g. trainer: python/train.py, host, device, dataset), kept as given; empty for the
  // models imaginav-train makes.
  std::map<std::string, std::string> provenance;

  std::string ToYaml() const;
  // Throws InputError naming the file and field.
  static ModelInfo Load(const std::string& path);
  // The same from the metadata's text, already read (`path` names it in errors).
  static ModelInfo Parse(const std::string& text, const std::string& path);
  // models/NAME.pt -> models/NAME.yaml
  static std::string PathFor(const std::string& model_path);
};

// A model's two files, read once: what a run hashes is exactly what it loads, and workers share
// these bytes read-only, so a model file replaced during a run changes nothing in it.
struct ModelFiles {
  std::string weights_path;  // NAME.pt
  std::string weights;       // its bytes
  std::string metadata;      // the text of NAME.yaml
  // Reads both; throws InputError naming the missing or unreadable file, and ParseError naming
  // the entry when an entry of the weights archive fails its CRC-32 (corrupted weights).
  static ModelFiles Read(const std::string& weights_path);
  std::string metadata_path() const { return ModelInfo::PathFor(weights_path); }
  std::string Hash() const;  // of both files' bytes
};

}  // namespace imaginav::imagination
