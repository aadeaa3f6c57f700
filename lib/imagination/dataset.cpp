#include "imagination/dataset.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <queue>
#include <thread>

#include "core/distance.h"
#include "core/options.h"
#include "sensing/egocentric.h"
#include "sensing/memory.h"
#include "world/raster.h"

namespace imaginav::imagination {

void DatasetOptions::Declare(OptionTable& t) {
  t.Integer("samples", samples, Range::Closed(1, 10000000), "number of samples")
      .Integer("jobs", jobs, Range::Closed(1, 256), "worker threads")
      .Number("max_object_distance", max_object_distance, "m", Range::Positive(),
              "distance of a pose to its object's footprint")
      .Number("robot_radius", robot_radius, "m", Range::NonNegative(),
              "clearance to legs, walls and tops")
      .Number("hard_share", hard_share, "", Range::Closed(0.0, 1.0),
              "share of poses drawn from the hard cases: beside a long table's top with its legs "
              "out of reach, or with the object only partly in view (0: none)")
      .Number("long_table_weight", long_table_weight, "", Range::Closed(1.0, 1000.0),
              "sampling weight of tables longer than 1.5 m (1: uniform)")
      .Number("rotated_weight", rotated_weight, "", Range::Closed(1.0, 1000.0),
              "sampling weight of rotated objects (1: uniform)")
      .Number("memory_s", memory_s, "s", Range::Closed(0.0, 60.0),
              "history: each sample is the end of a collision-free approach, and the dataset "
              "keeps the semantic memory of its last S seconds and the 100 x 100 scan (dataset "
              "version 2; 0: no history)")
      .Number("approach_min", approach_min, "m", Range::Positive(), "shortest approach path")
      .Number("approach_max", approach_max, "m", Range::AboveAtMost(0.0, 100.0),
              "longest approach path; >= approach_min")
      .Number("approach_speed", approach_speed, "m/s", Range::Positive(),
              "speed along the approach")
      .Number("scan_rate", scan_rate, "Hz", Range::Positive(),
              "scans per second along the approach")
      .Group("laser", laser);
}

void DatasetOptions::Validate() const {
  const std::string o = "dataset options";
  ValidateDeclared(*this, o);
  RequireRange(o, "approach_max", approach_max, approach_min, 100.0);
  laser.Validate();
}

DatasetSample MakeSample(const world::Map& map, int map_index, const sensing::SemanticLaser& laser,
                         const Pose2& pose, std::mt19937_64& rng) {
  DatasetSample s;
  s.map = map_index;
  s.x = pose.x;
  s.y = pose.y;
  s.theta = pose.theta;
  const sensing::Scan scan = laser.Cast(pose, &rng);
  s.labels = sensing::ObservationGrid(scan, kIn).data();
  s.gt60 = sensing::GroundTruth(map, pose.position(), kIn, false).data();
  s.gt60ext = sensing::GroundTruth(map, pose.position(), kIn, true).data();
  s.gt100 = sensing::GroundTruth(map, pose.position(), kBig, false).data();
  s.gt100ext = sensing::GroundTruth(map, pose.position(), kBig, true).data();
  return s;
}

Grid8 ApproachFreeCells(const world::Map& map, double radius) {
  Grid8 blocked = world::MapGrid(map, sensing::kEgoResolution);
  world::RasteriseLayer(map, world::Layer::kWalls, blocked, 1);
  world::RasteriseLayer(map, world::Layer::kFootprints, blocked, 1);
  const GridF dist = DistanceToSetCells(blocked);
  const double res = blocked.resolution();
  Grid8 free(blocked.width(), blocked.height(), res, blocked.origin(), 0);
  for (int iy = 0; iy < free.height(); ++iy)
    for (int ix = 0; ix < free.width(); ++ix)
      free.at(ix, iy) = map.bounds().Contains(free.CellCenter(ix, iy)) &&
                        dist.at(ix, iy) * res > radius + 2.0 * res;
  return free;
}

std::vector<Pose2> ApproachPoses(const Grid8& free, const Pose2& goal, const DatasetOptions& o,
                                 std::mt19937_64& rng) {
  const double res = free.resolution();
  const Eigen::Vector2i g = free.WorldToCell(goal.position());
  if (!free.InBounds(g.x(), g.y()) || !free.at(g.x(), g.y())) return {};
  // Dijkstra from the goal over the free cells, within approach_max of path.
  const int reach = static_cast<int>(std::ceil(o.approach_max / res)) + 1;
  const int x0 = std::max(0, g.x() - reach), y0 = std::max(0, g.y() - reach);
  const int x1 = std::min(free.width() - 1, g.x() + reach);
  const int y1 = std::min(free.height() - 1, g.y() + reach);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<double> dist(static_cast<size_t>(w) * h, HUGE_VAL);
  std::vector<int> parent(dist.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start = (g.y() - y0) * w + (g.x() - x0);
  dist[start] = 0.0;
  open.push({0.0, start});
  std::vector<int> candidates;
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[c]) continue;
    if (d >= o.approach_min) candidates.push_back(c);
    const int cx = c % w, cy = c / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = cx + dx, ny = cy + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h || !free.at(nx + x0, ny + y0)) continue;
        const double nd = d + res * ((dx != 0 && dy != 0) ? M_SQRT2 : 1.0);
        const int n = ny * w + nx;
        if (nd > o.approach_max || nd >= dist[n]) continue;
        dist[n] = nd;
        parent[n] = c;
        open.push({nd, n});
      }
  }
  if (candidates.empty()) return {};
  // Candidates in settling order are deterministic; the start is drawn among them.
  int c = candidates[std::uniform_int_distribution<size_t>(0, candidates.size() - 1)(rng)];
  std::vector<Point2> path;
  for (; c != start; c = parent[c]) path.push_back(free.CellCenter(c % w + x0, c / w + y0));
  path.push_back(goal.position());
  // Arc length along the polyline, and the point at arc length s.
  std::vector<double> arc(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + (path[i] - path[i - 1]).norm();
  const double total = arc.back();
  auto at = [&](double s) {
    s = std::clamp(s, 0.0, total);
    const size_t i = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    if (i >= path.size()) return path.back();
    if (i == 0) return path.front();
    const double seg = arc[i] - arc[i - 1];
    const double u = seg > 0 ? (s - arc[i - 1]) / seg : 0.0;
    return Point2(path[i - 1] + u * (path[i] - path[i - 1]));
  };
  auto heading = [&](double s) {
    const Point2 d = at(std::min(s + 0.15, total)) - at(std::max(s - 0.15, 0.0));
    return std::atan2(d.y(), d.x());
  };
  const int n = static_cast<int>(std::floor(o.memory_s * o.scan_rate + 1e-9)) + 1;
  const double ds = o.approach_speed / o.scan_rate;
  std::vector<Pose2> poses;
  for (int k = 0; k < n; ++k) {
    const double s = std::max(0.0, total - (n - 1 - k) * ds);
    const Point2 p = at(s);
    poses.push_back({p.x(), p.y(), heading(s)});
  }
  const Point2 last = at(total) - at(total - 0.3);
  poses.back() = {goal.x, goal.y, std::atan2(last.y(), last.x())};
  return poses;
}

DatasetSample MakeHistorySample(const world::Map& map, int map_index,
                                const sensing::SemanticLaser& laser,
                                const std::vector<Pose2>& approach, const DatasetOptions& o,
                                std::mt19937_64& rng) {
  IMAGINAV_CHECK(!approach.empty(), "an approach needs at least one pose");
  sensing::SemanticMemory memory(o.memory_s);
  const int n = static_cast<int>(approach.size());
  sensing::Scan scan;
  for (int k = 0; k < n; ++k) {
    scan = laser.Cast(approach[k], &rng);
    memory.Insert(scan, -(n - 1 - k) / o.scan_rate, approach[k]);
  }
  const Pose2& pose = approach.back();
  DatasetSample s;
  s.map = map_index;
  s.x = pose.x;
  s.y = pose.y;
  s.theta = pose.theta;
  s.labels = sensing::ObservationGrid(scan, kIn).data();
  s.scan100 = sensing::ObservationGrid(scan, kBig).data();
  s.memory100 = memory.Render(pose, 0.0, kBig).data();
  s.gt60 = sensing::GroundTruth(map, pose.position(), kIn, false).data();
  s.gt60ext = sensing::GroundTruth(map, pose.position(), kIn, true).data();
  s.gt100 = sensing::GroundTruth(map, pose.position(), kBig, false).data();
  s.gt100ext = sensing::GroundTruth(map, pose.position(), kBig, true).data();
  return s;
}

namespace {

struct ObjectRef {
  int map;
  int object;
};

// Whether a robot disk at p is free of every leg, wall and top and inside the bounds.
bool Free(const world::Map& map, const Point2& p, double radius) {
  return map.bounds().Contains(p) && map.ObstacleDistance(p) > radius &&
         map.TopDistance(p) > radius;
}

// The hard cases (dataset.h): 1 = beside a top, all legs > 1.2 m away; 2 = footprint 1.0 to
// 1.6 m away. Empty when 2000 draws find no such point.
std::optional<Pose2> SampleHardPose(const world::Map& map, const world::Object& obj, int kind,
                                    const DatasetOptions& o, std::mt19937_64& rng) {
  const double reach = kind == 1 ? 1.0 : 1.6;
  std::uniform_real_distribution<double> ux(obj.bounds.min.x() - reach, obj.bounds.max.x() + reach);
  std::uniform_real_distribution<double> uy(obj.bounds.min.y() - reach, obj.bounds.max.y() + reach);
  std::uniform_real_distribution<double> ua(-M_PI, M_PI);
  for (int attempt = 0; attempt < 2000; ++attempt) {
    const Point2 p(ux(rng), uy(rng));
    const double top = obj.TopDistance(p), leg = obj.LegDistance(p);
    const bool hard = kind == 1 ? (top <= 1.0 && leg > 1.2)
                                : (std::min(top, leg) >= 1.0 && std::min(top, leg) <= 1.6);
    if (hard && top > o.robot_radius && Free(map, p, o.robot_radius))
      return Pose2{p.x(), p.y(), ua(rng)};
  }
  return std::nullopt;
}

// The sampling weight of an object (dataset.h).
double ObjectWeight(const world::Object& obj, const DatasetOptions& o) {
  const Box2& b = obj.bounds;
  double w = 1.0;
  const double c = std::cos(obj.pose.theta), s = std::sin(obj.pose.theta);
  const bool rotated = std::min(std::abs(c), std::abs(s)) > std::sin(2.0 * M_PI / 180.0);
  if (rotated) w *= o.rotated_weight;
  // The top's length: its extent along the object's own axes.
  double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
  auto extend = [&](const Point2& q, double r) {
    const double u = c * q.x() + s * q.y(), v = -s * q.x() + c * q.y();
    lo_u = std::min(lo_u, u - r), hi_u = std::max(hi_u, u + r);
    lo_v = std::min(lo_v, v - r), hi_v = std::max(hi_v, v + r);
  };
  for (const auto& shape : obj.top) {
    if (shape.kind == world::Shape::Kind::kCircle) extend(shape.center, shape.radius);
    for (const auto& q : shape.vertices) extend(q, 0.0);
  }
  const double length = obj.top.empty() ? std::max(b.max.x() - b.min.x(), b.max.y() - b.min.y())
                                        : std::max(hi_u - lo_u, hi_v - lo_v);
  if (obj.cls == world::ObjectClass::kTable && length > 1.5) w *= o.long_table_weight;
  return w;
}

Pose2 SamplePose(const world::Map& map, const world::Object& obj, const DatasetOptions& o,
                 std::mt19937_64& rng) {
  if (o.hard_share > 0) {
    const double u = std::uniform_real_distribution<double>(0, 1)(rng);
    if (u < o.hard_share) {
      const int kind = u < 0.5 * o.hard_share ? 1 : 2;
      if (auto p = SampleHardPose(map, obj, kind, o, rng)) return *p;
    }
  }
  const double reach = o.max_object_distance;
  std::uniform_real_distribution<double> ux(obj.bounds.min.x() - reach, obj.bounds.max.x() + reach);
  std::uniform_real_distribution<double> uy(obj.bounds.min.y() - reach, obj.bounds.max.y() + reach);
  std::uniform_real_distribution<double> ua(-M_PI, M_PI);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const Point2 p(ux(rng), uy(rng));
    if (!map.bounds().Contains(p)) continue;
    const double d = std::min(obj.LegDistance(p), obj.TopDistance(p));
    if (d > reach || d <= o.robot_radius) continue;
    if (map.ObstacleDistance(p) <= o.robot_radius || map.TopDistance(p) <= o.robot_radius) continue;
    return {p.x(), p.y(), ua(rng)};
  }
  throw ValidationError(map.file(), "objects[" + std::to_string(obj.index) + "]", obj.type,
                        "no free pose found near this object");
}

}  // namespace

std::vector<DatasetSample> GenerateDataset(const std::vector<const world::Map*>& maps,
                                           const DatasetOptions& options,
                                           const std::function<void(long long)>& progress) {
  options.Validate();
  std::vector<ObjectRef> objects;
  std::vector<double> weights;
  std::vector<sensing::SemanticLaser> lasers;
  std::vector<Grid8> free;  // with history: where an approach may run
  lasers.reserve(maps.size());
  for (size_t m = 0; m < maps.size(); ++m) {
    lasers.emplace_back(*maps[m], options.laser);
    if (options.memory_s > 0) free.push_back(ApproachFreeCells(*maps[m], options.robot_radius));
    for (const auto& o : maps[m]->objects()) {
      objects.push_back({static_cast<int>(m), o.index});
      weights.push_back(ObjectWeight(o, options));
    }
  }
  if (objects.empty()) throw ValidationError("dataset", "--maps", "", "the maps hold no objects");
  // Uniform weights keep the uniform index draw (and so the datasets made before weights).
  const bool uniform =
      std::all_of(weights.begin(), weights.end(), [](double w) { return w == 1.0; });
  const std::discrete_distribution<size_t> weighted(weights.begin(), weights.end());
  auto pick = [&](std::mt19937_64& rng) {
    return uniform ? std::uniform_int_distribution<size_t>(0, objects.size() - 1)(rng)
                   : std::discrete_distribution<size_t>(weighted)(rng);
  };
  std::vector<DatasetSample> out(options.samples);
  std::atomic<long long> next{0}, done{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    try {
      for (long long i; (i = next++) < options.samples;) {
        std::seed_seq seq{static_cast<unsigned>(options.seed & 0xffffffffu),
                          static_cast<unsigned>(options.seed >> 32),
                          static_cast<unsigned>(i & 0xffffffff), static_cast<unsigned>(i >> 32)};
        std::mt19937_64 rng(seq);
        ObjectRef ref = objects[pick(rng)];
        if (options.memory_s > 0) {
          std::vector<Pose2> approach;
          for (int attempt = 0; approach.empty(); ++attempt) {
            if (attempt > 0) ref = objects[pick(rng)];
            if (attempt == 200)
              throw ValidationError("dataset", "--memory-s", FormatValue(options.memory_s),
                                    "no collision-free approach found for 200 drawn poses");
            const world::Map& map = *maps[ref.map];
            const Pose2 goal = SamplePose(map, map.objects()[ref.object], options, rng);
            approach = ApproachPoses(free[ref.map], goal, options, rng);
          }
          out[i] =
              MakeHistorySample(*maps[ref.map], ref.map, lasers[ref.map], approach, options, rng);
        } else {
          const world::Map& map = *maps[ref.map];
          const Pose2 pose = SamplePose(map, map.objects()[ref.object], options, rng);
          out[i] = MakeSample(map, ref.map, lasers[ref.map], pose, rng);
        }
        ++done;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = options.samples;
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(options.jobs));
  for (int j = 0; j < options.jobs; ++j) threads.emplace_back(worker);
  while (done < options.samples && next < options.samples) {
    if (progress) progress(done);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress(done);
  return out;
}

}  // namespace imaginav::imagination
