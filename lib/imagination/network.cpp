// The only translation unit that includes libtorch: the U-Net module, batch-norm folding,
// fp16 weight files, the W_alpha loss and the training loop.
#include "imagination/network.h"

#include <ATen/autocast_mode.h>
#include <cpuid.h>
#include <dlfcn.h>
#include <torch/torch.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <numeric>
#include <random>

#include "core/error.h"
#include "core/io.h"
#include "core/options.h"
#include "imagination/dataset_format.h"
#include "imagination/train.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {
namespace {

namespace nn = torch::nn;

// (3x3 conv, batch norm, ReLU) x 2. After Fold(), the batch norms are folded into the
// convolution weights and biases: w' = w * g / sqrt(v + eps), b' = beta - mu * g / sqrt(v + eps).
struct DoubleConvImpl : nn::Module {
  DoubleConvImpl(int in, int out)
      : c1(nn::Conv2dOptions(in, out, 3).padding(1).bias(false)),
        b1(out),
        c2(nn::Conv2dOptions(out, out, 3).padding(1).bias(false)),
        b2(out) {
    register_module("c1", c1);
    register_module("b1", b1);
    register_module("c2", c2);
    register_module("b2", b2);
  }
  torch::Tensor forward(torch::Tensor x) {
    if (folded) {
      x = torch::relu(torch::conv2d(x, w1, f1, 1, 1));
      return torch::relu(torch::conv2d(x, w2, f2, 1, 1));
    }
    x = torch::relu(b1(c1(x)));
    return torch::relu(b2(c2(x)));
  }
  static void FoldOne(const nn::Conv2d& c, const nn::BatchNorm2d& b, torch::Tensor* w,
                      torch::Tensor* bias) {
    const auto scale = b->weight / torch::sqrt(b->running_var + b->options.eps());
    *w = (c->weight * scale.view({-1, 1, 1, 1})).contiguous(torch::MemoryFormat::ChannelsLast);
    *bias = (b->bias - b->running_mean * scale).contiguous();
  }
  void Fold() {
    torch::NoGradGuard ng;
    FoldOne(c1, b1, &w1, &f1);
    FoldOne(c2, b2, &w2, &f2);
    folded = true;
  }
  void ToBf16() {
    for (auto* t : {&w1, &f1, &w2, &f2}) *t = t->to(torch::kBFloat16);
    w1 = w1.contiguous(torch::MemoryFormat::ChannelsLast);
    w2 = w2.contiguous(torch::MemoryFormat::ChannelsLast);
  }
  nn::Conv2d c1;
  nn::BatchNorm2d b1;
  nn::Conv2d c2;
  nn::BatchNorm2d b2;
  bool folded = false;
  torch::Tensor w1, f1, w2, f2;
};
TORCH_MODULE(DoubleConv);

struct UNetImpl : nn::Module {
  UNetImpl(int in, int base)
      : inc(in, base),
        d1(base, 2 * base),
        d2(2 * base, 4 * base),
        d3(4 * base, 8 * base),
        d4(8 * base, 8 * base),
        u1(16 * base, 4 * base),
        u2(8 * base, 2 * base),
        u3(4 * base, base),
        u4(2 * base, base),
        outc(nn::Conv2dOptions(base, 1, 1)) {
    register_module("inc", inc);
    register_module("d1", d1);
    register_module("d2", d2);
    register_module("d3", d3);
    register_module("d4", d4);
    register_module("u1", u1);
    register_module("u2", u2);
    register_module("u3", u3);
    register_module("u4", u4);
    register_module("outc", outc);
  }
  // Bilinear x2, pad to the skip's size, concatenate [skip, up].
  static torch::Tensor Up(const torch::Tensor& x, const torch::Tensor& skip) {
    auto up = torch::upsample_bilinear2d(x, {x.size(2) * 2, x.size(3) * 2}, true);
    const int64_t dy = skip.size(2) - up.size(2), dx = skip.size(3) - up.size(3);
    if (dy || dx) up = torch::constant_pad_nd(up, {dx / 2, dx - dx / 2, dy / 2, dy - dy / 2});
    return torch::cat({skip, up}, 1);
  }
  torch::Tensor forward(const torch::Tensor& x) {  // logits
    auto x1 = inc(x);
    auto x2 = d1(torch::max_pool2d(x1, 2));
    auto x3 = d2(torch::max_pool2d(x2, 2));
    auto x4 = d3(torch::max_pool2d(x3, 2));
    auto x5 = d4(torch::max_pool2d(x4, 2));
    auto y = u1(Up(x5, x4));
    y = u2(Up(y, x3));
    y = u3(Up(y, x2));
    y = u4(Up(y, x1));
    if (!at::autocast::is_cpu_enabled()) return outc(y);
    // Under bf16 mixed precision the 32 -> 1 head runs in fp32: oneDNN 2.6's bf16 1x1
    // backward-data kernel for a single output channel returns gradients about 1000x too small
    // (measured: every layer below the head learnt nothing). The head costs little.
    at::autocast::set_cpu_enabled(false);
    auto logits = outc(y.to(torch::kFloat));
    at::autocast::set_cpu_enabled(true);
    return logits;
  }
  void Fold() {
    for (auto* m : {&inc, &d1, &d2, &d3, &d4, &u1, &u2, &u3, &u4}) (*m)->Fold();
  }
  void ToBf16() {
    for (auto* m : {&inc, &d1, &d2, &d3, &d4, &u1, &u2, &u3, &u4}) (*m)->ToBf16();
    torch::NoGradGuard ng;
    outc->weight.set_data(
        outc->weight.to(torch::kBFloat16).contiguous(torch::MemoryFormat::ChannelsLast));
    outc->bias.set_data(outc->bias.to(torch::kBFloat16));
  }
  DoubleConv inc, d1, d2, d3, d4, u1, u2, u3, u4;
  nn::Conv2d outc;
};
TORCH_MODULE(UNet);

// The BLAS behind torch's convolutions is whichever libblas.so.3 the system provides. Torch
// runs its own intra-op threads, and an experiment infers in several threads at once, so the
// BLAS must compute each call on the calling thread and be safe to call concurrently.
// OpenBLAS' threaded builds are, once their own thread count is 1. Its serial build shares
// unlocked buffers between callers: two concurrent inferences then corrupt each other's
// products (seen as whole patches of wrong probabilities), so with it inference is serialised.
// Reference BLAS and ATLAS need nothing.
// Sets OpenBLAS to one thread once; true when the BLAS must be serialised (the serial build).
bool SetUpBlas() {
  static const bool serialise = [] {
    using SetThreads = void (*)(int);
    using GetParallel = int (*)();
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
    auto get = reinterpret_cast<GetParallel>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
    return get != nullptr && get() == 0;  // 0: the serial build
  }();
  return serialise;
}

std::mutex serial_blas_mutex;

std::unique_lock<std::mutex> BlasLock() {
  return SetUpBlas() ? std::unique_lock<std::mutex>(serial_blas_mutex)
                     : std::unique_lock<std::mutex>();
}

}  // namespace

struct Network::Impl {
  Impl(int in, int base) : in_channels(in), base(base), net(in, base) { SetUpBlas(); }
  int in_channels, base;
  TrainedFor trained;
  UNet net;
  bool inference = false;
  bool channels_last = false;
  Precision precision = Precision::kFp32;
};

const char* PrecisionName(Precision p) { return p == Precision::kBf16 ? "bf16" : "fp32"; }

bool CpuHasFastBf16() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid_count(7, 0, &a, &b, &c, &d) == 0) return false;
  const bool amx_bf16 = (d >> 22) & 1u;
  unsigned a1 = 0, b1 = 0, c1 = 0, d1 = 0;
  const bool avx512_bf16 = __get_cpuid_count(7, 1, &a1, &b1, &c1, &d1) != 0 && ((a1 >> 5) & 1u);
  return amx_bf16 || avx512_bf16;
}

Precision ParsePrecision(const std::string& text, const std::string& field) {
  if (text == "fp32") return Precision::kFp32;
  if (text == "bf16") return Precision::kBf16;
  if (text == "auto") return CpuHasFastBf16() ? Precision::kBf16 : Precision::kFp32;
  throw ValidationError("options", field, text, "expected fp32, bf16 or auto");
}

Network::Network(int in_channels, int base, unsigned long long seed) {
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(in_channels, base);
}
Network::Network(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Network::~Network() = default;
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;

int Network::in_channels() const { return impl_->in_channels; }
int Network::base() const { return impl_->base; }
const TrainedFor& Network::trained() const { return impl_->trained; }

TrainedFor TrainedFor::Legacy(int size) {
  TrainedFor t;
  t.size = size;
  t.observation = {};
  t.output = size;
  return t;
}

size_t Network::ParameterCount() const {
  size_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

namespace {

// Every tensor that defines the network: parameters and batch-norm buffers, by name.
std::vector<std::pair<std::string, torch::Tensor>> NamedState(UNet& net) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : net->named_parameters()) out.emplace_back(p.key(), p.value());
  for (const auto& b : net->named_buffers()) out.emplace_back(b.key(), b.value());
  return out;
}

}  // namespace

void Network::Save(const std::string& path, bool half, const TrainedFor& trained) const {
  torch::serialize::OutputArchive ar;
  auto write_int = [&](const char* key, long long v) {
    ar.write(key, torch::tensor(static_cast<int64_t>(v)));
  };
  write_int("meta.in_channels", impl_->in_channels);
  if (trained.size > 0) write_int("meta.size", trained.size);
  if (trained.size > 0 && trained.has_observation) {
    write_int("meta.observation.kind", static_cast<int>(trained.observation.kind));
    write_int("meta.observation.size", trained.observation.size);
    write_int("meta.observation.memory_ms", std::llround(trained.observation.memory_s * 1000.0));
    write_int("meta.output", trained.output);
  }
  ar.write("meta.base", torch::tensor(static_cast<int64_t>(impl_->base)));
  for (auto& [name, t] : NamedState(impl_->net)) {
    const bool to_half = half && t.is_floating_point();
    ar.write(name, to_half ? t.detach().to(torch::kHalf) : t.detach());
  }
  const std::string tmp = TempName(path);
  try {
    ar.save_to(tmp);
  } catch (const c10::Error& e) {
    std::filesystem::remove(tmp);
    throw IoError(path, "", "", "cannot write model file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw IoError(path, "", "", "cannot write model file: " + ec.message());
  }
}

Network Network::Load(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(path, "", "", "model file not found");
  return FromBytes(ReadFile(path), path);
}

Network Network::FromBytes(const std::string& bytes, const std::string& path) {
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(bytes.data(), bytes.size());
  } catch (const c10::Error&) {
    throw ParseError(path, "", "", "not a readable model file (truncated or corrupted)");
  }
  auto read_int = [&](const char* key) {
    torch::Tensor t;
    try {
      ar.read(key, t);
    } catch (const c10::Error&) {
      throw ParseError(path, key, "", "missing in the model file");
    }
    return static_cast<int>(t.item<int64_t>());
  };
  const int in = read_int("meta.in_channels"), base = read_int("meta.base");
  if (in < 1 || in > 64 || base < 1 || base > 512)
    throw ParseError(path, "meta", std::to_string(in) + "/" + std::to_string(base),
                     "implausible network shape");
  auto impl = std::make_unique<Impl>(in, base);
  {
    torch::Tensor t;
    if (ar.try_read("meta.size", t)) {
      const int size = static_cast<int>(t.item<int64_t>());
      if (size != 60 && size != 100)
        throw ParseError(path, "meta.size", std::to_string(size),
                         "implausible trained window (60 or 100)");
      impl->trained = TrainedFor::Legacy(size);
      if (ar.try_read("meta.observation.kind", t)) {
        TrainedFor& r = impl->trained;
        r.has_observation = true;
        const auto kind = t.item<int64_t>();
        if (kind != 0 && kind != 1)
          throw ParseError(path, "meta.observation.kind", std::to_string(kind),
                           "unknown observation kind (0 scan, 1 memory)");
        r.observation.kind =
            kind == 0 ? sensing::ObservationKind::kScan : sensing::ObservationKind::kMemory;
        r.observation.size = read_int("meta.observation.size");
        r.observation.memory_s = read_int("meta.observation.memory_ms") / 1000.0;
        r.output = read_int("meta.output");
        for (const int s : {r.observation.size, r.output})
          if ((s != 60 && s != 100) || s > size)
            throw ParseError(path, "meta.observation", std::to_string(s),
                             "implausible observation or output window");
      }
    }
  }
  torch::NoGradGuard ng;
  for (auto& [name, t] : NamedState(impl->net)) {
    torch::Tensor v;
    try {
      ar.read(name, v);
    } catch (const c10::Error&) {
      throw ParseError(path, name, "", "tensor missing in the model file");
    }
    if (v.sizes() != t.sizes())
      throw ParseError(path, name, "", "tensor has the wrong shape for this network");
    t.copy_(v.to(t.dtype()));
    if (t.is_floating_point() && !torch::isfinite(t).all().item<bool>())
      throw ParseError(path, name, "", "tensor holds non-finite values");
  }
  return Network(std::move(impl));
}

std::string Network::StateDict() const {
  c10::Dict<std::string, torch::Tensor> dict;
  for (auto& [name, t] : NamedState(impl_->net))
    dict.insert(name, t.detach().is_floating_point() ? t.detach().to(torch::kFloat).contiguous()
                                                     : t.detach().contiguous());
  const std::vector<char> bytes = torch::pickle_save(c10::IValue(dict));
  return std::string(bytes.begin(), bytes.end());
}

namespace {

std::string Shape(const torch::IntArrayRef& sizes) {
  std::string s = "[";
  for (size_t i = 0; i < sizes.size(); ++i) s += (i ? ", " : "") + std::to_string(sizes[i]);
  return s + "]";
}

}  // namespace

Network Network::FromStateDict(const std::string& bytes, const std::string& path, int in_channels,
                               int base) {
  if (in_channels < 1 || in_channels > 64 || base < 1 || base > 512)
    throw ValidationError(path, "base", std::to_string(base), "implausible network shape");
  c10::IValue value;
  try {
    value = torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end()));
  } catch (const c10::Error&) {
    throw ParseError(path, "", "",
                     "not readable as a dict of tensors: save a plain dict in "
                     "torch.save's default format, torch.save(dict(model.state_dict()),"
                     " FILE)");
  }
  if (!value.isGenericDict())
    throw ParseError(path, "", "", "holds no dict of tensors (torch.save(model.state_dict()))");
  std::map<std::string, torch::Tensor> given;
  for (const auto& item : value.toGenericDict()) {
    if (!item.key().isString() || !item.value().isTensor())
      throw ParseError(path, "", "", "holds no dict of name -> tensor");
    given[item.key().toStringRef()] = item.value().toTensor();
  }
  auto impl = std::make_unique<Impl>(in_channels, base);
  torch::NoGradGuard ng;
  const auto state = NamedState(impl->net);
  for (auto& [name, t] : state) {
    const auto it = given.find(name);
    if (it == given.end())
      throw ValidationError(path, name, "", "tensor missing from the state dict");
    const torch::Tensor& v = it->second;
    if (v.sizes() != t.sizes())
      throw ValidationError(path, name, Shape(v.sizes()),
                            "has the wrong shape: this network's is " + Shape(t.sizes()));
    const auto want = t.is_floating_point() ? torch::kFloat : t.scalar_type();
    if (v.scalar_type() != want)
      throw ValidationError(path, name, std::string(c10::toString(v.scalar_type())),
                            std::string("has the wrong dtype: expected ") + c10::toString(want));
    if (v.is_floating_point() && !torch::isfinite(v).all().item<bool>())
      throw ValidationError(path, name, "", "holds non-finite values");
    t.copy_(v);
  }
  for (const auto& [name, v] : given) {
    bool known = false;
    for (const auto& s : state) known = known || s.first == name;
    if (!known) throw ValidationError(path, name, "", "is not a tensor of this network");
  }
  return Network(std::move(impl));
}

void Network::CopyFrom(const Network& other) {
  torch::NoGradGuard ng;
  auto dst = NamedState(impl_->net);
  auto src = NamedState(other.impl_->net);
  IMAGINAV_CHECK(dst.size() == src.size(), "networks differ");
  for (size_t i = 0; i < dst.size(); ++i) dst[i].second.copy_(src[i].second);
}

void Network::PrepareInference(int threads, bool fold, Precision precision) {
  torch::set_num_threads(threads);
  impl_->net->eval();
  fold = fold || precision == Precision::kBf16;
  if (fold) impl_->net->Fold();
  impl_->precision = precision;
  if (precision == Precision::kBf16) impl_->net->ToBf16();
  impl_->inference = true;
  // Channels-last activations let the convolutions run on oneDNN's NHWC kernels.
  impl_->channels_last = fold;
  if (impl_->channels_last) {
    torch::NoGradGuard ng;
    auto& w = impl_->net->outc->weight;
    w.set_data(w.contiguous(torch::MemoryFormat::ChannelsLast));
  }
}

std::vector<float> Network::Predict(const float* input, int n, int size) const {
  c10::InferenceMode guard;
  const auto blas = BlasLock();
  auto x = torch::from_blob(const_cast<float*>(input), {n, impl_->in_channels, size, size});
  if (impl_->channels_last) x = x.contiguous(torch::MemoryFormat::ChannelsLast);
  if (impl_->precision == Precision::kBf16) x = x.to(torch::kBFloat16);
  auto y = torch::sigmoid(impl_->net->forward(x).to(torch::kFloat)).contiguous();
  return std::vector<float>(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
}

std::vector<float> Network::PredictEager(const float* input, int n, int size) const {
  const auto blas = BlasLock();
  auto x = torch::from_blob(const_cast<float*>(input), {n, impl_->in_channels, size, size}).clone();
  auto y = torch::sigmoid(impl_->net->forward(x)).contiguous();
  return std::vector<float>(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
}

namespace {

// x: n x 1 x h x w logits; gt and hits n x 1 x h x w in {0, 1}.
torch::Tensor WAlphaLoss(const torch::Tensor& logits, const torch::Tensor& gt,
                         const torch::Tensor& hits, int pool) {
  const auto d = torch::max_pool2d(hits, pool, 1, pool / 2);
  const double all = static_cast<double>(gt.numel());
  const double pos_gt = gt.sum().item<double>(), pos_d = (d > 0).sum().item<double>();
  const double alpha = pos_gt > 0 ? std::min(all / pos_gt, 30.0) : 30.0;
  const double gamma = pos_d > 0 ? std::min(all / pos_d, 10.0) : 10.0;
  const auto w =
      1.0 + (alpha - 1.0) * (gt > 0).to(torch::kFloat) + (gamma - 1.0) * (d > 0).to(torch::kFloat);
  return torch::binary_cross_entropy_with_logits(logits, gt, w);
}

}  // namespace

double WeightedBceLoss(const std::vector<float>& logits, const std::vector<float>& truth,
                       const std::vector<float>& hits, int n, int h, int w, int pool) {
  auto t = [&](const std::vector<float>& v) {
    return torch::from_blob(const_cast<float*>(v.data()), {n, 1, h, w}).clone();
  };
  return WAlphaLoss(t(logits), t(truth), t(hits), pool).item<double>();
}

void TrainOptions::Validate() const {
  const std::string o = "train options";
  if (size != 60 && size != 100)
    throw ValidationError(o, "size", std::to_string(size), "must be 60 or 100");
  observation.Validate(o, "observation");
  RequireIntRange(o, "epochs", epochs, 1, 10000);
  RequireIntRange(o, "batch", batch, 1, 1024);
  RequireRange(o, "lr", lr, 1e-9, 1.0);
  RequireRange(o, "lr_min", lr_min, 0.0, lr);
  RequireRange(o, "val_fraction", val_fraction, 1e-6, 0.5);
  RequireIntRange(o, "max_samples", max_samples, 0, 100000000);
  RequireIntRange(o, "max_val_samples", max_val_samples, 0, 100000000);
  RequireIntRange(o, "threads", threads, 1, 64);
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
  const std::string tmp = TempName(o.checkpoint);
  ar.save_to(tmp);
  std::filesystem::rename(tmp, o.checkpoint);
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

TrainResult Train(const TrainOptions& o, const std::function<void(long long, long long)>& on_step,
                  const std::function<void(const EpochLog&)>& on_epoch) {
  o.Validate();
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
