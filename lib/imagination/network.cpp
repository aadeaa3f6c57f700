// The U-Net on libtorch: batch-norm folding, fp16 weight files, inference and the W_alpha loss
// (the module itself is in network_torch.h, the training loop in train.cpp).
#include "imagination/network.h"

#include <ATen/autocast_mode.h>
#include <cpuid.h>
#include <dlfcn.h>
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
#include <sstream>

#include "core/error.h"
#include "core/io.h"
#include "core/options.h"
#include "imagination/dataset_format.h"
#include "imagination/network_torch.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {
namespace {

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

Network::Impl::Impl(int in, int base) : in_channels(in), base(base), net(in, base) { SetUpBlas(); }

const std::vector<std::string>& PrecisionNames() {
  static const std::vector<std::string> names = {"fp32", "bf16", "auto"};
  return names;
}

const char* PrecisionName(Precision p) { return PrecisionNames()[static_cast<size_t>(p)].c_str(); }

Precision Resolved(Precision p) {
  if (p != Precision::kAuto) return p;
  return CpuHasFastBf16() ? Precision::kBf16 : Precision::kFp32;
}

bool CpuHasFastBf16() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid_count(7, 0, &a, &b, &c, &d) == 0) return false;
  const bool amx_bf16 = (d >> 22) & 1u;
  unsigned a1 = 0, b1 = 0, c1 = 0, d1 = 0;
  const bool avx512_bf16 = __get_cpuid_count(7, 1, &a1, &b1, &c1, &d1) != 0 && ((a1 >> 5) & 1u);
  return amx_bf16 || avx512_bf16;
}

Precision ParsePrecision(const std::string& text, const std::string& field) {
  return Resolved(static_cast<Precision>(ChoiceIndex("options", field, text, PrecisionNames())));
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

// What a model file's tensor must be, checked in the arithmetic it is stored in (fp16): finite
// after the conversion (|x| <= 65504), and a batch norm's running variance >= 0. "" when fine.
std::string TensorProblem(const std::string& name, const torch::Tensor& v) {
  if (!v.is_floating_point()) return "";
  if (!torch::isfinite(v.to(torch::kHalf)).all().item<bool>())
    return "holds values that are not finite in fp16, the arithmetic a model file stores "
           "(|x| > 65504, NaN or inf)";
  const std::string var = "running_var";
  if (name.size() >= var.size() && name.compare(name.size() - var.size(), var.size(), var) == 0 &&
      (v < 0).any().item<bool>())
    return "a batch norm's running variance below 0 (every prediction would be NaN)";
  return "";
}

// Every tensor that defines the network: parameters and batch-norm buffers, by name.
std::vector<std::pair<std::string, torch::Tensor>> NamedState(UNet& net) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : net->named_parameters()) out.emplace_back(p.key(), p.value());
  for (const auto& b : net->named_buffers()) out.emplace_back(b.key(), b.value());
  return out;
}

}  // namespace

std::string ArchiveBytes(torch::serialize::OutputArchive& ar, const std::string& path) {
  std::ostringstream out;
  try {
    ar.save_to(out);
  } catch (const c10::Error& e) {
    throw IoError(path, "", "", "cannot write model file");
  }
  return std::move(out).str();
}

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
  // Serialised in memory: written to a file, the archive would name its records after the
  // temporary file (host, process, random part), and two saves of the same weights would differ.
  WriteFileAtomic(path, ArchiveBytes(ar, path));
}

Network Network::Load(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError(path, "", "", "model file not found");
  return FromBytes(ReadInput(path), path);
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
    const std::string problem = TensorProblem(name, t);
    if (!problem.empty()) throw ParseError(path, name, "", "tensor " + problem);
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
    const std::string problem = TensorProblem(name, v);
    if (!problem.empty()) throw ValidationError(path, name, "", problem);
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
  precision = Resolved(precision);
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

double WeightedBceLoss(const std::vector<float>& logits, const std::vector<float>& truth,
                       const std::vector<float>& hits, int n, int h, int w, int pool) {
  auto t = [&](const std::vector<float>& v) {
    return torch::from_blob(const_cast<float*>(v.data()), {n, 1, h, w}).clone();
  };
  return WAlphaLoss(t(logits), t(truth), t(hits), pool).item<double>();
}

}  // namespace imaginav::imagination
