// Semantic laser throughput on scenario4, the densest map: 360-beam scans at seeded poses near
// objects (where the dataset samples) and anywhere in the room. items_per_second counts beams.
#include <benchmark/benchmark.h>

#include <random>

#include "sensing/egocentric.h"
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
