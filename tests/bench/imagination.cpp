// Imagination speed on one thread: the optimised Imaginer (eval mode, no autograd, batch norm
// folded, post-processing included) against the same network in plain eager libtorch with
// autograd on. Weights do not change the cost: a seeded, untrained network is used, so the
// benchmark runs without the shipped models.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "core/io.h"
#include "imagination/imaginer.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {
namespace {

std::string ModelFile(int size) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("imaginav_bench_m" + std::to_string(size) + ".pt"))
          .string();
  Network(5, 32, 1).Save(path);
  ModelInfo info;
  info.name = "bench";
  info.size = size;
  WriteFileAtomic(ModelInfo::PathFor(path), info.ToYaml());
  return path;
}

Grid8 Labels(int size) {
  std::mt19937 rng(3);
  Grid8 g(size, size, 0.05, Point2(0, 0), sensing::kFree);
  for (auto& v : g.data())
    v = rng() % 50 == 0 ? sensing::kTable : (rng() % 3 ? sensing::kFree : sensing::kUnknown);
  return g;
}

// The optimised Imaginer in fp32, and in bf16 where the CPU has bf16 units (skipped elsewhere);
// the label names the precision.
void BM_Imagine(benchmark::State& state, Precision precision) {
  if (precision == Precision::kBf16 && !CpuHasFastBf16()) {
    state.SkipWithError("no AMX-BF16 / AVX512-BF16 on this CPU");
    return;
  }
  const int size = static_cast<int>(state.range(0));
  ImaginerOptions o;
  o.precision = precision;
  state.SetLabel(PrecisionName(precision));
  const Imaginer im(ModelFile(size), o);
  const Grid8 labels = Labels(size);
  for (auto _ : state) {
    const Imagination r = im.Run(labels);
    benchmark::DoNotOptimize(r.occupied.data().data());
  }
}
BENCHMARK_CAPTURE(BM_Imagine, fp32, Precision::kFp32)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Imagine, bf16, Precision::kBf16)
    ->Arg(60)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);

void BM_ImagineEager(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const std::string path = ModelFile(size);
  const Imaginer post(path);  // only its post-processing is used
  Network net = Network::Load(path);
  net.PrepareInference(1, false);  // eval mode and one thread; no folding, autograd stays on
  const Grid8 labels = Labels(size);
  for (auto _ : state) {
    const std::vector<float> x = sensing::OneHot(labels);
    GridF raw(size, size, 0.05, Point2(0, 0), 0.f);
    raw.data() = net.PredictEager(x.data(), 1, size);
    const Imagination r = post.PostProcess(labels, std::move(raw));
    benchmark::DoNotOptimize(r.occupied.data().data());
  }
}
BENCHMARK(BM_ImagineEager)->Arg(60)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace imaginav::imagination

BENCHMARK_MAIN();
