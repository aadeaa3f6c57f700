// The imagination U-Net (REFERENCE.md, "Imagination unit"): base 32 channels, 4 down-samplings
// (max-pool 2x2), bilinear up-sampling x2 with padding to the skip size and concatenation,
// double_conv = (3x3 conv, padding 1, batch norm, ReLU) x 2, a 1x1 conv to one channel and a
// sigmoid. About 3.35 M parameters. Fully convolutional: the same weights run on 60 x 60 and
// 100 x 100 windows. Input: the one-hot channels of sensing/egocentric.h (channels-first).
//
// This header is free of torch: libtorch stays inside lib/imagination/*.cpp. Tensors cross the
// boundary as plain float arrays, batch-major: input n x C x S x S, output n x S x S.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sensing/observation.h"

namespace imaginav::imagination {

// Inference arithmetic. bf16 runs the folded convolutions in bfloat16 through oneDNN (AMX or
// AVX512-BF16 tile kernels where the CPU has them) and returns fp32 probabilities. kAuto is the
// option "auto": bf16 where CpuHasFastBf16(), else fp32 (Resolved()); what runs is never kAuto.
enum class Precision { kFp32, kBf16, kAuto };
// fp32, bf16, auto: the names in the enum's order (the option tables take them).
const std::vector<std::string>& PrecisionNames();
const char* PrecisionName(Precision p);
Precision Resolved(Precision p);  // kAuto as this machine resolves it; the others as given
// Parses fp32 | bf16 | auto, resolved (auto: bf16 where CpuHasFastBf16(), else fp32); throws
// ValidationError naming `field`.
Precision ParsePrecision(const std::string& text, const std::string& field);
// Whether this CPU has bf16 matrix units (AMX-BF16 or AVX512-BF16), read with cpuid at run time.
bool CpuHasFastBf16();

// What a model file records beside its weights: the window the network was trained at and,
// since observation kinds exist, what it saw and imagined there. A file with a window and no
// observation is a model of the current 60 x 60 scan imagining that whole window (the only kind
// there was before).
struct TrainedFor {
  int size = 0;                  // 60 or 100; 0: not recorded
  bool has_observation = false;  // the next two recorded (else: Legacy(size))
  sensing::ObservationSpec observation;
  int output = 0;  // the window imagined [cells]
  // What a file without an observation record holds (see above).
  static TrainedFor Legacy(int size);
};

class Network {
 public:
  explicit Network(int in_channels = 5, int base = 32, unsigned long long seed = 1);
  ~Network();
  Network(Network&&) noexcept;
  Network& operator=(Network&&) noexcept;

  // Loads weights written by Save. Throws ParseError naming the file when it is missing,
  // truncated, corrupted or holds a different network.
  static Network Load(const std::string& path);
  // The same from the file's bytes, already read (`path` names it in errors).
  static Network FromBytes(const std::string& bytes, const std::string& path);
  // Writes the weights atomically; fp16 on disk when `half` (about 6.7 MB). `trained` is
  // stored beside the weights, so metadata that claims another window or observation is caught
  // when the model is loaded.
  void Save(const std::string& path, bool half = true, const TrainedFor& trained = {}) const;
  // What Save recorded.
  const TrainedFor& trained() const;
  int trained_size() const { return trained().size; }
  // Every weight and batch-norm statistic by name ("inc.c1.weight", "d1.b2.running_mean", ...)
  // as fp32 tensors (int64 for the batch counts), pickled as torch.save writes a dict, so that
  // Python's torch.load reads it.
  std::string StateDict() const;
  // A network of `in_channels` and `base` with the weights of such a dict (from StateDict or
  // from Python's torch.save of a state_dict). Throws ValidationError naming `path` and the
  // tensor, one line each, for a missing or unexpected tensor, a shape (giving both) or a dtype
  // other than this network's, and non-finite values; ParseError for bytes that are no dict.
  static Network FromStateDict(const std::string& bytes, const std::string& path, int in_channels,
                               int base);
  // Copies every weight from another network of the same shape (fine-tuning starts).
  void CopyFrom(const Network& other);

  int in_channels() const;
  int base() const;
  size_t ParameterCount() const;

  // Inference setup: eval mode, batch norm folded into the convolutions (unless `fold` is off),
  // intra-op threads. Predict then runs without autograd.
  // With kBf16 the weights are folded whatever `fold` says.
  void PrepareInference(int threads, bool fold = true, Precision precision = Precision::kFp32);
  // Probabilities (sigmoid) for n inputs of size x size.
  std::vector<float> Predict(const float* input, int n, int size) const;
  // The same network in plain eager mode: unfolded, autograd on (a baseline for benchmarks).
  std::vector<float> PredictEager(const float* input, int n, int size) const;

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit Network(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Weighted binary cross-entropy with W_alpha (REFERENCE.md): per pixel
//   w = 1 + (alpha - 1) [GT > 0] + (gamma - 1) [D > 0],
//   alpha = min(N_all / N_pos(GT), 30), gamma = min(N_all / N_pos(D), 10) over the batch,
//   D = the observed object hits dilated by a pool x pool max-pool;
// loss = mean over pixels of w * BCE(sigmoid(logit), GT). Arrays are n x h x w.
double WeightedBceLoss(const std::vector<float>& logits, const std::vector<float>& truth,
                       const std::vector<float>& hits, int n, int h, int w, int pool = 31);

}  // namespace imaginav::imagination
