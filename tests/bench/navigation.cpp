// Navigation costs on one core: fusing a scan and a 60x60 imagination into the FusedMap, A*
// across scenario6's global costmap, one warm-started elastic-band optimisation on a local
// costmap recorded from scenario6, and single control cycles of an episode.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>

#include "mapping/costmap.h"
#include "mapping/fused_map.h"
#include "planning/astar.h"
#include "planning/elastic_band.h"
#include "sensing/egocentric.h"
#include "sensing/semantic_laser.h"
#include "sim/episode.h"
#include "world/raster.h"

namespace imaginav {
namespace {

const world::Map& Scenario6() {
  static const world::Map m = world::Map::Load(IMAGINAV_SOURCE_DIR "/maps/test/scenario6.yaml");
  return m;
}

// Scans along a drive across scenario6 (0.04 m apart, as at 0.2 m/s and 5 Hz), each fused with
// a 60x60 imagination window, into a map that starts empty every 100 scans (outside the timing):
// cells already clamped cost less than new ones, so a repeated scan would flatter the figure.
void BM_FuseScan(benchmark::State& state) {
  const world::Map& m = Scenario6();
  const sensing::SemanticLaser laser(m);
  std::mt19937_64 rng(1);
  struct Input {
    Point2 origin;
    std::vector<Point2> hits, clear;
    Grid8 occ;
    GridF mask;
  };
  std::vector<Input> inputs;
  for (int i = 0; i < 100; ++i) {
    const Pose2 pose{3.8, 5.6 + 0.04 * i, 1.57};
    const sensing::Scan scan = laser.Cast(pose, &rng);
    Grid8 occ = sensing::GroundTruth(m, pose.position(), 60, false);
    GridF mask(60, 60, 0.05, occ.origin(), 1.f);
    Input in{pose.position(), {}, {}, std::move(occ), std::move(mask)};
    sensing::ScanPoints(scan, &in.hits, &in.clear);
    inputs.push_back(std::move(in));
  }
  auto fresh = [&] {
    auto f = std::make_unique<mapping::FusedMap>();
    f->SetExtent(m.extent());  // as in an episode
    return f;
  };
  auto fused = fresh();
  size_t next = 0, nodes = 0;
  for (auto _ : state) {
    if (next == inputs.size()) {
      state.PauseTiming();
      nodes = fused->NodeCount();
      fused = fresh();
      next = 0;
      state.ResumeTiming();
    }
    const Input& in = inputs[next++];
    fused->InsertScan(in.origin, in.hits, in.clear);
    fused->InsertImagination(in.occ, in.mask);
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_FuseScan)->Unit(benchmark::kMillisecond);

void BM_AStarFullMap(benchmark::State& state) {
  const world::Map& m = Scenario6();
  Grid8 lethal = world::MapGrid(m, 0.05);
  world::RasteriseLayer(m, world::Layer::kWalls, lethal, 1);
  world::RasteriseLayer(m, world::Layer::kLegs, lethal, 1);
  const Grid8 cost = mapping::Inflate(lethal, {});
  const Point2 a(-4.0, -4.0), b(25.5, 18.0);  // a diagonal across the room
  size_t expanded = 0;
  for (auto _ : state) {
    const planning::Plan p = planning::PlanPath(cost, a, b);
    expanded = p.expanded;
    benchmark::DoNotOptimize(p.cost);
  }
  state.counters["expanded"] = static_cast<double>(expanded);
}
BENCHMARK(BM_AStarFullMap)->Unit(benchmark::kMillisecond);

// The argument: the band's candidates (1: the band along the path; 2: with one alternative in
// another homotopy class); the second, 1 for the band that turns on the spot (turn_in_place).
void BM_ElasticBandCycle(benchmark::State& state) {
  const world::Map& m = Scenario6();
  const Pose2 start{3.0, 6.4, 0.0};
  Grid8 local = mapping::WindowAround(start.position(), 5.0, 0.05);
  world::RasteriseLayer(m, world::Layer::kLegs, local, 1);
  planning::ElasticBandOptions o;
  o.candidates = static_cast<int>(state.range(0));
  o.turn_in_place = state.range(1) != 0;
  planning::ElasticBand band(o);
  band.SetDistanceField(mapping::DistanceField(local));
  std::vector<Point2> path;
  for (int i = 0; i <= 40; ++i) path.emplace_back(3.0 + 0.05 * i, 6.4 + 0.01 * i);
  const Pose2 goal{5.0, 6.8, 0.2};
  band.Optimize(start, goal, path);
  for (auto _ : state) {
    const planning::BandResult r = band.Optimize(start, goal, path);  // warm-started
    benchmark::DoNotOptimize(r.command.v);
  }
}
BENCHMARK(BM_ElasticBandCycle)
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->ArgNames({"candidates", "turn"})
    ->Unit(benchmark::kMillisecond);

// The band beside a 0.3 m block on its chord, the global path passing above it: with
// candidates 2 an alternative below the block is optimised every cycle too (the counter
// `candidates` is the bands optimised per cycle, 2 when the alternative exists).
void BM_ElasticBandAroundABlock(benchmark::State& state) {
  Grid8 lethal(100, 80, 0.05, Point2(-1.5, -2.0), 0);
  for (double x = 0.875; x < 1.15; x += 0.05)
    for (double y = -0.075; y < 0.2; y += 0.05) {
      const auto c = lethal.WorldToCell(Point2(x, y));
      lethal.at(c.x(), c.y()) = 1;
    }
  planning::ElasticBandOptions o;
  o.candidates = static_cast<int>(state.range(0));
  planning::ElasticBand band(o);
  band.SetDistanceField(mapping::DistanceField(lethal));
  std::vector<Point2> path;
  for (int i = 0; i <= 20; ++i) path.emplace_back(0.1 * i, 0.55 * std::sin(M_PI * 0.1 * i / 2.0));
  const Pose2 start{0.0, 0.0, 0.0}, goal{2.0, 0.0, 0.0};
  band.Optimize(start, goal, path);
  int candidates = 0;
  for (auto _ : state) {
    const planning::BandResult r = band.Optimize(start, goal, path);  // warm-started
    candidates = r.candidates;
    benchmark::DoNotOptimize(r.command.v);
  }
  state.counters["candidates"] = candidates;
}
BENCHMARK(BM_ElasticBandAroundABlock)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("candidates")
    ->Unit(benchmark::kMillisecond);

// Every capture runs the 600 cycles of one 60 s episode, so its mean is over a whole episode.
constexpr int kEpisodeCycles = 600;

// One control cycle of an episode of scenario6 p1 (the first 60 simulated seconds, then the
// episode starts over): a scan at 5 Hz with fusion, imagination at 2.5 Hz, global replans, the
// local costmap and distance field, the elastic band, the supervisor and the robot step. The time
// per iteration is the mean over the cycles of an episode.
// The networks run at the default precision (auto); the fp32 captures are the baseline. `erode`
// and `goal_tolerance` are the episode options imaginer.erode and astar.goal_tolerance.
void BM_ControlCycle(benchmark::State& state, const std::string& agent_name,
                     const std::string& precision = "auto", int erode = 0,
                     double goal_tolerance = 0.0) {
  const world::Map& m = Scenario6();
  const world::MapPath& path = *m.FindPath("p1");
  sim::EpisodeOptions o;
  o.timeout = kEpisodeCycles / o.control_rate;
  o.precision = imagination::ParsePrecision(precision, "precision");
  o.agent.imaginer.erode = erode;
  o.astar.goal_tolerance = goal_tolerance;
  const sim::EpisodeOptions resolved = o.Resolve();
  state.SetLabel(imagination::PrecisionName(resolved.precision));
  const auto agent =
      imagination::MakeAgent(agent_name, resolved.agent, IMAGINAV_SOURCE_DIR "/models");
  auto episode = std::make_unique<sim::Episode>(m, path, *agent, o);
  sim::StageProfile total;  // of every episode run, as ms per cycle in the counters
  auto add = [&](const sim::StageProfile& p) {
    for (int s = 0; s < sim::StageProfile::kStages; ++s) total.ms[s] += p.ms[s];
    total.cycles += p.cycles;
  };
  for (auto _ : state) {
    if (!episode->Step()) {
      state.PauseTiming();
      add(episode->profile());
      episode = std::make_unique<sim::Episode>(m, path, *agent, o);
      state.ResumeTiming();
    }
  }
  add(episode->profile());
  for (int s = 0; s < sim::StageProfile::kStages; ++s)
    state.counters[std::string(sim::StageProfile::Name(s)) + "_ms"] = total.PerCycle(s);
}
BENCHMARK_CAPTURE(BM_ControlCycle, none, std::string("none"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, oracle, std::string("oracle"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, unet60ext, std::string("unet60ext"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, unet100ext, std::string("unet100ext"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
// The observation variants (docs/agents.md): a memory at 60 and 100, a 100 x 100 observation
// imagining 60 x 60, and the 100 x 100 scan.
BENCHMARK_CAPTURE(BM_ControlCycle, mem60ext, std::string("mem60ext"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, wide60ext, std::string("wide60ext"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
// wide60ext with the plan tolerance and its imagination eroded by 2 cells (README).
BENCHMARK_CAPTURE(BM_ControlCycle, wide60ext_gt19_e2, std::string("wide60ext"), std::string("auto"),
                  2, 0.19)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, mem100ext, std::string("mem100ext"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, scan100ext, std::string("scan100ext"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, unet60ext_fp32, std::string("unet60ext"), std::string("fp32"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);
BENCHMARK_CAPTURE(BM_ControlCycle, unet100ext_fp32, std::string("unet100ext"), std::string("fp32"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kEpisodeCycles);

}  // namespace
}  // namespace imaginav

BENCHMARK_MAIN();
