// The semantic laser: a planar range finder at the robot pose that reports, per beam, the range
// and what it hit (a wall, or an object with its index, class and type id). Only legs and walls
// are visible; tops (table tops, chair seats and backs) are not, as for a laser mounted 0.2 m high.
//
// Intersections are exact: rays against polygon edges (segment parameter test) and against
// circles (quadratic), no marching. All visible edges and circles are binned into a uniform grid
// by their padded bounding boxes. Two accelerated paths use it, both giving the same nearest hit
// as testing every primitive (CastBruteForce, kept as the reference):
//  - full-circle scans (the default) bucket by angle: the primitives binned within range_max of
//    the robot are kept if their distance is within range_max, and each is listed under every
//    beam its angular extent (padded by one beam) can reach; a beam tests only its list, in
//    primitive order, so ties resolve as in the brute force;
//  - single rays and partial fields of view walk the grid cells along the ray (Amanatides & Woo,
//    "A fast voxel traversal algorithm", 1987) and stop at the first cell whose exit lies beyond
//    the nearest hit found so far; each cell stores its chessboard distance k to the nearest
//    non-empty cell (OpenCV distance transform), and a ray jumps out of the empty square of
//    radius k - 1 around it in one step.
//
// Beam i has angle angle_min + i * increment relative to the heading; increment = fov / beams
// for a full circle (no duplicate beam at 2 pi), fov / (beams - 1) otherwise. A beam with no
// return within range_max has range +Inf; a return nearer than range_min has range -Inf (ROS
// REP 117) and keeps what it hit. Noise is Gaussian on the range of returns, seeded by the caller.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/options.h"
#include "world/map.h"

namespace imaginav::sensing {

struct LaserOptions {
  int beams = 360;            // number of beams [1, 100000]
  double angle_min = 0.0;     // angle of the first beam relative to the heading [rad], [-2pi, 2pi]
  double fov = 2.0 * M_PI;    // angular range covered [rad], (0, 2pi]
  double range_min = 0.12;    // shorter returns are reported as -Inf [m], [0, range_max)
  double range_max = 3.5;     // longest return [m], (0, 1000]
  double noise_sigma = 0.01;  // Gaussian range noise std. dev. [m], [0, 1]

  double Increment() const;
  void Declare(OptionTable& t);
  void Validate() const;  // throws ValidationError naming the field
};

enum class HitKind : std::uint8_t { kNone, kWall, kObject };

struct Beam {
  double angle = 0.0;  // relative to the robot heading [rad]
  double range = 0.0;  // [m]; +Inf: no return; -Inf: closer than range_min
  HitKind kind = HitKind::kNone;
  int index = -1;   // wall index or object index; -1 for no return
  int type_id = 0;  // object type id; 0 for walls and no return
  world::ObjectClass cls = world::ObjectClass::kTable;  // valid for kObject only

  bool valid() const { return std::isfinite(range); }
  // Short label used in CSV files: none, wall, table, chair.
  std::string HitName() const;
};

struct Scan {
  Pose2 pose;
  LaserOptions options;
  std::vector<Beam> beams;
};

// The map-frame end points of a scan: returns go to `hits`, beams without return end at
// range_max in `clear`; returns nearer than range_min are left out.
void ScanPoints(const Scan& scan, std::vector<Point2>* hits, std::vector<Point2>* clear);

// A scan as a ROS sensor_msgs/LaserScan carries it: angles in the laser's frame (the robot's),
// ranges in single precision, and the class of each beam's return in `intensities` as a code:
// 0 no return, 1 wall, 2 chair, 3 table. Returns nearer than range_min are -Inf, beams without a
// return +Inf (REP 117).
struct LaserScanFields {
  double angle_min = 0.0, angle_increment = 0.0, range_min = 0.0, range_max = 0.0;
  std::vector<float> ranges, intensities;
};
constexpr int kClassCodeNone = 0, kClassCodeWall = 1, kClassCodeChair = 2, kClassCodeTable = 3;
int BeamClassCode(const Beam& beam);
LaserScanFields ToLaserScanFields(const Scan& scan);
// The scan back, taken at `pose`: beam i at angle_min + i * angle_increment. A range beyond
// range_max is no return, one below range_min or NaN is -Inf (too close, no free ray). Throws
// ValidationError naming `source` and the field for ranges and intensities of different lengths,
// an empty scan, a code that is not 0 to 3, a return with code 0 and bad limits.
Scan ScanFromLaserScan(const LaserScanFields& fields, const Pose2& pose, const std::string& source);

// A LaserScan message as YAML, as `rostopic echo -n 1 /scan` prints it (angle_min,
// angle_increment, range_min, range_max, ranges, intensities; other keys are ignored; inf, -inf
// and nan as rostopic writes them). Throws ParseError / ValidationError naming the file and key.
LaserScanFields ReadLaserScanYaml(const std::string& file);

// Nearest intersection of one ray with the visible geometry.
struct RayHit {
  double t = HUGE_VAL;  // distance along the unit direction [m]; HUGE_VAL: none
  int primitive = -1;
  HitKind kind = HitKind::kNone;
  int index = -1;
};

class SemanticLaser {
 public:
  // `cell_size` is the bin size of the acceleration grid [m].
  explicit SemanticLaser(const world::Map& map, LaserOptions options = {}, double cell_size = 0.5);

  const LaserOptions& options() const { return options_; }
  const world::Map& map() const { return *map_; }

  // Casts every beam. `rng` null: no noise.
  Scan Cast(const Pose2& pose, std::mt19937_64* rng) const;
  Scan CastBruteForce(const Pose2& pose, std::mt19937_64* rng) const;

  // One ray from `origin` along the unit vector `dir`, up to `t_max`.
  RayHit Ray(const Point2& origin, const Point2& dir, double t_max) const;
  RayHit RayBruteForce(const Point2& origin, const Point2& dir, double t_max) const;

  size_t primitive_count() const { return prims_.size(); }

 private:
  struct Prim {
    double ax, ay;  // segment start or circle centre
    double ex, ey;  // segment direction (end - start); unused for circles
    double r2;      // circle radius squared; < 0 for segments
    int owner;      // object index >= 0, or -(wall index + 1)
  };
  void Add(const Prim& p, const Box2& bounds);
  template <typename HitFn>
  Scan CastImpl(const Pose2& pose, std::mt19937_64* rng, const HitFn& hit_fn) const;
  RayHit MakeHit(double t, int prim) const;

  const world::Map* map_;
  LaserOptions options_;
  std::vector<double> beam_angle_, beam_cos_, beam_sin_;  // per beam, robot frame
  std::vector<Prim> prims_;
  std::vector<Box2> prim_bounds_;
  // Uniform grid in CSR form: cell c holds items_[start_[c] .. start_[c + 1]).
  double gx0_ = 0, gy0_ = 0, cell_ = 0.25, inv_cell_ = 4.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> items_;
  std::vector<std::uint8_t> skip_;  // chessboard distance to the nearest non-empty cell
};

}  // namespace imaginav::sensing
