#include "sim/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "mapping/costmap.h"
#include "sensing/egocentric.h"
#include "sim/costmap_layers.h"
#include "world/raster.h"

namespace imaginav::sim {

namespace {

// The point `ahead` metres along the path from its point nearest to `p`, and the direction there.
Pose2 LookAhead(const std::vector<Point2>& path, const Point2& p, double ahead) {
  double run = 0.0;
  size_t j = NearestIndex(path, p);
  while (j + 1 < path.size() && run < ahead) {
    run += (path[j + 1] - path[j]).norm();
    ++j;
  }
  const Point2& a = path[j > 0 ? j - 1 : 0];
  const Point2& b = path[j];
  const double th = (b - a).norm() > 1e-9 ? std::atan2(b.y() - a.y(), b.x() - a.x()) : 0.0;
  return {b.x(), b.y(), th};
}

// The walls, known in advance like a static map, on the fused map's lattice.
Grid8 WallGrid(const world::Map& map, double resolution) {
  Grid8 walls = world::MapGrid(map, resolution);
  world::RasteriseLayer(map, world::Layer::kWalls, walls, 1);
  return walls;
}

// Everything a scan or an imagination window can reach, for the fused map's dense mirror.
Box2 Reach(const world::Map& map, const sensing::LaserOptions& laser) {
  Box2 reach = map.extent();
  const double grow = std::max(laser.range_max, 0.05 * sensing::kObservedSize) + 0.5;
  reach.min -= Point2::Constant(grow);
  reach.max += Point2::Constant(grow);
  return reach;
}

// Adds the time from its construction to its end to one stage of a profile.
class StageTimer {
 public:
  StageTimer(StageProfile& p, int stage)
      : p_(p), stage_(stage), t0_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    p_.ms[stage_] +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count();
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageProfile& p_;
  int stage_;
  std::chrono::steady_clock::time_point t0_;
};

double Millis(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

void CheckEpisodeStart(const world::Map& map, const world::MapPath& path,
                       const EpisodeOptions& options) {
  // The fused map's dense mirror covers the map and the laser's reach around it (16 bytes a
  // cell): its size is checked here, before anything is allocated, against a declared limit.
  const EpisodeOptions resolved = options.Resolve();
  const Box2 reach = Reach(map, resolved.laser);
  const double res = resolved.fused.resolution;
  const double cells = std::ceil((reach.max.x() - reach.min.x()) / res + 1) *
                       std::ceil((reach.max.y() - reach.min.y()) / res + 1);
  if (!(cells <= kMaxFusedCells)) {
    char what[160];
    std::snprintf(what, sizeof what, "%.3g cells (%.0f x %.0f m at %.3g m)", cells,
                  reach.max.x() - reach.min.x(), reach.max.y() - reach.min.y(), res);
    throw ValidationError(
        "episode options", "laser.range_max / fused.resolution",
        FormatValue(resolved.laser.range_max) + " m / " + FormatValue(res) + " m",
        std::string("the fused map over the map and the laser's reach would hold ") + what +
            ", above the limit of " + std::to_string(static_cast<long long>(kMaxFusedCells)) +
            " cells (256 MiB): lower laser.range_max or raise fused.resolution");
  }
  map.CheckStart(path.start, options.Resolve().robot.radius,
                 "paths[" + path.name + "].start (robot.radius " +
                     FormatValue(options.Resolve().robot.radius) + " m)");
}

Pose2 JitteredStart(const world::Map& map, const world::MapPath& path,
                    const EpisodeOptions& options) {
  const Pose2& start = path.start;
  if (options.start_jitter_xy <= 0.0 && options.start_jitter_deg <= 0.0) return start;
  std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ULL + 0x6A09E667F3BCC909ULL);
  std::uniform_real_distribution<double> xy(-options.start_jitter_xy, options.start_jitter_xy);
  const double th_max = options.start_jitter_deg * M_PI / 180.0;
  std::uniform_real_distribution<double> th(-th_max, th_max);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const double dx = xy(rng), dy = xy(rng), dth = th(rng);
    const Pose2 p{start.x + dx, start.y + dy, NormalizeAngle(start.theta + dth)};
    if (map.StartProblem(p.position(), options.robot.radius).empty()) return p;
  }
  return start;
}

double ShortestPathLength(const world::Map& map, const Point2& start,
                          const std::vector<Point2>& goals, const EpisodeOptions& options) {
  Grid8 obstacles = world::MapGrid(map, options.fused.resolution);
  world::RasteriseLayer(map, world::Layer::kWalls, obstacles, 1);
  world::RasteriseLayer(map, world::Layer::kFootprints, obstacles, 1);
  Grid8 costs = mapping::Inflate(obstacles, options.GlobalCostmap());
  planning::AStarOptions shortest = options.astar;
  shortest.cost_weight = 0.0;
  double length = 0.0;
  Point2 from = start;
  for (const Point2& goal : goals) {
    Grid8 leg = costs;
    const Eigen::Vector2i rc = leg.WorldToCell(from);
    if (leg.InBounds(rc.x(), rc.y())) leg.at(rc.x(), rc.y()) = 0;  // as the planner does
    const planning::Plan plan = planning::PlanPath(leg, from, goal, shortest);
    if (plan.status != planning::PlanStatus::kOk) return 0.0;
    for (size_t i = 1; i < plan.path.size(); ++i)
      length += (plan.path[i] - plan.path[i - 1]).norm();
    from = goal;
  }
  return length;
}

Episode::Episode(const world::Map& map, const world::MapPath& path, const imagination::Agent& agent,
                 const EpisodeOptions& options,
                 std::unique_ptr<planning::LocalPlanner> local_planner)
    : map_(map),
      path_(path),
      agent_(agent),
      o_((options.Validate(), CheckEpisodeStart(map, path, options), options.Resolve())),
      start_(JitteredStart(map, path, o_)),
      laser_(map, o_.laser),
      rng_(o_.seed),
      fused_(o_.fused),
      observation_(agent.observation()),
      robot_(start_, o_.robot),
      supervisor_(o_.supervisor, o_.robot, o_.control_rate),
      dt_(1.0 / o_.control_rate),
      scan_every_(std::max(1, static_cast<int>(std::lround(o_.control_rate / o_.scan_rate)))),
      imagine_every_(
          std::max(1L, static_cast<long>(std::lround(o_.scan_rate / o_.imagination_rate)))) {
  fused_.SetExtent(Reach(map, o_.laser));
  using mapping::LayerMode;
  const planning::GlobalPlanningOptions planning = o_.GlobalPlanning();
  const Grid8 walls = WallGrid(map, planning.resolution);
  costmap_ = std::make_unique<mapping::LayeredCostmap>(walls, planning.costmap);
  // The layers of the registry, bottom to top; the truth margin a model declares (its
  // metadata's truth) goes to a graded imagination, which does not count it a second time.
  const imagination::Imaginer* model = agent.model();
  const LayerContext context{walls, fused_, o_, model ? model->info().TruthMargin() : 0.0};
  for (const CostmapLayerEntry& entry : CostmapLayerRegistry()) {
    mapping::CostmapLayer& layer = costmap_->Add(entry.make(context), entry.mode);
    if (layer.name() == kWallsLayer) walls_ = dynamic_cast<const mapping::GridLayer*>(&layer);
    if (layer.name() == kKeepOutLayer) keep_out_ = dynamic_cast<mapping::KeepOutLayer*>(&layer);
  }
  IMAGINAV_CHECK(walls_ && keep_out_, "the registry holds the walls and keep-out layers");
  graded_imagination_ =
      o_.imagination_cost == ImaginationCost::kGraded && o_.local.band.w_graded > 0.0;
  global_planner_ = planning.MakePlanner();
  local_ = local_planner
               ? std::move(local_planner)
               : planning::MakeLocalPlanner(
                     planning::ParseLocalPlanner(o_.local_planner, "local_planner"), o_.local);
  global_ = walls_->cells();
  if (observation_.spec().kind == sensing::ObservationKind::kMemory) {
    // The drift's own generator: the laser noise and the start do not change with it.
    std::mt19937_64 drift_rng(o_.seed ^ 0x6f646f6d65747279ULL);
    drift_ = std::make_unique<sensing::OdometryDrift>(o_.pose_noise, start_, drift_rng);
  }
  res_.min_clearance = map.ObstacleDistance(robot_.pose().position()) - o_.robot.radius;
  clearance_ = res_.min_clearance;
  under_ = UnderObject(map, robot_.pose().position(), o_.robot.radius);
}

Episode::~Episode() = default;

void Episode::AddObserver(EpisodeObserver* observer) {
  IMAGINAV_CHECK(cycle_ == 0, "an observer is added before the first cycle");
  if (!observer) return;
  observers_.push_back(observer);
  observer->OnStart(map_, walls_->cells());
}

const char* EpisodeEventName(EpisodeEvent e) {
  switch (e) {
    case EpisodeEvent::kGoal:
      return "goal";
    case EpisodeEvent::kFallback:
      return "fallback";
    case EpisodeEvent::kKeepOut:
      return "keep_out";
    case EpisodeEvent::kRecovery:
      return "recovery";
    case EpisodeEvent::kSafety:
      return "safety";
    case EpisodeEvent::kNoPath:
      return "no_path";
    case EpisodeEvent::kStuck:
      return "stuck";
  }
  return "?";
}

void Episode::Event(double t, EpisodeEvent e, const std::string& detail) {
  Notify([&](EpisodeObserver& o) { o.OnEvent(t, e, detail); });
}

const char* StageProfile::Name(int stage) {
  static const char* const kNames[kStages] = {"sense",   "fuse",  "imagine", "plan",
                                              "costmap", "local", "safety",  "step"};
  return stage >= 0 && stage < kStages ? kNames[stage] : "?";
}

bool Episode::Step() {
  if (ended_) return false;
  const long cycle = cycle_++;
  if (!(static_cast<double>(cycle) * dt_ < o_.timeout)) return End(EndReason::kTimeout, o_.timeout);
  // Simulated time is cycle * dt, so durations do not accumulate rounding.
  const double t = static_cast<double>(cycle) / o_.control_rate;
  const auto t0 = std::chrono::steady_clock::now();
  double before[StageProfile::kStages];
  std::copy(std::begin(profile_.ms), std::end(profile_.ms), before);
  const Pose2 pose = robot_.pose();
  if (ReachedGoal(t)) return !ended_;  // a goal switch takes its cycle
  if (!CheckProgress(t, pose)) return false;
  if (cycle % scan_every_ == 0) Sense(t, pose);
  if ((t - last_plan_ >= o_.replan_period || plan_.status != planning::PlanStatus::kOk) &&
      !PlanGlobal(t, pose))
    return false;
  const planning::VelocityCommand c =
      plan_.status == planning::PlanStatus::kOk ? Control(t, pose) : planning::VelocityCommand{};
  if (const std::string why = supervisor_.Exhausted(); !why.empty()) {
    Event(t, EpisodeEvent::kStuck, why);
    Sample(t, 0.0, 0.0);
    return End(EndReason::kStuck, t);
  }
  if (soft_imagination_ && plan_.status == planning::PlanStatus::kOk) res_.fallback_time += dt_;
  Sample(t, c.v, c.w);
  if (!observers_.empty()) {
    Cycle record = Cycle::Sample(t, pose, c.v, c.w, under_, clearance_);
    record.odom = drift_ ? drift_->believed() : pose;
    record.robot_v = robot_.v();
    record.robot_w = robot_.w();
    for (int st = 0; st < StageProfile::kStep; ++st)
      record.stage_ms[static_cast<size_t>(st)] = profile_.ms[st] - before[st];
    record.local_plan = local_->LocalPlan();
    Notify([&](EpisodeObserver& o) { o.OnCycle(t, record); });
  }
  compute_ms_.push_back(Millis(t0));
  ++profile_.cycles;
  if (Move(c.v, c.w)) {
    ++res_.collisions;
    return End(EndReason::kCollision, t + dt_);
  }
  return true;
}

bool Episode::End(EndReason reason, double duration) {
  ended_ = true;
  Notify([&](EpisodeObserver& o) { o.OnEnd(duration, reason, robot_.pose()); });
  res_.reason = reason;
  res_.success = reason == EndReason::kGoalReached;
  res_.duration = duration;
  return false;
}

void Episode::Sample(double t, double v, double w) {
  res_.trajectory.push_back(Cycle::Sample(t, robot_.pose(), v, w, under_, clearance_));
}

bool Episode::ReachedGoal(double t) {
  if ((robot_.pose().position() - path_.goals[goal_]).norm() >= o_.goal_tolerance) return false;
  ++res_.goals_reached;
  Event(t, EpisodeEvent::kGoal, std::to_string(goal_ + 1));
  if (++goal_ == path_.goals.size()) {
    Sample(t, 0.0, 0.0);
    End(EndReason::kGoalReached, t);
    return true;
  }
  local_->Reset();
  last_plan_ = -HUGE_VAL;
  supervisor_.NewGoal();
  return true;
}

bool Episode::CheckProgress(double t, const Pose2& pose) {
  const double goal_dist = (pose.position() - path_.goals[goal_]).norm();
  switch (supervisor_.progress().Check(t, goal_dist, plan_.status == planning::PlanStatus::kOk)) {
    case ProgressMonitor::Verdict::kKeepOut: {
      // Stalled: the way ahead is too tight for the band. Plan around the gap ahead of the robot.
      const double r = o_.supervisor.avoid_radius;
      const Point2 centre = LookAhead(plan_.path, pose.position(), r + 0.25).position();
      keep_out_->Add(centre, r);
      if (!observers_.empty()) {
        char where[64];
        std::snprintf(where, sizeof where, "(%.2f, %.2f) r %.2f m", centre.x(), centre.y(), r);
        Event(t, EpisodeEvent::kKeepOut, where);
      }
      last_plan_ = -HUGE_VAL;
      local_->Reset();
      return true;
    }
    case ProgressMonitor::Verdict::kStuck: {
      char why[96];
      std::snprintf(why, sizeof why, "no 0.1 m of progress for %g s (progress_timeout)",
                    o_.supervisor.progress_timeout);
      Event(t, EpisodeEvent::kStuck, why);
      Sample(t, 0.0, 0.0);
      return End(EndReason::kStuck, t);
    }
    default:
      return true;
  }
}

void Episode::Sense(double t, const Pose2& pose) {
  std::optional<StageTimer> timer(std::in_place, profile_, StageProfile::kSense);
  const sensing::Scan scan = laser_.Cast(pose, &rng_);
  std::vector<Point2> hits, clear;
  sensing::ScanPoints(scan, &hits, &clear);
  timer.emplace(profile_, StageProfile::kFuse);
  fused_.InsertScan(pose.position(), hits, clear);
  supervisor_.AddScan(pose.position(), hits);
  Notify([&](EpisodeObserver& o) {
    o.OnScan(t, scan);
    o.OnFused(t, fused_);
  });
  Pose2 believed = pose;
  if (drift_) {
    timer.emplace(profile_, StageProfile::kImagine);
    believed = drift_->Update(pose);
    observation_.Add(scan, t, believed);
  }
  if (agent_.imagines() && scans_++ % imagine_every_ == 0) {
    timer.emplace(profile_, StageProfile::kImagine);
    ++res_.imaginations;
    const Grid8 obs = observation_.Observe(scan, pose, believed, t);
    const imagination::ImaginationWindow w = agent_.Imagine({&map_, pose, &scan, &obs});
    timer.emplace(profile_, StageProfile::kFuse);
    fused_.InsertImagination(w.occupied, w.mask);
    Notify([&](EpisodeObserver& o) {
      o.OnImagination(t, w);
      o.OnFused(t, fused_);
    });
  }
}

bool Episode::PlanGlobal(double t, const Pose2& pose) {
  const StageTimer timer(profile_, StageProfile::kPlan);
  using mapping::LayerMode;
  const Point2 goal = path_.goals[goal_];
  const Eigen::Vector2i rc = costmap_->lattice().WorldToCell(pose.position());
  // Plans on the global costmap of the layers' modes. The robot's own cell is never blocked for
  // planning (it may sit near an obstacle).
  auto plan_with = [&](LayerMode imagination, LayerMode keep_out) {
    costmap_->SetMode(kImaginationLayer, imagination);
    costmap_->SetMode(kKeepOutLayer, keep_out);
    Grid8 costs = costmap_->Global();
    if (costs.InBounds(rc.x(), rc.y())) costs.at(rc.x(), rc.y()) = 0;
    return std::make_pair(global_planner_->MakePlan(costs, pose.position(), goal),
                          std::move(costs));
  };
  auto use = [&](std::pair<planning::Plan, Grid8> attempt) {
    plan_ = std::move(attempt.first);
    global_ = std::move(attempt.second);
  };
  // Around the keep-out zones while the supervisor has set any for this goal; when that fails
  // they are cleared (the only way on).
  const bool keep_out = supervisor_.progress().keepouts_this_goal() > 0;
  if (keep_out) {
    use(plan_with(LayerMode::kLethal, LayerMode::kLethal));
    if (plan_.status != planning::PlanStatus::kOk) keep_out_->Clear();
  }
  if (!keep_out || plan_.status != planning::PlanStatus::kOk)
    use(plan_with(LayerMode::kLethal, LayerMode::kOff));
  soft_imagination_ = false;
  const planning::PlanStatus avoiding = plan_.status;
  if (plan_.status != planning::PlanStatus::kOk &&
      plan_.status != planning::PlanStatus::kOutOfMap && agent_.imagines()) {
    // No way around the imagination: plan on the laser's evidence, with imagined cells at the
    // highest non-blocking cost, so the robot crosses as little imagination as it must. The local
    // window then sees no imagination either.
    auto fallback = plan_with(LayerMode::kSoft, LayerMode::kOff);
    if (fallback.first.status == planning::PlanStatus::kOk) {
      use(std::move(fallback));
      soft_imagination_ = true;
      ++res_.fallback_plans;
    } else {
      costmap_->SetMode(kImaginationLayer, LayerMode::kLethal);
    }
  }
  last_plan_ = t;
  ++res_.replans;
  if (plan_.status == planning::PlanStatus::kOk) {
    Notify([&](EpisodeObserver& o) { o.OnGlobalPlan(t, plan_.path, soft_imagination_); });
    if (soft_imagination_) Event(t, EpisodeEvent::kFallback, planning::StatusName(avoiding));
  } else if (no_path_since_ < 0) {
    Event(t, EpisodeEvent::kNoPath, planning::StatusName(plan_.status));
  }
  if (plan_.status == planning::PlanStatus::kOk) {
    no_path_since_ = -1.0;
    return true;
  }
  if (no_path_since_ < 0) no_path_since_ = t;
  return t - no_path_since_ > o_.no_path_timeout ? End(EndReason::kNoPath, t) : true;
}

planning::VelocityCommand Episode::Control(double t, const Pose2& pose) {
  std::optional<StageTimer> timer(std::in_place, profile_, StageProfile::kCostmap);
  const GridF dist = costmap_->LocalDistance(pose.position(), o_.local_size);
  timer.emplace(profile_, StageProfile::kLocal);
  local_->SetCostmap(dist);
  if (graded_imagination_) {
    // The band weighs the graded imagination as the global plan does (none on a fallback plan:
    // an empty window clears it).
    local_->SetGradedCost(
        soft_imagination_ ? GridF() : costmap_->LocalGraded(pose.position(), o_.local_size));
  }
  local_->SetVelocity(robot_.v(), robot_.w());
  for (const Point2& p : plan_.path) {
    const Eigen::Vector2i c = dist.WorldToCell(p);
    if (dist.InBounds(c.x(), c.y()) && dist.at(c.x(), c.y()) < o_.costmap.inscribed_radius) {
      last_plan_ = -HUGE_VAL;  // blocked: replan next cycle
      break;
    }
  }
  const Pose2 target = LookAhead(plan_.path, pose.position(), o_.lookahead);
  const planning::VelocityCommand local = local_->Compute(pose, target, plan_.path);
  timer.emplace(profile_, StageProfile::kSafety);
  const int recoveries = supervisor_.recoveries(), stops = supervisor_.safety_stops();
  const Supervisor::Supervision s = supervisor_.Supervise(pose, target, local);
  if (supervisor_.recoveries() > recoveries)
    Event(t, EpisodeEvent::kRecovery,
          std::string(Recovery::Name(supervisor_.behaviour())) + ": " + (s.cause ? s.cause : "?"));
  if (supervisor_.safety_stops() > stops) Event(t, EpisodeEvent::kSafety);
  if (s.replan) {
    last_plan_ = -HUGE_VAL;
    local_->Reset();
  }
  return s.command;
}

bool Episode::Move(double v, double w) {
  const StageTimer timer(profile_, StageProfile::kStep);
  for (int s = 0; s < o_.substeps; ++s) {
    const Point2 before = robot_.pose().position();
    robot_.Step(v, w, dt_ / o_.substeps);
    const Point2 now = robot_.pose().position();
    res_.path_length += (now - before).norm();
    clearance_ = map_.ObstacleDistance(now) - o_.robot.radius;
    under_ = UnderObject(map_, now, o_.robot.radius);
    res_.min_clearance = std::min(res_.min_clearance, clearance_);
    if (under_) res_.time_under_objects += dt_ / o_.substeps;
    if (clearance_ < 0.0) return true;
  }
  return false;
}

EpisodeResult Episode::Finish() {
  EpisodeResult r = std::move(res_);
  r.global_costmap = global_;
  r.global_path = plan_.path;
  r.imagination = costmap_->Cells(kImaginationLayer);
  r.recoveries = supervisor_.recoveries();
  r.keepouts = supervisor_.progress().keepouts();
  r.safety_stops = supervisor_.safety_stops();
  r.average_velocity = r.duration > 0 ? r.path_length / r.duration : 0.0;
  r.share_under_objects = r.duration > 0 ? r.time_under_objects / r.duration : 0.0;
  r.start = start_;
  r.shortest_path = ShortestPathLength(map_, start_.position(), path_.goals, o_);
  r.spl = Spl(r.success, r.shortest_path, r.path_length);
  r.safety_share = SafetyShare(r.trajectory, kSafetyDistance);
  r.jerk_rms = JerkRms(r.trajectory);
  r.curvature_mean = CurvatureMean(r.trajectory);
  if (r.imaginations > 0)
    r.imagination_ms_mean = profile_.ms[StageProfile::kImagine] / r.imaginations;
  if (!compute_ms_.empty()) {
    double sum = 0;
    for (double c : compute_ms_) sum += c;
    r.compute_mean_ms = sum / static_cast<double>(compute_ms_.size());
    std::vector<double> sorted = compute_ms_;
    std::sort(sorted.begin(), sorted.end());
    r.compute_p95_ms =
        sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
  }
  return r;
}

EpisodeResult RunEpisode(const world::Map& map, const world::MapPath& path,
                         const imagination::Agent& agent, const EpisodeOptions& options) {
  Episode episode(map, path, agent, options);
  while (episode.Step()) {
  }
  return episode.Finish();
}

}  // namespace imaginav::sim
