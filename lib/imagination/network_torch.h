// Private to lib/imagination's .cpp files (network.cpp, train.cpp): the U-Net as a libtorch
// module, Network's implementation and the W_alpha loss. No other module includes it, so libtorch
// stays inside lib/imagination.
#pragma once

#include <ATen/autocast_mode.h>
#include <torch/torch.h>

#include "imagination/network.h"

namespace imaginav::imagination {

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

struct Network::Impl {
  Impl(int in, int base);  // sets up the BLAS (network.cpp)
  int in_channels, base;
  TrainedFor trained;
  UNet net;
  bool inference = false;
  bool channels_last = false;
  Precision precision = Precision::kFp32;
};

// The weighted binary cross-entropy of the paper: x: n x 1 x h x w logits; gt and hits
// n x 1 x h x w in {0, 1}; `pool` the hits' dilation window.
torch::Tensor WAlphaLoss(const torch::Tensor& logits, const torch::Tensor& gt,
                         const torch::Tensor& hits, int pool);

// The archive's bytes, the same for the same contents (a model file, a checkpoint); IoError
// naming `path` when libtorch cannot serialise it.
std::string ArchiveBytes(torch::serialize::OutputArchive& ar, const std::string& path);

}  // namespace imaginav::imagination
