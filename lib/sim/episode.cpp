#include "sim/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>

#include "core/options.h"
#include "imagination/metrics.h"
#include "sensing/egocentric.h"
#include "world/raster.h"

namespace imaginav::sim {

void EpisodeOptions::Validate() const {
  const std::string o = "episode options";
  RequireRange(o, "scan_rate", scan_rate, 1e-3, 100.0);
  RequireRange(o, "imagination_rate", imagination_rate, 1e-3, scan_rate);
  RequireRange(o, "control_rate", control_rate, 1e-3, 100.0);
  RequireIntRange(o, "substeps", substeps, 1, 100);
  RequirePositive(o, "timeout", timeout);
  RequirePositive(o, "goal_tolerance", goal_tolerance);
  RequirePositive(o, "replan_period", replan_period);
  RequirePositive(o, "no_path_timeout", no_path_timeout);
  RequirePositive(o, "progress_timeout", progress_timeout);
  RequirePositive(o, "stall_timeout", stall_timeout);
  RequireRange(o, "avoid_radius", avoid_radius, 0.05, 2.0);
  RequireIntRange(o, "max_avoids", max_avoids, 0, 100);
  RequireRange(o, "local_size", local_size, 1.0, 20.0);
  RequirePositive(o, "lookahead", lookahead);
  RequireNonNegative(o, "dilate_radius", dilate_radius);
  RequireRange(o, "safety_horizon", safety_horizon, 0.0, 10.0);
  RequireRange(o, "safety_margin", safety_margin, 0.0, 1.0);
  laser.Validate();
  robot.Validate();
  fused.Validate();
  costmap.Validate();
  astar.Validate();
  band.Validate();
}

bool IsBuiltinAgent(const std::string& name) {
  return name == "none" || name == "dilate" || name == "oracle";
}

bool IsModelAgent(const std::string& name) {
  return name == "unet60" || name == "unet60ext" || name == "unet100" || name == "unet100ext";
}

LoadedAgent LoadAgent(const std::string& name, const std::string& models_dir,
                      const std::string& source, const std::string& field) {
  LoadedAgent a;
  a.agent.name = name;
  if (IsBuiltinAgent(name)) return a;
  if (!IsModelAgent(name))
    throw ValidationError(
        source, field, name,
        "unknown agent (none, dilate, oracle, unet60, unet60ext, unet100, unet100ext)");
  const std::string file = (std::filesystem::path(models_dir) / (name + ".pt")).string();
  if (!std::filesystem::exists(file))
    throw IoError(source, field, name, "model file " + file + " not found");
  a.model = std::make_unique<imagination::Imaginer>(file);
  a.agent.model = a.model.get();
  return a;
}

const std::vector<std::string>& EpisodeColumns() {
  static const std::vector<std::string> columns = {"map",
                                                   "path",
                                                   "agent",
                                                   "seed",
                                                   "success",
                                                   "reason",
                                                   "path_length_m",
                                                   "duration_s",
                                                   "avg_velocity_mps",
                                                   "under_object_s",
                                                   "under_object_share",
                                                   "collisions",
                                                   "min_clearance_m",
                                                   "cycle_ms_mean",
                                                   "cycle_ms_p95"};
  return columns;
}

void AddEpisodeCells(CsvWriter& csv, const std::string& map, const std::string& path,
                     const std::string& agent, unsigned long long seed, const EpisodeResult& r) {
  csv.Col(map).Col(path).Col(agent).Col(static_cast<long long>(seed));
  csv.Col(r.success ? 1 : 0).Col(r.reason).Col(r.path_length).Col(r.duration);
  csv.Col(r.average_velocity).Col(r.time_under_objects).Col(r.share_under_objects);
  csv.Col(r.collisions).Col(r.min_clearance).Col(r.compute_mean_ms).Col(r.compute_p95_ms);
}

std::string TrajectoryCsv(const EpisodeResult& r) {
  CsvWriter traj({"t", "x", "y", "theta", "v", "omega", "under_object", "clearance"});
  for (const auto& s : r.trajectory)
    traj.Col(s.t)
        .Col(s.pose.x)
        .Col(s.pose.y)
        .Col(s.pose.theta)
        .Col(s.v)
        .Col(s.w)
        .Col(s.under_object ? 1 : 0)
        .Col(s.clearance)
        .EndRow();
  return traj.str();
}

namespace {

// Occupied cells of `src` copied into `dst` where the geometries share the lattice.
void OrInto(Grid8& dst, const Grid8& src) {
  for (int iy = 0; iy < dst.height(); ++iy)
    for (int ix = 0; ix < dst.width(); ++ix) {
      const Eigen::Vector2i c = src.WorldToCell(dst.CellCenter(ix, iy));
      if (src.InBounds(c.x(), c.y()) && src.at(c.x(), c.y())) dst.at(ix, iy) = 1;
    }
}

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

}  // namespace

EpisodeResult RunEpisode(const world::Map& map, const world::MapPath& mpath, const Agent& agent,
                         const EpisodeOptions& o) {
  o.Validate();
  EpisodeResult res;
  const sensing::SemanticLaser laser(map, o.laser);
  std::mt19937_64 rng(o.seed);
  mapping::FusedMap fused(o.fused);
  {
    // The mirror covers everything a scan or an imagination window can reach.
    Box2 reach = map.extent();
    const double grow = std::max(o.laser.range_max, 0.05 * sensing::kObservedSize) + 0.5;
    reach.min -= Point2::Constant(grow);
    reach.max += Point2::Constant(grow);
    fused.SetExtent(reach);
  }
  planning::ElasticBand band(o.band);
  DiffDrive robot(mpath.start, o.robot);
  const double res_m = o.fused.resolution;

  // The static part of the global costmap: the walls, known in advance.
  Grid8 walls = world::MapGrid(map, res_m);
  world::RasteriseLayer(map, world::Layer::kWalls, walls, 1);

  // A* must not route through gaps the elastic band refuses: plan with an inscribed radius of at
  // least the band's minimum obstacle distance.
  mapping::CostmapOptions plan_costmap = o.costmap;
  plan_costmap.inscribed_radius = std::max(plan_costmap.inscribed_radius, o.band.min_obstacle_dist);
  plan_costmap.inflation_radius =
      std::max(plan_costmap.inflation_radius, plan_costmap.inscribed_radius);

  const double dt = 1.0 / o.control_rate;
  const int scan_every = std::max(1, static_cast<int>(std::lround(o.control_rate / o.scan_rate)));
  const long imagine_every =
      std::max(1L, static_cast<long>(std::lround(o.scan_rate / o.imagination_rate)));
  long scans = 0;
  size_t goal = 0;
  planning::Plan plan;
  double last_plan = -HUGE_VAL, no_path_since = -1.0;
  Grid8 global = walls;
  std::vector<double> compute_ms;
  res.min_clearance = map.ObstacleDistance(robot.pose().position()) - o.robot.radius;
  int recovering = 0, stalled = 0;
  std::deque<std::vector<Point2>> recent_hits;  // returns within 1 m, the last 10 scans
  std::vector<Point2> last_hits;                // their union
  double best_goal_dist = HUGE_VAL, progress_at = 0.0;
  // Places the planner must avoid: gaps ahead of a robot that stalled there.
  Grid8 avoid = walls;
  avoid.Fill(0);
  int avoids = 0;
  bool soft_imagination = false;  // the plan in use treats imagination as costly, not lethal
  // Contacts of the robot where it stands, updated as it moves.
  double clearance = res.min_clearance;
  bool under = UnderObject(map, robot.pose().position(), o.robot.radius);
  auto sample = [&](double t, double v, double w) {
    res.trajectory.push_back({t, robot.pose(), v, w, under, clearance});
  };
  // Walls and the fused laser slice, with the imagination slice when asked.
  auto obstacles = [&](bool imagination) {
    Grid8 g = walls;
    fused.Rasterize(g, true, imagination);
    for (size_t i = 0; i < g.size(); ++i) g.data()[i] |= walls.data()[i];
    return g;
  };
  // Simulated time is cycle * dt, so durations do not accumulate rounding.
  for (long cycle = 0; cycle * dt < o.timeout; ++cycle) {
    const double t = static_cast<double>(cycle) / o.control_rate;
    const auto t0 = std::chrono::steady_clock::now();
    const Pose2 pose = robot.pose();
    const Point2 goal_p = mpath.goals[goal];
    if ((pose.position() - goal_p).norm() < o.goal_tolerance) {
      ++res.goals_reached;
      if (++goal == mpath.goals.size()) {
        sample(t, 0.0, 0.0);
        res.success = true;
        res.reason = "goal_reached";
        res.duration = t;
        break;
      }
      band.Reset();
      last_plan = -HUGE_VAL;
      best_goal_dist = HUGE_VAL;
      avoids = 0;
      continue;
    }
    const double goal_dist = (pose.position() - goal_p).norm();
    if (goal_dist < best_goal_dist - 0.1) {
      best_goal_dist = goal_dist;
      progress_at = t;
    } else if (t - progress_at > o.stall_timeout && avoids < o.max_avoids &&
               plan.status == planning::PlanStatus::kOk) {
      // Stalled: the way ahead is too tight for the band. Plan around the gap ahead of the robot.
      const Point2 ahead = LookAhead(plan.path, pose.position(), o.avoid_radius + 0.25).position();
      const int r = static_cast<int>(std::ceil(o.avoid_radius / res_m));
      const Eigen::Vector2i c = avoid.WorldToCell(ahead);
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (avoid.InBounds(c.x() + dx, c.y() + dy) &&
              (avoid.CellCenter(c.x() + dx, c.y() + dy) - ahead).norm() <= o.avoid_radius)
            avoid.at(c.x() + dx, c.y() + dy) = 1;
      ++avoids;
      ++res.avoided;
      progress_at = t;
      last_plan = -HUGE_VAL;
      band.Reset();
    } else if (t - progress_at > o.progress_timeout) {
      sample(t, 0.0, 0.0);
      res.reason = "stuck";
      res.duration = t;
      break;
    }
    // Sensing, imagination and fusion.
    if (cycle % scan_every == 0) {
      const sensing::Scan scan = laser.Cast(pose, &rng);
      std::vector<Point2> hits, clear;
      sensing::ScanPoints(scan, &hits, &clear);
      fused.InsertScan(pose.position(), hits, clear);
      // Returns of the last scans near the robot: the laser cannot see closer than range_min,
      // so an obstacle the robot is about to touch was seen by an earlier scan.
      recent_hits.emplace_back();
      for (const Point2& h : hits)
        if ((h - pose.position()).norm() < 1.0) recent_hits.back().push_back(h);
      if (recent_hits.size() > 10) recent_hits.pop_front();
      last_hits.clear();
      for (const auto& scan_hits : recent_hits)
        last_hits.insert(last_hits.end(), scan_hits.begin(), scan_hits.end());
      if (agent.name != "none" && scans++ % imagine_every == 0) {
        const Grid8 obs = sensing::ObservationGrid(scan, sensing::kObservedSize);
        Grid8 occupied;
        GridF mask;
        if (agent.model) {
          const imagination::Imagination im = agent.model->Run(obs);
          occupied = im.occupied;
          mask = im.mask;
        } else if (agent.name == "oracle") {
          occupied = sensing::GroundTruth(map, pose.position(), sensing::kObservedSize, false);
          mask = GridF(obs.width(), obs.height(), obs.resolution(), obs.origin(), 1.f);
        } else {  // dilate
          const int r = static_cast<int>(std::lround(o.dilate_radius / res_m));
          const Grid8 hits_grid = sensing::ObjectHits(obs);
          occupied = obs;
          occupied.data() = imagination::DilatedHits(obs.data(), obs.width(), r);
          mask = imagination::GaussianHitMask(hits_grid);
        }
        fused.InsertImagination(occupied, mask);
      }
    }
    // Global plan: periodically, and when the local map found the path blocked.
    if (t - last_plan >= o.replan_period || plan.status != planning::PlanStatus::kOk) {
      const Grid8 lethal = obstacles(true);
      const Eigen::Vector2i rc = walls.WorldToCell(pose.position());
      auto plan_through = [&](Grid8& costs) {
        // The robot's own cell is never blocked for planning (it may sit near an obstacle).
        if (costs.InBounds(rc.x(), rc.y())) costs.at(rc.x(), rc.y()) = 0;
        return planning::PlanPath(costs, pose.position(), goal_p, o.astar);
      };
      auto plan_on = [&](const Grid8& blocked) {
        global = mapping::Inflate(blocked, plan_costmap);
        return plan_through(global);
      };
      if (avoids > 0) {
        Grid8 with_avoid = lethal;
        for (size_t i = 0; i < lethal.size(); ++i) with_avoid.data()[i] |= avoid.data()[i];
        plan = plan_on(with_avoid);
        if (plan.status != planning::PlanStatus::kOk) avoid.Fill(0);  // the only way is there
      }
      if (avoids == 0 || plan.status != planning::PlanStatus::kOk) plan = plan_on(lethal);
      soft_imagination = false;
      if (plan.status != planning::PlanStatus::kOk &&
          plan.status != planning::PlanStatus::kOutOfMap && agent.name != "none") {
        // No way around the imagination: plan on the laser's evidence, with imagined cells at the
        // highest non-blocking cost, so the robot crosses as little imagination as it must.
        Grid8 soft = mapping::Inflate(obstacles(false), plan_costmap);
        Grid8 imag = walls;
        fused.Rasterize(imag, false, true);
        for (size_t i = 0; i < soft.size(); ++i)
          if (imag.data()[i] && soft.data()[i] < 252) soft.data()[i] = 252;
        planning::Plan fallback = plan_through(soft);
        if (fallback.status == planning::PlanStatus::kOk) {
          plan = std::move(fallback);
          global = std::move(soft);
          soft_imagination = true;
          ++res.fallback_plans;
        }
      }
      last_plan = t;
      ++res.replans;
      if (plan.status != planning::PlanStatus::kOk) {
        if (no_path_since < 0) no_path_since = t;
        if (t - no_path_since > o.no_path_timeout) {
          res.reason = "no_path";
          res.duration = t;
          break;
        }
      } else {
        no_path_since = -1.0;
      }
    }
    double v = 0.0, w = 0.0;
    if (plan.status == planning::PlanStatus::kOk) {
      // Local costmap: walls and fused occupancy in the rolling window -> distance field.
      Grid8 local = mapping::WindowAround(pose.position(), o.local_size, res_m);
      fused.Rasterize(local, true, !soft_imagination);
      OrInto(local, walls);
      const GridF dist = mapping::DistanceField(local);
      band.SetDistanceField(dist);
      for (const Point2& p : plan.path) {
        const Eigen::Vector2i c = dist.WorldToCell(p);
        if (dist.InBounds(c.x(), c.y()) && dist.at(c.x(), c.y()) < o.costmap.inscribed_radius) {
          last_plan = -HUGE_VAL;  // blocked: replan next cycle
          break;
        }
      }
      const Pose2 target = LookAhead(plan.path, pose.position(), o.lookahead);
      const planning::BandResult br = band.Optimize(pose, target, plan.path);
      // A band that would reverse a robot that cannot is treated as infeasible.
      const bool usable = br.feasible && (br.v >= 0.0 || o.robot.allow_reverse);
      if (usable && recovering == 0) {
        v = br.v;
        w = br.w;
      } else {
        // Recovery: rotate toward the path, then replan.
        if (recovering == 0) {
          ++res.recoveries;
          recovering = static_cast<int>(o.control_rate);  // one second
          last_plan = -HUGE_VAL;
          band.Reset();
        }
        --recovering;
        const double err =
            NormalizeAngle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.theta);
        w = std::clamp(2.0 * err, -o.robot.w_max, o.robot.w_max);
        v = 0.0;  // turning in place only: creeping on would touch what the band avoids
      }
      // Safety: never drive toward a recent scan return closer than the margin (exact points,
      // not cells); turning in place cannot collide. A robot held here for a second
      // recovers as above.
      if (v > 0.0 && o.safety_horizon > 0.0 && !last_hits.empty()) {
        auto nearest = [&](const Point2& p) {
          double best = HUGE_VAL;
          for (const Point2& h : last_hits) best = std::min(best, (h - p).squaredNorm());
          return std::sqrt(best);
        };
        const double now_d = nearest(pose.position());
        const double limit = o.robot.radius + o.safety_margin;
        Pose2 q = pose;
        const int steps = std::max(1, static_cast<int>(std::ceil(o.safety_horizon / 0.05)));
        for (int k = 0; k < steps && now_d < limit + 0.5; ++k) {
          q = IntegrateArc(q, v, w, o.safety_horizon / steps);
          const double d = nearest(q.position());
          if (d < limit && d < now_d) {
            v = 0.0;
            break;
          }
        }
        if (v == 0.0 && ++stalled >= static_cast<int>(o.control_rate) && recovering == 0) {
          ++res.recoveries;
          recovering = static_cast<int>(o.control_rate);
          last_plan = -HUGE_VAL;
          band.Reset();
          stalled = 0;
        }
        if (v > 0.0) stalled = 0;
      }
    }
    sample(t, v, w);
    compute_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    // Move, checking contacts at every substep.
    bool hit = false;
    for (int s = 0; s < o.substeps; ++s) {
      const Point2 before = robot.pose().position();
      robot.Step(v, w, dt / o.substeps);
      const Point2 now = robot.pose().position();
      res.path_length += (now - before).norm();
      clearance = map.ObstacleDistance(now) - o.robot.radius;
      under = UnderObject(map, now, o.robot.radius);
      res.min_clearance = std::min(res.min_clearance, clearance);
      if (under) res.time_under_objects += dt / o.substeps;
      if (clearance < 0.0) {
        hit = true;
        break;
      }
    }
    if (hit) {
      ++res.collisions;
      res.reason = "collision";
      res.duration = t + dt;
      break;
    }
  }
  res.global_costmap = global;
  res.global_path = plan.path;
  res.imagination = walls;
  fused.Rasterize(res.imagination, false, true);
  if (res.reason.empty()) {
    res.reason = "timeout";
    res.duration = o.timeout;
  }
  res.average_velocity = res.duration > 0 ? res.path_length / res.duration : 0.0;
  res.share_under_objects = res.duration > 0 ? res.time_under_objects / res.duration : 0.0;
  if (!compute_ms.empty()) {
    double sum = 0;
    for (double c : compute_ms) sum += c;
    res.compute_mean_ms = sum / compute_ms.size();
    std::vector<double> sorted = compute_ms;
    std::sort(sorted.begin(), sorted.end());
    res.compute_p95_ms =
        sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
  }
  return res;
}

}  // namespace imaginav::sim
