#include "sim/episode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "sensing/egocentric.h"
#include "sim/costmap_layers.h"
#include "sim/table_room.h"
#include "test_util.h"

namespace imaginav::sim {
namespace {

using testing_rooms::TableRoom;

TEST(Episode, NoneDrivesUnderTheTableOracleGoesAround) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 120.0;
  const EpisodeResult none =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_TRUE(none.success) << EndReasonName(none.reason);
  EXPECT_EQ(none.collisions, 0);
  EXPECT_GT(none.share_under_objects, 0.05);
  const EpisodeResult oracle =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("oracle", {}, ""), o);
  EXPECT_TRUE(oracle.success) << EndReasonName(oracle.reason);
  EXPECT_EQ(oracle.collisions, 0);
  EXPECT_EQ(oracle.time_under_objects, 0.0);
  EXPECT_GT(oracle.path_length, none.path_length);
  EXPECT_GT(oracle.min_clearance, 0.0);
  // Deterministic for a seed (compute times aside).
  const EpisodeResult again =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_EQ(again.path_length, none.path_length);
  EXPECT_EQ(again.duration, none.duration);
}

// An agent that declares a memory observation and records what the episode gives it.
class MemoryProbe : public imagination::Agent {
 public:
  explicit MemoryProbe(int size) : Agent("probe"), size_(size) {}
  sensing::ObservationSpec observation() const override {
    return {sensing::ObservationKind::kMemory, size_, 4.0};
  }
  imagination::ImaginationWindow Imagine(const imagination::AgentInput& in) const override {
    const Grid8 scan = sensing::ObservationGrid(*in.scan, size_);
    long seen = 0, scanned = 0, lost = 0;
    for (size_t i = 0; i < scan.size(); ++i) {
      seen += in.observation->data()[i] != sensing::kUnknown;
      scanned += scan.data()[i] != sensing::kUnknown;
      lost += scan.data()[i] != sensing::kUnknown && in.observation->data()[i] != scan.data()[i];
    }
    sizes.push_back(in.observation->width());
    more += seen > scanned;
    differs += lost > 0;
    ++calls;
    const Grid8& o = *in.observation;
    return {Grid8(o.width(), o.height(), o.resolution(), o.origin(), 0),
            GridF(o.width(), o.height(), o.resolution(), o.origin(), 0.f)};
  }
  mutable std::vector<int> sizes;
  mutable int more = 0, differs = 0, calls = 0;

 private:
  int size_;
};

// An agent that declares a memory gets the memory, of its size, every imagination step: it holds
// every cell of the current scan with the scan's label, and more once the robot has moved.
TEST(Episode, AMemoryAgentGetsTheMemoryItDeclares) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 20.0;
  for (int size : {60, 100}) {
    const MemoryProbe probe(size);
    RunEpisode(m, m.paths()[0], probe, o);
    ASSERT_GT(probe.calls, 20);
    for (int w : probe.sizes) EXPECT_EQ(w, size);
    EXPECT_EQ(probe.differs, 0);             // the current scan is the newest memory
    EXPECT_GT(probe.more, probe.calls / 2);  // and the memory knows more than it
  }
}

// Counts what an episode reports.
struct CountingObserver : EpisodeObserver {
  int starts = 0, scans = 0, fused = 0, imaginations = 0, plans = 0, cycles = 0, ends = 0,
      under = 0, local_poses = 0;
  double last_t = -1.0;
  bool ordered = true;
  void OnStart(const world::Map&, const Grid8&) override { ++starts; }
  void OnScan(double t, const sensing::Scan&) override {
    ++scans;
    Time(t);
  }
  void OnFused(double, const mapping::FusedMap&) override { ++fused; }
  void OnImagination(double t, const imagination::ImaginationWindow& w) override {
    ++imaginations;
    Time(t);
    EXPECT_EQ(w.occupied.width(), 60);
  }
  void OnGlobalPlan(double t, const std::vector<Point2>& path, bool) override {
    ++plans;
    Time(t);
    EXPECT_FALSE(path.empty());
  }
  void OnCycle(double t, const Cycle& c) override {
    ++cycles;
    Time(t);
    under += c.under_object;
    local_poses += static_cast<int>(c.local_plan.size());
  }
  void OnEnd(double, EndReason, const Pose2&) override { ++ends; }
  void Time(double t) {
    ordered = ordered && t >= last_t;
    last_t = t;
  }
};

// The registry stacks the episode's layers bottom to top, each built from the episode's options:
// the imagination is a lethal slice of the fused map, or the graded layer with the model's margin.
TEST(CostmapLayers, TheRegistryBuildsTheEpisodesLayersInOrder) {
  std::vector<std::string> names;
  for (const CostmapLayerEntry& e : CostmapLayerRegistry()) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"walls", "laser", "imagination", "keep_out"}));
  EXPECT_EQ(CostmapLayerRegistry().back().mode, mapping::LayerMode::kOff);
  const Grid8 walls(10, 10, 0.05, Point2(0, 0), 0);
  const mapping::FusedMap fused;
  EpisodeOptions o;
  const LayerContext lethal{walls, fused, o, 0.25};
  for (const CostmapLayerEntry& e : CostmapLayerRegistry()) {
    const auto layer = e.make(lethal);
    EXPECT_EQ(layer->name(), e.name);
    if (layer->name() == std::string("imagination")) {
      EXPECT_NE(dynamic_cast<const mapping::FusedLayer*>(layer.get()), nullptr);
    }
  }
  o.imagination_cost = ImaginationCost::kGraded;
  const LayerContext graded{walls, fused, o, 0.25};
  const auto layer = CostmapLayerRegistry()[2].make(graded);
  EXPECT_NE(dynamic_cast<const mapping::ImaginationCostLayer*>(layer.get()), nullptr);
}

// An observer sees every scan, imagination, plan and cycle, and changes nothing.
TEST(Episode, AnObserverSeesEveryStepAndChangesNothing) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 60.0;
  const auto agent = imagination::MakeAgent("oracle", {}, "");
  const EpisodeResult plain = RunEpisode(m, m.paths()[0], *agent, o);
  Episode episode(m, m.paths()[0], *agent, o);
  CountingObserver seen;
  episode.AddObserver(&seen);
  while (episode.Step()) {
  }
  const EpisodeResult r = episode.Finish();
  EXPECT_EQ(r.path_length, plain.path_length);
  EXPECT_EQ(r.duration, plain.duration);
  ASSERT_TRUE(r.success);
  const int cycles = static_cast<int>(r.trajectory.size()) - 1;  // the goal adds a last sample
  EXPECT_EQ(seen.starts, 1);
  EXPECT_EQ(seen.ends, 1);
  EXPECT_EQ(seen.cycles, cycles);
  EXPECT_EQ(seen.scans, (cycles + 1) / 2);  // 5 Hz scans at 10 Hz control
  EXPECT_EQ(seen.imaginations, r.imaginations);
  EXPECT_EQ(seen.fused, seen.scans + seen.imaginations);
  EXPECT_GE(seen.plans, 1);
  EXPECT_LE(seen.plans, r.replans);
  EXPECT_GT(seen.local_poses, cycles);  // the band's poses ahead
  EXPECT_EQ(seen.under, 0);             // oracle goes around the table
  EXPECT_TRUE(seen.ordered);
}

// A local planner that steers straight at its target and fails on the cycles [fail_from,
// fail_to): what the episode's supervisor does with a planner that fails.
class FailingPlanner : public planning::LocalPlanner {
 public:
  FailingPlanner(int fail_from, int fail_to, int* calls, int* resets)
      : from_(fail_from), to_(fail_to), calls_(calls), resets_(resets) {}
  void SetCostmap(const GridF&) override {}
  planning::VelocityCommand Compute(const Pose2& pose, const Pose2& target,
                                    const std::vector<Point2>&) override {
    const int k = (*calls_)++;
    if (k >= from_ && k < to_) return {0.0, 0.0, false};
    const double heading =
        NormalizeAngle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.theta);
    return {0.15, std::clamp(2.0 * heading, -1.0, 1.0), true};
  }
  void Reset() override { ++*resets_; }

 private:
  int from_, to_;
  int* calls_;
  int* resets_;
};

TEST(Episode, AFailingLocalPlannerStartsARecoveryAndTheEpisodeGoesOn) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 120.0;
  const auto none = imagination::MakeAgent("none", {}, "");
  int calls = 0, resets = 0;
  Episode e(m, m.paths()[0], *none, o, std::make_unique<FailingPlanner>(20, 23, &calls, &resets));
  while (e.Step()) {
  }
  const EpisodeResult r = e.Finish();
  EXPECT_GT(calls, 23);  // the episode drove with the planner it was given
  EXPECT_TRUE(r.success) << EndReasonName(r.reason);
  EXPECT_EQ(r.recoveries, 1);  // one failure, one recovery (the next failures fall inside it)
  EXPECT_GE(resets, 1);        // the recovery resets the planner and asks for a new plan
  // The command of the failing cycle is a turn in place, not the planner's output.
  ASSERT_GT(r.trajectory.size(), 21u);
  int turning = 0;
  for (size_t k = 20; k < 30 && k < r.trajectory.size(); ++k)
    turning += r.trajectory[k].v == 0.0 && r.trajectory[k].w != 0.0;
  EXPECT_GE(turning, 5);
  // Without failures: no recovery.
  calls = resets = 0;
  const EpisodeResult clean = [&] {
    Episode ok(m, m.paths()[0], *none, o, std::make_unique<FailingPlanner>(0, 0, &calls, &resets));
    while (ok.Step()) {
    }
    return ok.Finish();
  }();
  EXPECT_TRUE(clean.success);
  EXPECT_EQ(clean.recoveries, 0);
}

// A goal behind the robot: the band that turns within its limits (band.turn_in_place) reaches
// it with no recovery; the band before asks for recoveries there (its first segment reverses).
TEST(Episode, AGoalBehindTheRobotIsReachedWithNoRecovery) {
  const world::Map room = TableRoom();
  const world::MapPath behind{"behind", {2.2, 0.6, 0.0}, {{0.8, 0.6}}};
  const world::Map m = world::Map::FromParts("behind_room", room.extent(), room.walls(),
                                             room.catalog(), {}, {behind});
  EpisodeOptions o;
  o.timeout = 60.0;
  o.start_jitter_deg = 0.0;
  o.local.band.turn_in_place = true;
  const auto none = imagination::MakeAgent("none", {}, "");
  const EpisodeResult r = RunEpisode(m, m.paths()[0], *none, o);
  EXPECT_TRUE(r.success) << EndReasonName(r.reason);
  EXPECT_EQ(r.recoveries, 0);
  EXPECT_LT(r.duration, 15.0);
  o.local.band.turn_in_place = false;
  EXPECT_GE(RunEpisode(m, m.paths()[0], *none, o).recoveries, 1);
}

// A wedged robot (a local planner that never finds a motion) ends stuck within the recovery
// limit: max_recoveries per goal, the reason as a stuck event, each behaviour bounded; without a
// limit it recovers until the progress timeout.
TEST(Episode, AWedgedRobotEndsStuckWithinTheRecoveryLimit) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 300.0;
  o.supervisor.recovery_behaviours = RecoveryBehaviours::kSpinBackupWait;
  o.supervisor.max_recoveries = 5;
  const auto none = imagination::MakeAgent("none", {}, "");
  struct Events : EpisodeObserver {
    std::vector<std::pair<EpisodeEvent, std::string>> seen;
    void OnEvent(double, EpisodeEvent e, const std::string& detail) override {
      seen.emplace_back(e, detail);
    }
  } events;
  int calls = 0, resets = 0;
  Episode e(m, m.paths()[0], *none, o,
            std::make_unique<FailingPlanner>(0, 1 << 30, &calls, &resets));
  e.AddObserver(&events);
  while (e.Step()) {
  }
  const EpisodeResult r = e.Finish();
  EXPECT_EQ(r.reason, EndReason::kStuck);
  EXPECT_EQ(r.recoveries, 5);
  EXPECT_LE(r.duration, 5 * 1.0 + 1.0);  // spin 1 s, wait 1 s (no reversing), each bounded
  ASSERT_FALSE(events.seen.empty());
  EXPECT_EQ(events.seen.back().first, EpisodeEvent::kStuck);
  EXPECT_NE(events.seen.back().second.find("max_recoveries 5"), std::string::npos)
      << events.seen.back().second;
  std::vector<std::string> behaviours;
  for (const auto& [kind, detail] : events.seen)
    if (kind == EpisodeEvent::kRecovery) behaviours.push_back(detail);
  ASSERT_EQ(behaviours.size(), 5u);
  EXPECT_EQ(behaviours[0], "spin: infeasible");
  EXPECT_EQ(behaviours[1], "wait: infeasible");  // the robot may not reverse: no back-up
  EXPECT_EQ(behaviours[2], "wait: infeasible");
  EXPECT_EQ(behaviours[3], "spin: infeasible");
  // The episode's own limit.
  o.supervisor.max_recoveries = 0;
  o.supervisor.max_episode_recoveries = 3;
  calls = resets = 0;
  Episode capped(m, m.paths()[0], *none, o,
                 std::make_unique<FailingPlanner>(0, 1 << 30, &calls, &resets));
  while (capped.Step()) {
  }
  EXPECT_EQ(capped.Finish().recoveries, 3);
  // Unbounded: it recovers again and again until the progress timeout (60 s) ends it stuck.
  o.supervisor.max_episode_recoveries = 0;
  o.supervisor.recovery_behaviours = RecoveryBehaviours::kSpin;
  calls = resets = 0;
  Episode unbounded(m, m.paths()[0], *none, o,
                    std::make_unique<FailingPlanner>(0, 1 << 30, &calls, &resets));
  while (unbounded.Step()) {
  }
  const EpisodeResult u = unbounded.Finish();
  EXPECT_EQ(u.reason, EndReason::kStuck);
  EXPECT_GT(u.recoveries, 20);
}

// The DWA local planner drives the table room as the band does: every goal, no collision.
TEST(Episode, DwaAndDijkstraDriveTheRoom) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 120.0;
  o.local_planner = "dwa";
  o.global_planner = "dijkstra";
  const EpisodeResult r = RunEpisode(m, m.paths()[0], *imagination::MakeAgent("oracle", {}, ""), o);
  EXPECT_TRUE(r.success) << EndReasonName(r.reason);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.time_under_objects, 0.0);
}

TEST(Episode, UnreachableGoalEndsWithNoPath) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  // A wall splits the room; the goal lies behind it.
  std::vector<world::Shape> walls = {world::Shape::Box(-1, -1, 8, 0),
                                     world::Shape::Box(-1, 4, 8, 5), world::Shape::Box(-1, 0, 0, 4),
                                     world::Shape::Box(7, 0, 8, 4),
                                     world::Shape::Box(3.4, 0, 3.6, 4)};
  world::MapPath path{"p1", {1.0, 2.0, 0.0}, {{6.0, 2.0}}};
  const world::Map m = world::Map::FromParts("split", {{0, 0}, {7, 4}}, walls, cat, {}, {path});
  EpisodeOptions o;
  o.timeout = 60.0;
  o.no_path_timeout = 5.0;
  const EpisodeResult r = RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, EndReason::kNoPath);
  EXPECT_EQ(r.collisions, 0);
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

TEST(Episode, ProfileCountsEveryCycleAndTimesTheStages) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 30.0;
  const auto agent = imagination::MakeAgent("oracle", {}, "");
  Episode e(m, m.paths()[0], *agent, o);
  long steps = 0;
  while (e.Step()) ++steps;
  const StageProfile& p = e.profile();
  EXPECT_GE(p.cycles, steps - 1);
  EXPECT_LE(p.cycles, steps + 1);
  for (const int s : {StageProfile::kSense, StageProfile::kFuse, StageProfile::kImagine,
                      StageProfile::kPlan, StageProfile::kLocal, StageProfile::kStep})
    EXPECT_GT(p.ms[s], 0.0) << StageProfile::Name(s);
  EXPECT_STREQ(StageProfile::Name(StageProfile::kLocal), "local");
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

// A 1.6 m wide corridor blocked by a table5 across it: its legs leave a 1 m gap between them, so
// the only way to the goal is under the top, which the oracle imagines.
world::Map BlockedCorridor() {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  std::vector<world::Shape> walls = {
      world::Shape::Box(-1, -1, 9, 0), world::Shape::Box(-1, 1.6, 9, 2.6),
      world::Shape::Box(-1, 0, 0, 1.6), world::Shape::Box(8, 0, 9, 1.6)};
  world::MapPath path{"p1", {1.0, 0.8, 0.0}, {{7.0, 0.8}}};
  return world::Map::FromParts("blocked", {{0, 0}, {8, 1.6}}, walls, cat,
                               {{"table5", {4.0, 0.8, 0.0}}}, {path});
}

TEST(Episode, AForcedFallbackIsCountedInTimeAndPlans) {
  const world::Map m = BlockedCorridor();
  EpisodeOptions o;
  o.timeout = 120.0;
  const EpisodeResult r = RunEpisode(m, m.paths()[0], *imagination::MakeAgent("oracle", {}, ""), o);
  EXPECT_TRUE(r.success) << EndReasonName(r.reason);
  EXPECT_GT(r.fallback_plans, 0);
  EXPECT_GT(r.fallback_time, 0.0);
  EXPECT_LE(r.fallback_time, r.duration);
  EXPECT_GT(r.time_under_objects, 0.0);  // the fallback is why it drove under the table
  EXPECT_EQ(r.shortest_path, 0.0);       // no way keeps clear of the top
  EXPECT_EQ(r.spl, 0.0);
  // Without imagination nothing falls back.
  const EpisodeResult none =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_EQ(none.fallback_plans, 0);
  EXPECT_EQ(none.fallback_time, 0.0);
}

// The table room with the goal 8 cm from the table's top, inside the inscribed band the costmap
// draws around the top the oracle imagines: the goal's cell is blocked.
TEST(Episode, AGoalInsideTheImaginationFallsBackUnlessThePlanMayEndNearIt) {
  const world::Map m = TableRoom({4.38, 2.0});  // the top spans x 2.7 .. 4.3
  EpisodeOptions o;
  o.timeout = 120.0;
  const auto oracle = imagination::MakeAgent("oracle", {}, "");
  struct Fallbacks : EpisodeObserver {
    std::vector<std::string> why;
    void OnEvent(double, EpisodeEvent e, const std::string& detail) override {
      if (e == EpisodeEvent::kFallback) why.push_back(detail);
    }
  } fallbacks;
  Episode strict_episode(m, m.paths()[0], *oracle, o);
  strict_episode.AddObserver(&fallbacks);
  while (strict_episode.Step()) {
  }
  const EpisodeResult strict = strict_episode.Finish();
  EXPECT_GT(strict.fallback_plans, 0);
  ASSERT_EQ(fallbacks.why.size(), static_cast<size_t>(strict.fallback_plans));
  for (const std::string& w : fallbacks.why) EXPECT_EQ(w, "goal_blocked");
  o.astar.goal_tolerance = 0.15;
  const EpisodeResult near = RunEpisode(m, m.paths()[0], *oracle, o);
  EXPECT_TRUE(near.success) << EndReasonName(near.reason);
  EXPECT_EQ(near.fallback_plans, 0);
  EXPECT_EQ(near.fallback_time, 0.0);
}

TEST(Episode, TheSeedJittersTheStartWithinItsBounds) {
  const world::Map m = TableRoom();
  const world::MapPath& p = m.paths()[0];
  EpisodeOptions o;
  std::set<std::pair<double, double>> starts;
  for (unsigned long long seed = 1; seed <= 20; ++seed) {
    o.seed = seed;
    const Pose2 s = JitteredStart(m, p, o);
    EXPECT_LE(std::abs(s.x - p.start.x), o.start_jitter_xy);
    EXPECT_LE(std::abs(s.y - p.start.y), o.start_jitter_xy);
    EXPECT_LE(std::abs(NormalizeAngle(s.theta - p.start.theta)), o.start_jitter_deg * M_PI / 180);
    starts.insert({s.x, s.y});
    const Pose2 again = JitteredStart(m, p, o);
    EXPECT_EQ(again.x, s.x);
    EXPECT_EQ(again.theta, s.theta);
  }
  EXPECT_EQ(starts.size(), 20u);
  o.start_jitter_xy = 0.0;
  o.start_jitter_deg = 0.0;
  const Pose2 exact = JitteredStart(m, p, o);
  EXPECT_EQ(exact.x, p.start.x);
  EXPECT_EQ(exact.theta, p.start.theta);
  // The episode starts there, and the shortest path is the A* way around the table.
  o.seed = 3;
  o.start_jitter_xy = 0.05;
  o.timeout = 1.0;
  const EpisodeResult r = RunEpisode(m, p, *imagination::MakeAgent("oracle", {}, ""), o);
  EXPECT_EQ(r.start.x, JitteredStart(m, p, o).x);
  EXPECT_GT(r.shortest_path, 5.0);  // longer than the straight 5 m through the table
  EXPECT_LT(r.shortest_path, 7.5);
  o.start_jitter_xy = 1.5;
  EXPECT_THROW(o.Validate(), ValidationError);
}

}  // namespace
}  // namespace imaginav::sim
