// Semantic laser throughput on scenario4, the densest map: 360-beam scans at seeded poses near
// objects (where the dataset samples) and anywhere in the room. items_per_second counts beams.
#include <benchmark/benchmark.h>

#include <random>

#include "sensing/egocentric.h"
#include "sensing/memory.h"
#include "sensing/semantic_laser.h"

namespace imaginav::sensing {
namespace {

const world::Map& Scenario4() {
  static const world::Map m = world::Map::Load(IMAGINAV_SOURCE_DIR "/maps/train/scenario4.yaml");
  return m;
}

// 512 seeded poses: half within 2 m of an object, half uniform over the room; all collision-free.
const std::vector<Pose2>& Poses() {
  static const std::vector<Pose2> poses = [] {
    const world::Map& m = Scenario4();
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> ux(m.bounds().min.x(), m.bounds().max.x());
    std::uniform_real_distribution<double> uy(m.bounds().min.y(), m.bounds().max.y());
    std::uniform_real_distribution<double> u2(-2.0, 2.0), ua(-M_PI, M_PI);
    std::uniform_int_distribution<size_t> uo(0, m.objects().size() - 1);
    std::vector<Pose2> out;
    while (out.size() < 512) {
      Pose2 p;
      if (out.size() % 2) {
        p = {ux(rng), uy(rng), ua(rng)};
      } else {
        const Point2 c = m.objects()[uo(rng)].pose.position();
        p = {c.x() + u2(rng), c.y() + u2(rng), ua(rng)};
      }
      if (m.bounds().Contains(p.position()) && m.ObstacleDistance(p.position()) > 0.105)
        out.push_back(p);
    }
    return out;
  }();
  return poses;
}

enum class Caster { kBucketed, kBruteForce, kGridWalk };

template <Caster kCaster, bool kNoise = true>
void ScanBench(benchmark::State& state) {
  LaserOptions o;
  if (kCaster == Caster::kGridWalk) o.fov = 2.0 * M_PI - 1e-6;  // not a full circle: per-beam walk
  const SemanticLaser laser(Scenario4(), o);
  const auto& poses = Poses();
  std::mt19937_64 rng(1);
  size_t i = 0;
  for (auto _ : state) {
    const Pose2& p = poses[i++ % poses.size()];
    std::mt19937_64* noise = kNoise ? &rng : nullptr;
    const Scan s =
        kCaster == Caster::kBruteForce ? laser.CastBruteForce(p, noise) : laser.Cast(p, noise);
    benchmark::DoNotOptimize(s.beams.data());
  }
  state.SetItemsProcessed(state.iterations() * laser.options().beams);
  state.counters["primitives"] = static_cast<double>(laser.primitive_count());
}

// The full-circle scan (angular buckets), the reference that tests every edge, and the grid walk
// used for single rays and partial fields of view.
void BM_SemanticScan(benchmark::State& state) { ScanBench<Caster::kBucketed>(state); }
void BM_SemanticScanBruteForce(benchmark::State& state) { ScanBench<Caster::kBruteForce>(state); }
void BM_SemanticScanGridWalk(benchmark::State& state) { ScanBench<Caster::kGridWalk>(state); }
BENCHMARK(BM_SemanticScan);
BENCHMARK(BM_SemanticScanBruteForce);
BENCHMARK(BM_SemanticScanGridWalk);
// Without range noise: the same casts, so the difference to the two above is what drawing one
// Gaussian per beam costs (the episode's random stream, kept as it is for equal results).
void BM_SemanticScanNoiseless(benchmark::State& state) {
  ScanBench<Caster::kBucketed, false>(state);
}
void BM_SemanticScanBruteForceNoiseless(benchmark::State& state) {
  ScanBench<Caster::kBruteForce, false>(state);
}
BENCHMARK(BM_SemanticScanNoiseless);
BENCHMARK(BM_SemanticScanBruteForceNoiseless);

// The semantic memory along a drive: 100 scans 0.044 m apart (0.2 s at 0.22 m/s) through the
// room. BM_MemoryInsert: one scan into the memory; BM_MemoryRender/N: the N x N window at the
// pose; BM_MemoryObservation/N: what one imagination step costs, two scans (5 Hz scans, 2.5 Hz
// imagination) and one render.
const std::vector<Scan>& DriveScans() {
  static const std::vector<Scan> scans = [] {
    const SemanticLaser laser(Scenario4());
    const world::Map& m = Scenario4();
    std::mt19937_64 rng(7);
    std::vector<Scan> out;
    const Point2 a = m.bounds().min + 0.3 * (m.bounds().max - m.bounds().min);
    const Point2 b = m.bounds().min + 0.7 * (m.bounds().max - m.bounds().min);
    const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
    for (int i = 0; i < 100; ++i) {
      const Point2 p = a + (0.044 * i / (b - a).norm()) * (b - a);
      out.push_back(laser.Cast({p.x(), p.y(), heading}, &rng));
    }
    return out;
  }();
  return scans;
}

void BM_MemoryInsert(benchmark::State& state) {
  SemanticMemory memory(4.0);
  const auto& scans = DriveScans();
  size_t i = 0;
  double t = 0;
  for (auto _ : state) {
    const Scan& s = scans[i++ % scans.size()];
    memory.Insert(s, t, s.pose);
    t += 0.2;
  }
}
BENCHMARK(BM_MemoryInsert)->Unit(benchmark::kMicrosecond);

void BM_MemoryRender(benchmark::State& state) {
  SemanticMemory memory(4.0);
  const auto& scans = DriveScans();
  for (int i = 0; i < 21; ++i) memory.Insert(scans[i], 0.2 * i, scans[i].pose);
  for (auto _ : state) {
    const Grid8 g = memory.Render(scans[20].pose, 4.0, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(g.data().data());
  }
}
BENCHMARK(BM_MemoryRender)->Arg(60)->Arg(100)->Unit(benchmark::kMicrosecond);

void BM_MemoryObservation(benchmark::State& state) {
  SemanticMemory memory(4.0);
  const auto& scans = DriveScans();
  size_t i = 0;
  double t = 0;
  for (auto _ : state) {
    for (int k = 0; k < 2; ++k, t += 0.2) {
      const Scan& s = scans[i++ % scans.size()];
      memory.Insert(s, t, s.pose);
    }
    const Grid8 g = memory.Render(scans[(i - 1) % scans.size()].pose, t - 0.2,
                                  static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(g.data().data());
  }
}
BENCHMARK(BM_MemoryObservation)->Arg(60)->Arg(100)->Unit(benchmark::kMicrosecond);

// The current scan's observation grid, the baseline of the memory's cost.
void BM_ObservationGrid(benchmark::State& state) {
  const auto& scans = DriveScans();
  size_t i = 0;
  for (auto _ : state) {
    const Grid8 g = ObservationGrid(scans[i++ % scans.size()], static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(g.data().data());
  }
}
BENCHMARK(BM_ObservationGrid)->Arg(60)->Arg(100)->Unit(benchmark::kMicrosecond);

// Scan plus the 60x60 observation and the four ground-truth windows: one dataset sample.
void BM_EgocentricSample(benchmark::State& state) {
  const SemanticLaser laser(Scenario4());
  const auto& poses = Poses();
  std::mt19937_64 rng(1);
  size_t i = 0;
  for (auto _ : state) {
    const Pose2& p = poses[i++ % poses.size()];
    const Scan s = laser.Cast(p, &rng);
    const Grid8 obs = ObservationGrid(s, kObservedSize);
    benchmark::DoNotOptimize(obs.data().data());
    for (int size : {kObservedSize, kLargeSize})
      for (bool ext : {false, true}) {
        const Grid8 gt = GroundTruth(Scenario4(), p.position(), size, ext);
        benchmark::DoNotOptimize(gt.data().data());
      }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EgocentricSample);

}  // namespace
}  // namespace imaginav::sensing

BENCHMARK_MAIN();
