#include "imagination/dataset.h"

#include <atomic>
#include <chrono>
#include <mutex>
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

Pose2 SamplePose(const world::Map& map, const world::Object& obj, const DatasetOptions& o,
                 std::mt19937_64& rng) {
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
  std::vector<sensing::SemanticLaser> lasers;
  lasers.reserve(maps.size());
  for (size_t m = 0; m < maps.size(); ++m) {
    lasers.emplace_back(*maps[m], options.laser);
    for (const auto& o : maps[m]->objects()) objects.push_back({static_cast<int>(m), o.index});
  }
  if (objects.empty()) throw ValidationError("dataset", "--maps", "", "the maps hold no objects");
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
        const ObjectRef ref =
            objects[std::uniform_int_distribution<size_t>(0, objects.size() - 1)(rng)];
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
