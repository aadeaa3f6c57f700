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

template <bool kBrute>
void ScanBench(benchmark::State& state) {
  LaserOptions o;
  if (getenv("NONOISE")) o.noise_sigma = 0;
  double cell = getenv("CELL") ? atof(getenv("CELL")) : 0.5;
  const SemanticLaser laser(Scenario4(), o, cell);
  const auto& poses = Poses();
  std::mt19937_64 rng(1);
  size_t i = 0, hits = 0;
  for (auto _ : state) {
    const Scan s = kBrute ? laser.CastBruteForce(poses[i++ % poses.size()], &rng)
                          : laser.Cast(poses[i++ % poses.size()], &rng);
    hits += s.beams[0].kind != HitKind::kNone;
    benchmark::DoNotOptimize(s.beams.data());
  }
  state.SetItemsProcessed(state.iterations() * laser.options().beams);
  state.counters["primitives"] = static_cast<double>(laser.primitive_count());
}

void BM_SemanticScan(benchmark::State& state) { ScanBench<false>(state); }
void BM_SemanticScanBruteForce(benchmark::State& state) { ScanBench<true>(state); }
BENCHMARK(BM_SemanticScan);
BENCHMARK(BM_SemanticScanBruteForce);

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
