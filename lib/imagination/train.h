// Training of the imagination U-Net on a dataset file (dataset_format.h): weighted BCE with
// W_alpha, Adam with a cosine learning-rate schedule, the 8 rotations/flips of the square grid as
// augmentation (valid because the windows are map-aligned), a fixed validation split, a
// checkpoint after every epoch and resumption from it. Seeded: the same inputs give the same
// weights on the same machine and thread count.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "imagination/network.h"

namespace imaginav::imagination {

struct TrainOptions {
  std::string data;           // dataset file
  int size = 60;              // window: 60 or 100
  bool extended = false;      // train on the extended ground truth
  int epochs = 8;             // [1, 10000]
  int batch = 16;             // [1, 1024]
  double lr = 1e-3;           // initial Adam learning rate, (0, 1]
  double lr_min = 2e-5;       // end of the cosine schedule, [0, lr]
  double val_fraction = 0.1;  // last share of samples held out, (0, 0.5]
  int max_samples = 0;        // use at most this many samples (0: all)
  unsigned long long seed = 1;
  int threads = 1;         // intra-op threads [1, 64]
  std::string init;        // optional weights to start from (fine-tuning)
  std::string checkpoint;  // checkpoint file (written every epoch)
  bool resume = false;     // continue from `checkpoint`

  void Validate() const;
};

struct EpochLog {
  int epoch = 0;
  double lr = 0, train_loss = 0, val_loss = 0, val_iou = 0, seconds = 0;
};

struct TrainResult {
  Network network;
  std::vector<EpochLog> log;
  int train_samples = 0, val_samples = 0;
};

// The training and validation sample counts Train uses for a dataset of `available` samples:
// the first `train` samples train, the next `val` validate.
struct Split {
  size_t train = 0, val = 0;
};
Split TrainValSplit(size_t available, const TrainOptions& options);

// `on_step(done, total)` reports progress; `on_epoch` is called after each epoch (after the
// checkpoint is written).
TrainResult Train(const TrainOptions& options,
                  const std::function<void(long long, long long)>& on_step = {},
                  const std::function<void(const EpochLog&)>& on_epoch = {});

}  // namespace imaginav::imagination
