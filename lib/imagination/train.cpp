// The training loop of the imagination U-Net (train.h).
#include "imagination/train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <random>

#include "core/error.h"
#include "core/io.h"
#include "core/options.h"
#include "imagination/dataset_format.h"
#include "imagination/network_torch.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

void TrainOptions::Declare(OptionTable& t) {
  t.Integer("size", size, Range::Closed(60, 100), "the window it imagines (output): 60 or 100")
      .Enum("observation", observation.kind, sensing::ObservationKindNames(),
            "what it sees: scan (the current scan) or memory (the semantic memory of the last "
            "memory_s seconds; needs a dataset with history)")
      .Integer("observation_size", observation.size, Range::Closed(60, 100),
               "the observed window: 60 or 100 (60 in a 100 output is embedded in unknown "
               "cells; 100 with a 60 output imagines the centre)")
      .Number("memory_s", observation.memory_s, "s", Range::Closed(0.0, 60.0),
              "memory: seconds of scans (the dataset's)")
      .Integer("epochs", epochs, Range::Closed(1, 10000), "epochs")
      .Integer("batch", batch, Range::Closed(1, 1024), "batch size")
      .Number("lr", lr, "", Range::Closed(1e-9, 1.0), "initial learning rate (cosine schedule)")
      .Number("lr_min", lr_min, "", Range::Closed(0.0, 1.0), "final learning rate; <= lr")
      .Number("val_fraction", val_fraction, "", Range::Closed(1e-6, 0.5),
              "share of samples held out for validation (without validation maps)")
      .Integer("max_samples", max_samples, Range::Closed(0, 100000000),
               "train on at most this many samples (0: all)")
      .Integer("max_val_samples", max_val_samples, Range::Closed(0, 100000000),
               "validate and calibrate on at most this many samples (0: all)")
      .Integer("threads", threads, Range::Closed(1, 64), "intra-op threads")
      .Enum("precision", precision, PrecisionNames(),
            "training arithmetic: fp32, bf16 (mixed precision: bf16 convolutions, fp32 weights) "
            "or auto (bf16 where the CPU has bf16 units)");
}

void TrainOptions::Validate() const {
  const std::string o = "train options";
  ValidateDeclared(*this, o);
  if (size != 60 && size != 100)
    throw ValidationError(o, "size", std::to_string(size), "must be 60 or 100");
  observation.Validate(o, "observation");
  RequireRange(o, "lr_min", lr_min, 0.0, lr);
  if (resume && checkpoint.empty())
    throw ValidationError(o, "resume", "true", "needs a checkpoint file");
}

namespace {

struct Tensors {
  torch::Tensor labels;  // n x W x W, uint8 (W: the network's window)
  torch::Tensor truth;   // n x 1 x S x S, float (S: the output)
};

Tensors LoadTensors(const DatasetReader& data, const TrainOptions& o,
                    const std::vector<size_t>& which) {
  const int64_t n = static_cast<int64_t>(which.size());
  const int window = o.Window(), size = o.size;
  Tensors t{torch::empty({n, window, window}, torch::kUInt8), torch::empty({n, 1, size, size})};
  auto* lab = t.labels.data_ptr<uint8_t>();
  auto* gt = t.truth.data_ptr<float>();
  const size_t in_cells = static_cast<size_t>(window) * window;
  const size_t cells = static_cast<size_t>(size) * size;
  const size_t n_maps = data.header().maps.size();
  for (size_t j = 0; j < which.size(); ++j) {
    const DatasetSample s = data.Get(which[j]);
    const std::string sample = "sample " + std::to_string(which[j]);
    if (s.map < 0 || static_cast<size_t>(s.map) >= n_maps)
      throw ParseError(
          o.data, sample + " map", std::to_string(s.map),
          "is not an index into the dataset's " + std::to_string(n_maps) + " map names");
    const auto in = s.Observation(o.observation, window, data.header().memory_s, o.data);
    for (const std::uint8_t v : in)
      if (v >= sensing::kNumChannels)
        throw ParseError(o.data, sample + " labels", std::to_string(v),
                         "is not a cell label (0 unknown, 1 free, 2 wall, 3 chair, 4 table)");
    const auto& truth = s.Truth(size, o.extended);
    std::copy(in.begin(), in.end(), lab + j * in_cells);
    for (size_t c = 0; c < cells; ++c) gt[j * cells + c] = truth[c];
  }
  return t;
}

// The centred size x size part of n x [C x] W x W (the output of a wider observation).
torch::Tensor CentreCrop(const torch::Tensor& t, int64_t size) {
  const int64_t w = t.size(-1);
  if (w == size) return t;
  const int64_t off = (w - size) / 2;
  return t.slice(-2, off, off + size).slice(-1, off, off + size).contiguous();
}

// One-hot input (n x 5 x S x S) and observed object hits (labels chair = 3, table = 4).
torch::Tensor OneHot(const torch::Tensor& labels, int channels) {
  return torch::one_hot(labels.to(torch::kLong), channels)
      .permute({0, 3, 1, 2})
      .to(torch::kFloat)
      .contiguous();
}
torch::Tensor Hits(const torch::Tensor& labels) {
  return (labels >= 3).to(torch::kFloat).unsqueeze(1);
}

// The k-th of the 8 symmetries of the square (k in 0..7) on the last two dimensions.
torch::Tensor Symmetry(const torch::Tensor& t, int k) {
  auto r = torch::rot90(t, k % 4, {-2, -1});
  return k >= 4 ? torch::flip(r, {-1}) : r;
}

}  // namespace

Split TrainValSplit(const DatasetReader& data, const TrainOptions& o) {
  const auto& names = data.header().maps;
  auto known = [&](const std::vector<std::string>& list, const char* field) {
    for (const auto& m : list)
      if (std::find(names.begin(), names.end(), m) == names.end())
        throw ValidationError(o.data, field, m, "is not a map of this dataset");
  };
  known(o.val_maps, "val_maps");
  known(o.exclude_maps, "exclude_maps");
  auto in = [](const std::vector<std::string>& list, const std::string& m) {
    return std::find(list.begin(), list.end(), m) != list.end();
  };
  for (const auto& m : o.val_maps)
    if (in(o.exclude_maps, m))
      throw ValidationError(o.data, "exclude_maps", m, "is also a validation map");
  if (o.val_maps.empty() && !o.exclude_maps.empty())
    throw ValidationError(o.data, "exclude_maps", o.exclude_maps[0],
                          "needs val_maps: the split by fraction cannot leave maps out");
  Split split;
  if (o.val_maps.empty()) {
    size_t total = data.size();
    if (o.max_samples > 0) total = std::min(total, static_cast<size_t>(o.max_samples));
    const size_t n_val =
        std::max<size_t>(1, static_cast<size_t>(std::lround(total * o.val_fraction)));
    if (total < n_val + 1)
      throw ValidationError(o.data, "sample_count", std::to_string(total),
                            "too few samples for a training and a validation split");
    for (size_t i = 0; i < total; ++i) (i < total - n_val ? split.train : split.val).push_back(i);
    split.train_maps = names;
    split.val_maps = names;
  } else {
    for (size_t i = 0; i < data.size(); ++i) {
      const std::int32_t map = data.Get(i).map;
      if (map < 0 || static_cast<size_t>(map) >= names.size())
        throw ParseError(
            o.data, "sample " + std::to_string(i) + " map", std::to_string(map),
            "is not an index into the dataset's " + std::to_string(names.size()) + " map names");
      const std::string& m = names[static_cast<size_t>(map)];
      if (in(o.val_maps, m)) {
        if (o.max_val_samples == 0 || split.val.size() < static_cast<size_t>(o.max_val_samples))
          split.val.push_back(i);
      } else if (!in(o.exclude_maps, m)) {
        if (o.max_samples == 0 || split.train.size() < static_cast<size_t>(o.max_samples))
          split.train.push_back(i);
      }
    }
    for (const auto& m : names)
      if (!in(o.val_maps, m) && !in(o.exclude_maps, m)) split.train_maps.push_back(m);
    split.val_maps = o.val_maps;
    if (split.train.empty())
      throw ValidationError(o.data, "val_maps", std::to_string(o.val_maps.size()) + " maps",
                            "leave no sample to train on");
    if (split.val.empty())
      throw ValidationError(o.data, "val_maps", o.val_maps.front(), "hold no sample");
  }
  if (o.val_maps.empty() && o.max_val_samples > 0 &&
      split.val.size() > static_cast<size_t>(o.max_val_samples))
    split.val.resize(static_cast<size_t>(o.max_val_samples));
  return split;
}

namespace {

// Resumes from o.checkpoint when asked and present: the weights, the optimiser and the log so
// far. Returns the first epoch still to run.
// What a checkpoint must have been made with to be resumed: every option that shapes the
// training, and the dataset's checksum.
std::string CheckpointKey(const TrainOptions& o, std::uint64_t dataset_checksum) {
  auto list = [](const std::vector<std::string>& v) {
    std::string t;
    for (const auto& s : v) t += (t.empty() ? "" : ",") + s;
    return "[" + t + "]";
  };
  char buf[64];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(dataset_checksum));
  return "size " + std::to_string(o.size) + ", observation " + o.observation.Describe() +
         ", truth " + (o.extended ? "ext" : "normal") + ", epochs " + std::to_string(o.epochs) +
         ", batch " + std::to_string(o.batch) + ", lr " + FormatValue(o.lr) + ", lr_min " +
         FormatValue(o.lr_min) + ", val_fraction " + FormatValue(o.val_fraction) +
         ", max_samples " + std::to_string(o.max_samples) + ", max_val_samples " +
         std::to_string(o.max_val_samples) + ", val_maps " + list(o.val_maps) + ", exclude_maps " +
         list(o.exclude_maps) + ", seed " + std::to_string(o.seed) + ", init " +
         (o.init.empty() ? "-" : o.init) + ", precision " + PrecisionName(o.precision) +
         ", dataset " + buf;
}

int LoadCheckpoint(const TrainOptions& o, const std::string& key, UNet& model,
                   torch::optim::Adam& opt, std::vector<EpochLog>& log) {
  if (!o.resume || !std::filesystem::exists(o.checkpoint)) return 1;
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(o.checkpoint);
  } catch (const c10::Error&) {
    throw ParseError(o.checkpoint, "", "", "not a readable checkpoint (delete it to restart)");
  }
  torch::Tensor k;
  if (!ar.try_read("options", k))
    throw ValidationError(o.checkpoint, "options", "",
                          "records no training options, so it cannot be resumed safely (delete "
                          "it to restart)");
  const std::string made(reinterpret_cast<const char*>(k.data_ptr<uint8_t>()),
                         static_cast<size_t>(k.numel()));
  if (made != key)
    throw ValidationError(o.checkpoint, "options", made,
                          "made with other training options than these (" + key +
                              "): delete it to restart, or train with those");
  try {
    torch::Tensor ep, logs;
    ar.read("epoch", ep);
    ar.read("log", logs);
    torch::serialize::InputArchive ma, oa;
    ar.read("model", ma);
    ar.read("optimizer", oa);
    model->load(ma);
    opt.load(oa);
    auto l = logs.accessor<double, 2>();
    for (int64_t i = 0; i < logs.size(0); ++i)
      log.push_back({static_cast<int>(l[i][0]), l[i][1], l[i][2], l[i][3], l[i][4], l[i][5]});
    return static_cast<int>(ep.item<int64_t>()) + 1;
  } catch (const c10::Error&) {
    throw ParseError(o.checkpoint, "", "", "not a readable checkpoint (delete it to restart)");
  }
}

// Writes the checkpoint after `epoch` atomically.
void SaveCheckpoint(const TrainOptions& o, const std::string& key, UNet& model,
                    torch::optim::Adam& opt, const std::vector<EpochLog>& log, int epoch) {
  torch::serialize::OutputArchive ar, ma, oa;
  model->save(ma);
  opt.save(oa);
  ar.write("epoch", torch::tensor(static_cast<int64_t>(epoch)));
  auto k = torch::empty({static_cast<int64_t>(key.size())}, torch::kUInt8);
  std::memcpy(k.data_ptr<uint8_t>(), key.data(), key.size());
  ar.write("options", k);
  auto logs = torch::empty({static_cast<int64_t>(log.size()), 6}, torch::kDouble);
  for (size_t i = 0; i < log.size(); ++i) {
    const auto& l = log[i];
    const double row[6] = {
        static_cast<double>(l.epoch), l.lr, l.train_loss, l.val_loss, l.val_iou, l.seconds};
    for (int c = 0; c < 6; ++c) logs[i][c] = row[c];
  }
  ar.write("log", logs);
  ar.write("model", ma);
  ar.write("optimizer", oa);
  WriteFileAtomic(o.checkpoint, ArchiveBytes(ar, o.checkpoint));
}

// Validation: loss and IoU of (p > 0.5) against the ground truth, pooled over the split.
// bf16 mixed precision for one forward pass: while alive, oneDNN runs the convolutions in
// bfloat16 (AMX tiles where present) on bf16 copies of the fp32 master weights; the backward pass
// returns fp32 gradients to them. Off (kFp32): nothing changes.
class MixedPrecision {
 public:
  explicit MixedPrecision(Precision p) : on_(p == Precision::kBf16) {
    if (!on_) return;
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
    at::autocast::set_cpu_enabled(true);
  }
  ~MixedPrecision() {
    if (!on_) return;
    at::autocast::set_cpu_enabled(false);
    at::autocast::clear_cache();
  }
  MixedPrecision(const MixedPrecision&) = delete;
  MixedPrecision& operator=(const MixedPrecision&) = delete;

 private:
  bool on_;
};

// The network's logits in fp32 for one-hot inputs, in the given arithmetic.
torch::Tensor Logits(UNet& model, const torch::Tensor& labels, Precision p) {
  auto x = OneHot(labels, 5);
  if (p == Precision::kBf16) x = x.contiguous(torch::MemoryFormat::ChannelsLast);
  const MixedPrecision mp(p);
  return model->forward(x).to(torch::kFloat).contiguous();
}

std::pair<double, double> ValidationLossAndIoU(UNet& model, const Tensors& val, Precision p) {
  model->eval();
  torch::NoGradGuard ng;
  double val_loss = 0.0, inter = 0.0, uni = 0.0;
  const int64_t nv = val.labels.size(0);
  int64_t batches = 0;
  for (int64_t b0 = 0; b0 < nv; b0 += 64, ++batches) {
    const int64_t b1 = std::min<int64_t>(b0 + 64, nv);
    const auto labels = val.labels.slice(0, b0, b1);
    const auto gt = val.truth.slice(0, b0, b1);
    const int64_t out = gt.size(-1);
    const auto logits = CentreCrop(Logits(model, labels, p), out);
    val_loss += WAlphaLoss(logits, gt, Hits(CentreCrop(labels, out)), 31).item<double>();
    const auto pred = logits > 0;
    const auto truth = gt > 0.5;
    inter += (pred & truth).sum().item<double>();
    uni += (pred | truth).sum().item<double>();
  }
  return {val_loss / std::max<int64_t>(1, batches), uni > 0 ? inter / uni : 1.0};
}

}  // namespace

TrainResult Train(const TrainOptions& options,
                  const std::function<void(long long, long long)>& on_step,
                  const std::function<void(const EpochLog&)>& on_epoch) {
  options.Validate();
  TrainOptions o = options;
  o.precision = Resolved(o.precision);
  torch::set_num_threads(o.threads);
  const DatasetReader data(o.data);
  const Split split = TrainValSplit(data, o);
  const size_t n_train = split.train.size();
  const Tensors train = LoadTensors(data, o, split.train);
  const Tensors val = LoadTensors(data, o, split.val);

  Network net(5, 32, o.seed);
  if (!o.init.empty()) net.CopyFrom(Network::Load(o.init));
  UNet& model = net.impl().net;
  torch::optim::Adam opt(model->parameters(), torch::optim::AdamOptions(o.lr));

  TrainResult result{std::move(net), {}, split};
  const std::string key = CheckpointKey(o, data.header().checksum);
  const int first_epoch = LoadCheckpoint(o, key, model, opt, result.log);
  const int64_t steps_per_epoch = (static_cast<int64_t>(n_train) + o.batch - 1) / o.batch;
  const int64_t total_steps = steps_per_epoch * o.epochs;
  for (int epoch = first_epoch; epoch <= o.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    std::mt19937_64 rng(o.seed * 1000003ULL + epoch);
    torch::manual_seed(o.seed * 7919ULL + epoch);
    std::vector<int64_t> order(n_train);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    model->train();
    double loss_sum = 0.0;
    for (int64_t s = 0; s < steps_per_epoch; ++s) {
      const int64_t step = (epoch - 1) * steps_per_epoch + s;
      const double lr =
          o.lr_min + 0.5 * (o.lr - o.lr_min) * (1.0 + std::cos(M_PI * step / total_steps));
      for (auto& g : opt.param_groups())
        static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
      const int64_t b0 = s * o.batch, b1 = std::min<int64_t>(b0 + o.batch, n_train);
      const auto idx = torch::tensor(std::vector<int64_t>(order.begin() + b0, order.begin() + b1));
      const int k = static_cast<int>(rng() % 8);
      const auto labels = Symmetry(train.labels.index_select(0, idx), k).contiguous();
      const auto gt = Symmetry(train.truth.index_select(0, idx), k).contiguous();
      opt.zero_grad();
      const auto logits = CentreCrop(Logits(model, labels, o.precision), o.size);
      const auto loss = WAlphaLoss(logits, gt, Hits(CentreCrop(labels, o.size)), 31);
      loss.backward();
      opt.step();
      loss_sum += loss.item<double>();
      if (on_step) on_step(step + 1, total_steps);
    }
    const auto [val_loss, val_iou] = ValidationLossAndIoU(model, val, o.precision);
    EpochLog log;
    log.epoch = epoch;
    log.lr = opt.param_groups()[0].options().get_lr();
    log.train_loss = loss_sum / steps_per_epoch;
    log.val_loss = val_loss;
    log.val_iou = val_iou;
    log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.log.push_back(log);
    if (!o.checkpoint.empty()) SaveCheckpoint(o, key, model, opt, result.log, epoch);
    if (on_epoch) on_epoch(log);
  }
  model->eval();
  return result;
}

}  // namespace imaginav::imagination
