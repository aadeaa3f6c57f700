#include "imagination/dataset.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>

#include "core/options.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

void DatasetOptions::Validate() const {
  const std::string o = "dataset options";
  RequireIntRange(o, "samples", samples, 1, 10000000);
  RequireIntRange(o, "jobs", jobs, 1, 256);
  RequirePositive(o, "max_object_distance", max_object_distance);
  RequireNonNegative(o, "robot_radius", robot_radius);
  RequireRange(o, "hard_share", hard_share, 0.0, 1.0);
  RequireRange(o, "long_table_weight", long_table_weight, 1.0, 1000.0);
  RequireRange(o, "rotated_weight", rotated_weight, 1.0, 1000.0);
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
  lasers.reserve(maps.size());
  for (size_t m = 0; m < maps.size(); ++m) {
    lasers.emplace_back(*maps[m], options.laser);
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
        const ObjectRef ref = objects[pick(rng)];
        const world::Map& map = *maps[ref.map];
        const Pose2 pose = SamplePose(map, map.objects()[ref.object], options, rng);
        out[i] = MakeSample(map, ref.map, lasers[ref.map], pose, rng);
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
