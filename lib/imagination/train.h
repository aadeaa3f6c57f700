// Training of the imagination U-Net on a dataset file (dataset_format.h): weighted BCE with
// W_alpha, Adam with a cosine learning-rate schedule, the 8 rotations/flips of the square grid as
// augmentation (valid because the windows are map-aligned), a fixed validation split, a
// checkpoint after every epoch and resumption from it. Seeded: the same inputs give the same
// weights on the same machine and thread count.
#pragma once

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "core/options.h"
#include "imagination/dataset_format.h"
#include "imagination/network.h"
#include "sensing/observation.h"

namespace imaginav::imagination {

struct TrainOptions {
  std::string data;  // dataset file
  int size = 60;     // output window (the truth's): 60 or 100
  // What the network sees; the network runs on the larger of this and `size` (Window()).
  sensing::ObservationSpec observation;
  int Window() const { return std::max(size, observation.size); }
  bool extended = false;      // train on the extended ground truth
  int epochs = 8;             // [1, 10000]
  int batch = 16;             // [1, 1024]
  double lr = 1e-3;           // initial Adam learning rate, (0, 1]
  double lr_min = 2e-5;       // end of the cosine schedule, [0, lr]
  double val_fraction = 0.1;  // without val_maps: last share of samples held out, (0, 0.5]
  int max_samples = 0;        // train on at most this many samples (0: all)
  int max_val_samples = 0;    // validate on at most this many samples (0: all)
  // Validation by map: the samples of these maps (dataset map names) validate, and no sample of
  // theirs or of exclude_maps trains. Empty: the last val_fraction of the samples validates.
  std::vector<std::string> val_maps;
  std::vector<std::string> exclude_maps;
  unsigned long long seed = 1;
  int threads = 1;         // intra-op threads [1, 64]
  std::string init;        // optional weights to start from (fine-tuning)
  std::string checkpoint;  // checkpoint file (written every epoch)
  bool resume = false;     // continue from `checkpoint`
  // Training arithmetic: kBf16 is mixed precision (bf16 convolutions, fp32 master weights,
  // fp32 loss); the caller resolves "auto" with CpuHasFastBf16().
  Precision precision = Precision::kFp32;

  // The training's own options (core/options.h): size, observation, observation_size, memory_s,
  // epochs, batch, lr, lr_min, val_fraction, max_samples, max_val_samples, threads, precision.
  // The files, the map lists, the seed and the truth are the tool's.
  void Declare(OptionTable& t);
  void Validate() const;
};

struct EpochLog {
  int epoch = 0;
  double lr = 0, train_loss = 0, val_loss = 0, val_iou = 0, seconds = 0;
};

// The samples Train trains and validates on, in dataset order, and the maps of each part. Throws
// ValidationError when a named map is not in the dataset, when a map is both validated on and
// excluded, or when a part is empty.
struct Split {
  std::vector<size_t> train, val;
  std::vector<std::string> train_maps, val_maps;
};
Split TrainValSplit(const DatasetReader& data, const TrainOptions& options);

struct TrainResult {
  Network network;
  std::vector<EpochLog> log;
  Split split;
};

// `on_step(done, total)` reports progress; `on_epoch` is called after each epoch (after the
// checkpoint is written).
TrainResult Train(const TrainOptions& options,
                  const std::function<void(long long, long long)>& on_step = {},
                  const std::function<void(const EpochLog&)>& on_epoch = {});

}  // namespace imaginav::imagination
