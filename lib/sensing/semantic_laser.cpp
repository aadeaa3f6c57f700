#include "sensing/semantic_laser.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/options.h"
#include "core/yaml_reader.h"

namespace imaginav::sensing {

using world::Map;
using world::Shape;

double LaserOptions::Increment() const {
  if (beams <= 1) return 0.0;
  return fov >= 2.0 * M_PI - 1e-12 ? fov / beams : fov / (beams - 1);
}

void LaserOptions::Declare(OptionTable& t) {
  t.Integer("beams", beams, Range::Closed(1, 100000), "laser beams")
      .Number("angle_min", angle_min, "rad", Range::Closed(-2.0 * M_PI, 2.0 * M_PI),
              "angle of the first beam from the heading (the original Flatland laser: -pi/2)")
      .Number("fov", fov, "rad", Range::AboveAtMost(0.0, 2.0 * M_PI + 1e-9),
              "angle the beams cover")
      .Number("range_min", range_min, "m", Range::NonNegative(),
              "returns closer than this are reported as -Inf; < range_max")
      .Number("range_max", range_max, "m", Range::Closed(1e-6, 1000.0),
              "laser maximum range, also the fused map's clearing range")
      .Number("noise_sigma", noise_sigma, "m", Range::Closed(0.0, 1.0),
              "laser range noise, standard deviation");
}

void LaserOptions::Validate() const {
  const std::string o = "laser options";
  ValidateDeclared(*this, o);
  if (!(range_min < range_max))
    throw ValidationError(o, "range_min", FormatValue(range_min), "must be < range_max");
}

int BeamClassCode(const Beam& b) {
  if (b.kind == HitKind::kNone) return kClassCodeNone;
  if (b.kind == HitKind::kWall) return kClassCodeWall;
  return b.cls == world::ObjectClass::kChair ? kClassCodeChair : kClassCodeTable;
}

LaserScanFields ToLaserScanFields(const Scan& scan) {
  LaserScanFields f;
  f.angle_min = scan.options.angle_min;
  f.angle_increment = scan.options.Increment();
  f.range_min = scan.options.range_min;
  f.range_max = scan.options.range_max;
  f.ranges.reserve(scan.beams.size());
  f.intensities.reserve(scan.beams.size());
  for (const Beam& b : scan.beams) {
    f.ranges.push_back(static_cast<float>(b.range));
    f.intensities.push_back(static_cast<float>(BeamClassCode(b)));
  }
  return f;
}

Scan ScanFromLaserScan(const LaserScanFields& f, const Pose2& pose, const std::string& source) {
  const size_t n = f.ranges.size();
  if (n == 0) throw ValidationError(source, "ranges", "[]", "the scan has no beams");
  if (f.intensities.size() != n)
    throw ValidationError(source, "intensities", std::to_string(f.intensities.size()) + " values",
                          "must hold one class code per range (" + std::to_string(n) + ")");
  if (!(std::isfinite(f.range_max) && f.range_max > 0.0))
    throw ValidationError(source, "range_max", FormatValue(f.range_max), "must be > 0");
  if (!(std::isfinite(f.range_min) && f.range_min >= 0.0 && f.range_min < f.range_max))
    throw ValidationError(source, "range_min", FormatValue(f.range_min),
                          "must be in [0, range_max)");
  if (!std::isfinite(f.angle_min) || !std::isfinite(f.angle_increment))
    throw ValidationError(source, "angle_increment", FormatValue(f.angle_increment),
                          "angles must be finite");
  Scan scan;
  scan.pose = pose;
  scan.options.beams = static_cast<int>(n);
  scan.options.angle_min = f.angle_min;
  scan.options.range_min = f.range_min;
  scan.options.range_max = f.range_max;
  scan.options.noise_sigma = 0.0;
  // The field of view that gives this increment (a full circle has no beam at 2 pi).
  const double full = static_cast<double>(n) * std::fabs(f.angle_increment);
  scan.options.fov =
      std::fabs(full - 2.0 * M_PI) < 1e-5 || n == 1
          ? 2.0 * M_PI
          : std::min(2.0 * M_PI, static_cast<double>(n - 1) * std::fabs(f.angle_increment));
  scan.beams.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float code = f.intensities[i];
    if (!(code == kClassCodeNone || code == kClassCodeWall || code == kClassCodeChair ||
          code == kClassCodeTable))
      throw ValidationError(source, "intensities[" + std::to_string(i) + "]", FormatValue(code),
                            "must be a class code: 0 no return, 1 wall, 2 chair, 3 table");
    Beam& b = scan.beams[i];
    b.angle = f.angle_min + static_cast<double>(i) * f.angle_increment;
    const double r = f.ranges[i];
    b.range = std::isnan(r) || r < f.range_min ? -HUGE_VAL : r > f.range_max ? HUGE_VAL : r;
    if (code == kClassCodeNone) {
      if (std::isfinite(b.range))
        throw ValidationError(source, "intensities[" + std::to_string(i) + "]", "0",
                              "a return (range " + FormatValue(r) + ") needs a class code 1 to 3");
      continue;
    }
    if (b.range == HUGE_VAL) continue;  // no return: the code is ignored
    b.kind = code == kClassCodeWall ? HitKind::kWall : HitKind::kObject;
    b.cls = code == kClassCodeChair ? world::ObjectClass::kChair : world::ObjectClass::kTable;
  }
  return scan;
}

LaserScanFields ReadLaserScanYaml(const std::string& file) {
  const YamlReader root = YamlReader(file, LoadYamlFile(file)).RequireMap();
  auto number = [&](const YamlReader& node) {
    const std::string text = node.node().IsScalar() ? node.node().Scalar() : node.ValueText();
    if (text == "inf" || text == ".inf" || text == "+inf") return HUGE_VAL;
    if (text == "-inf" || text == "-.inf") return -HUGE_VAL;
    if (text == "nan" || text == ".nan") return std::nan("");
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') node.FailValue(text, "is not a number");
    return v;
  };
  auto list = [&](const char* key) {
    const YamlReader seq = root[key].RequireSequence();
    std::vector<float> v(seq.size());
    for (size_t i = 0; i < seq.size(); ++i) v[i] = static_cast<float>(number(seq[i]));
    return v;
  };
  LaserScanFields f;
  f.angle_min = root["angle_min"].AsDouble();
  f.angle_increment = root["angle_increment"].AsDouble();
  f.range_min = root["range_min"].AsDouble();
  f.range_max = root["range_max"].AsDouble();
  f.ranges = list("ranges");
  f.intensities = list("intensities");
  return f;
}

std::string Beam::HitName() const {
  switch (kind) {
    case HitKind::kNone:
      return "none";
    case HitKind::kWall:
      return "wall";
    case HitKind::kObject:
      return world::ClassName(cls);
  }
  return "none";
}

void ScanPoints(const Scan& scan, std::vector<Point2>* hits, std::vector<Point2>* clear) {
  hits->clear();
  clear->clear();
  for (const Beam& b : scan.beams) {
    const double a = scan.pose.theta + b.angle;
    const Point2 d(std::cos(a), std::sin(a));
    if (b.valid())
      hits->push_back(scan.pose.position() + b.range * d);
    else if (b.range > 0)
      clear->push_back(scan.pose.position() + scan.options.range_max * d);
  }
}

namespace {

// floor() for values well inside the int range, without a libm call on baseline x86-64.
inline int FloorInt(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i);
}

// Smallest t > 0 where origin + t * dir meets the primitive; HUGE_VAL when it does not.
template <typename P>
inline double Intersect(const P& p, double ox, double oy, double dx, double dy) {
  if (p.r2 >= 0.0) {
    const double cx = ox - p.ax, cy = oy - p.ay;
    const double b = cx * dx + cy * dy;
    const double c = cx * cx + cy * cy - p.r2;
    const double disc = b * b - c;
    if (disc < 0.0) return HUGE_VAL;
    const double s = std::sqrt(disc);
    double t = -b - s;
    if (t <= 1e-12) t = -b + s;  // origin inside the circle
    return t > 1e-12 ? t : HUGE_VAL;
  }
  const double denom = dx * p.ey - dy * p.ex;
  if (denom == 0.0) return HUGE_VAL;  // parallel: the neighbouring edges are hit instead
  const double wx = p.ax - ox, wy = p.ay - oy;
  const double inv = 1.0 / denom;
  const double t = (wx * p.ey - wy * p.ex) * inv;
  const double s = (wx * dy - wy * dx) * inv;
  return (t > 1e-12 && s >= 0.0 && s <= 1.0) ? t : HUGE_VAL;
}

}  // namespace

SemanticLaser::SemanticLaser(const Map& map, LaserOptions options, double cell_size)
    : map_(&map), options_(options), cell_(cell_size), inv_cell_(1.0 / cell_size) {
  options_.Validate();
  RequirePositive("laser options", "cell_size", cell_size);
  for (int i = 0; i < options_.beams; ++i) {
    beam_angle_.push_back(options_.angle_min + i * options_.Increment());
    beam_cos_.push_back(std::cos(beam_angle_.back()));
    beam_sin_.push_back(std::sin(beam_angle_.back()));
  }
  auto add_shape = [&](const Shape& s, int owner) {
    if (s.kind == Shape::Kind::kCircle) {
      Add({s.center.x(), s.center.y(), 0.0, 0.0, s.radius * s.radius, owner}, s.Bounds());
      return;
    }
    for (size_t i = 0; i < s.vertices.size(); ++i) {
      const Point2& a = s.vertices[i];
      const Point2& b = s.vertices[(i + 1) % s.vertices.size()];
      Box2 bb = Box2::Empty();
      bb.Extend(a);
      bb.Extend(b);
      Add({a.x(), a.y(), b.x() - a.x(), b.y() - a.y(), -1.0, owner}, bb);
    }
  };
  for (size_t i = 0; i < map.walls().size(); ++i)
    add_shape(map.walls()[i], -static_cast<int>(i) - 1);
  for (const auto& o : map.objects())
    for (const auto& leg : o.legs) add_shape(leg, o.index);

  // Bin primitives by padded bounds.
  Box2 ext = map.extent();
  for (const auto& b : prim_bounds_) {
    ext.Extend(b.min);
    ext.Extend(b.max);
  }
  const double pad = 1e-6;
  gx0_ = ext.min.x() - cell_;
  gy0_ = ext.min.y() - cell_;
  nx_ = static_cast<int>(std::ceil((ext.max.x() - gx0_) * inv_cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((ext.max.y() - gy0_) * inv_cell_)) + 1;
  std::vector<std::vector<std::uint32_t>> bins(static_cast<size_t>(nx_) * ny_);
  for (size_t i = 0; i < prims_.size(); ++i) {
    const Box2& b = prim_bounds_[i];
    const int x0 = std::max(0, static_cast<int>(std::floor((b.min.x() - pad - gx0_) * inv_cell_)));
    const int x1 =
        std::min(nx_ - 1, static_cast<int>(std::floor((b.max.x() + pad - gx0_) * inv_cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.min.y() - pad - gy0_) * inv_cell_)));
    const int y1 =
        std::min(ny_ - 1, static_cast<int>(std::floor((b.max.y() + pad - gy0_) * inv_cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) bins[static_cast<size_t>(y) * nx_ + x].push_back(i);
  }
  start_.assign(bins.size() + 1, 0);
  for (size_t c = 0; c < bins.size(); ++c) start_[c + 1] = start_[c] + bins[c].size();
  items_.reserve(start_.back());
  for (const auto& b : bins) items_.insert(items_.end(), b.begin(), b.end());

  // Chessboard distance (in cells) from every cell to the nearest non-empty one, capped: a ray
  // in a cell with distance k skips the empty square of radius k - 1 around it.
  cv::Mat empty(ny_, nx_, CV_8UC1);
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      empty.at<unsigned char>(y, x) = start_[c + 1] > start_[c] ? 0 : 255;
    }
  cv::Mat dist;
  cv::distanceTransform(empty, dist, cv::DIST_C, 3, CV_32F);
  skip_.resize(static_cast<size_t>(nx_) * ny_);
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x)
      skip_[static_cast<size_t>(y) * nx_ + x] =
          static_cast<std::uint8_t>(std::min(255.0f, dist.at<float>(y, x)));
}

void SemanticLaser::Add(const Prim& p, const Box2& bounds) {
  prims_.push_back(p);
  prim_bounds_.push_back(bounds);
}

RayHit SemanticLaser::MakeHit(double t, int prim) const {
  RayHit h;
  if (prim < 0) return h;
  h.t = t;
  h.primitive = prim;
  const int owner = prims_[prim].owner;
  h.kind = owner >= 0 ? HitKind::kObject : HitKind::kWall;
  h.index = owner >= 0 ? owner : -owner - 1;
  return h;
}

RayHit SemanticLaser::RayBruteForce(const Point2& origin, const Point2& dir, double t_max) const {
  double best = HUGE_VAL;
  int best_i = -1;
  for (size_t i = 0; i < prims_.size(); ++i) {
    const double t = Intersect(prims_[i], origin.x(), origin.y(), dir.x(), dir.y());
    if (t < best || (t == best && static_cast<int>(i) < best_i)) {
      best = t;
      best_i = static_cast<int>(i);
    }
  }
  if (best > t_max) best_i = -1;
  return MakeHit(best, best_i);
}

RayHit SemanticLaser::Ray(const Point2& origin, const Point2& dir, double t_max) const {
  const double ox = origin.x(), oy = origin.y(), dx = dir.x(), dy = dir.y();
  // Clip the ray to the grid box (slabs); the usual origin, inside the grid, needs no clipping.
  double t0 = 0.0, t1 = t_max;
  if (!(ox > gx0_ && oy > gy0_ && ox < gx0_ + nx_ * cell_ && oy < gy0_ + ny_ * cell_)) {
    const double lo[2] = {gx0_, gy0_};
    const double hi[2] = {gx0_ + nx_ * cell_, gy0_ + ny_ * cell_};
    const double o[2] = {ox, oy}, d[2] = {dx, dy};
    for (int a = 0; a < 2; ++a) {
      if (d[a] == 0.0) {
        if (o[a] < lo[a] || o[a] > hi[a]) return {};
        continue;
      }
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return {};
  }
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inv_dx = dx != 0.0 ? 1.0 / dx : 0.0, inv_dy = dy != 0.0 ? 1.0 / dy : 0.0;
  // Ray parameter where the ray leaves the cell column/row range ending at index `i` (the far
  // side in the direction of travel): x boundary gx0 + (i + (sx > 0)) * cell.
  auto exit_x = [&](int i) {
    return dx != 0.0 ? (gx0_ + (i + (sx > 0)) * cell_ - ox) * inv_dx : HUGE_VAL;
  };
  auto exit_y = [&](int i) {
    return dy != 0.0 ? (gy0_ + (i + (sy > 0)) * cell_ - oy) * inv_dy : HUGE_VAL;
  };
  auto locate = [&](double t, int* ix, int* iy) {
    *ix = std::clamp(FloorInt((ox + t * dx - gx0_) * inv_cell_), 0, nx_ - 1);
    *iy = std::clamp(FloorInt((oy + t * dy - gy0_) * inv_cell_), 0, ny_ - 1);
  };
  int ix, iy;
  locate(t0, &ix, &iy);
  double best = HUGE_VAL;
  int best_i = -1;
  for (;;) {
    const size_t c = static_cast<size_t>(iy) * nx_ + ix;
    const int k = skip_[c];
    if (k >= 2) {
      // Every cell within chessboard distance k - 1 is empty: leave that square at once.
      const double t = std::min(exit_x(ix + sx * (k - 1)), exit_y(iy + sy * (k - 1))) + 1e-9;
      if (t > t1) break;
      const int px = FloorInt((ox + t * dx - gx0_) * inv_cell_);
      const int py = FloorInt((oy + t * dy - gy0_) * inv_cell_);
      if (px < 0 || px >= nx_ || py < 0 || py >= ny_) break;
      ix = px;
      iy = py;
      continue;
    }
    for (std::uint32_t q = start_[c], e = start_[c + 1]; q < e; ++q) {
      const std::uint32_t i = items_[q];
      const double t = Intersect(prims_[i], ox, oy, dx, dy);
      if (t < best || (t == best && static_cast<int>(i) < best_i)) {
        best = t;
        best_i = static_cast<int>(i);
      }
    }
    const double tx = exit_x(ix), ty = exit_y(iy);
    const double exit = std::min(tx, ty);
    if (best <= exit || exit > t1) break;
    if (tx < ty) {
      ix += sx;
      if (ix < 0 || ix >= nx_) break;
    } else {
      iy += sy;
      if (iy < 0 || iy >= ny_) break;
    }
  }
  if (best > t_max) best_i = -1;
  return MakeHit(best, best_i);
}

template <typename HitFn>
Scan SemanticLaser::CastImpl(const Pose2& pose, std::mt19937_64* rng, const HitFn& hit_fn) const {
  Scan scan;
  scan.pose = pose;
  scan.options = options_;
  scan.beams.resize(options_.beams);
  const double ct = std::cos(pose.theta), st = std::sin(pose.theta);
  std::normal_distribution<double> noise(0.0, options_.noise_sigma);
  const bool noisy = rng != nullptr && options_.noise_sigma > 0.0;
  for (int i = 0; i < options_.beams; ++i) {
    Beam& b = scan.beams[i];
    b.angle = beam_angle_[i];
    // Beam direction = heading rotation applied to the beam's unit vector in the robot frame.
    const Point2 dir(ct * beam_cos_[i] - st * beam_sin_[i], st * beam_cos_[i] + ct * beam_sin_[i]);
    const RayHit h = hit_fn(i, dir);
    b.kind = h.kind;
    b.index = h.index;
    if (h.kind == HitKind::kNone) {
      b.range = HUGE_VAL;
      continue;
    }
    if (h.kind == HitKind::kObject) {
      const auto& obj = map_->objects()[h.index];
      b.type_id = obj.type_id;
      b.cls = obj.cls;
    }
    if (h.t < options_.range_min) {
      b.range = -HUGE_VAL;
      continue;
    }
    double r = h.t;
    if (noisy) r = std::clamp(r + noise(*rng), options_.range_min, options_.range_max);
    b.range = r;
  }
  return scan;
}

namespace {

// Per-thread scratch of the bucketed scan, reused across scans.
struct BucketScratch {
  std::vector<std::uint32_t> gathered;
  std::vector<std::uint8_t> seen;
  std::vector<std::int32_t> span_lo, span_hi;  // beam index range per gathered primitive
  std::vector<std::uint32_t> start, items, pos;
};

}  // namespace

Scan SemanticLaser::Cast(const Pose2& pose, std::mt19937_64* rng) const {
  const Point2 o = pose.position();
  const bool full_circle = options_.fov >= 2.0 * M_PI - 1e-12 && options_.beams > 1;
  if (!full_circle) {
    return CastImpl(pose, rng,
                    [&](int, const Point2& dir) { return Ray(o, dir, options_.range_max); });
  }
  // Bucketed scan: gather the primitives binned near the robot, keep those within range_max,
  // and list each under every beam its angular extent (padded by one beam) can reach. A beam
  // then tests only its own list, in primitive order, so results equal the brute force.
  thread_local BucketScratch s;
  const double R = options_.range_max;
  const int beams = options_.beams;
  const double inc = options_.Increment();
  s.gathered.clear();
  s.seen.assign(prims_.size(), 0);
  const int x0 = std::max(0, FloorInt((o.x() - R - gx0_) * inv_cell_));
  const int x1 = std::min(nx_ - 1, FloorInt((o.x() + R - gx0_) * inv_cell_));
  const int y0 = std::max(0, FloorInt((o.y() - R - gy0_) * inv_cell_));
  const int y1 = std::min(ny_ - 1, FloorInt((o.y() + R - gy0_) * inv_cell_));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      for (std::uint32_t q = start_[c]; q < start_[c + 1]; ++q) {
        const std::uint32_t i = items_[q];
        if (!s.seen[i]) {
          s.seen[i] = 1;
          s.gathered.push_back(i);
        }
      }
    }
  std::sort(s.gathered.begin(), s.gathered.end());
  s.span_lo.clear();
  s.span_hi.clear();
  const double base = pose.theta + options_.angle_min;
  size_t kept = 0;
  for (const std::uint32_t i : s.gathered) {
    const Prim& p = prims_[i];
    double lo, width;
    if (p.r2 >= 0.0) {
      const double cx = p.ax - o.x(), cy = p.ay - o.y();
      const double d = std::sqrt(cx * cx + cy * cy), r = std::sqrt(p.r2);
      if (d - r > R) continue;
      if (d <= r) {
        lo = 0.0;
        width = 2.0 * M_PI;
      } else {
        const double half = std::asin(r / d);
        lo = std::atan2(cy, cx) - half;
        width = 2.0 * half;
      }
    } else {
      const double ax = p.ax - o.x(), ay = p.ay - o.y();
      const double len2 = p.ex * p.ex + p.ey * p.ey;
      const double u = std::clamp(-(ax * p.ex + ay * p.ey) / len2, 0.0, 1.0);
      const double qx = ax + u * p.ex, qy = ay + u * p.ey;
      if (qx * qx + qy * qy > R * R) continue;
      const double fa = std::atan2(ay, ax), fb = std::atan2(ay + p.ey, ax + p.ex);
      double diff = fb - fa;  // the shorter arc from a to b, in [-pi, pi]
      if (diff > M_PI) diff -= 2.0 * M_PI;
      if (diff < -M_PI) diff += 2.0 * M_PI;
      if (std::abs(std::abs(diff) - M_PI) < 1e-9) {
        lo = 0.0;
        width = 2.0 * M_PI;  // origin on the segment's line between its ends
      } else {
        lo = diff >= 0.0 ? fa : fb;
        width = std::abs(diff);
      }
    }
    s.gathered[kept++] = i;
    if (width >= 2.0 * M_PI - 2.0 * inc) {
      s.span_lo.push_back(0);
      s.span_hi.push_back(beams - 1);
      continue;
    }
    double rel = std::fmod(lo - base, 2.0 * M_PI);
    if (rel < 0.0) rel += 2.0 * M_PI;
    const int i0 = FloorInt(rel / inc) - 1;
    const int i1 = FloorInt((rel + width) / inc) + 2;
    s.span_lo.push_back(i0);
    s.span_hi.push_back(i1);
  }
  s.gathered.resize(kept);
  // Beam lists in CSR form; spans may wrap around the circle (indices taken modulo beams).
  s.start.assign(beams + 1, 0);
  auto for_each_beam = [&](size_t k, auto&& fn) {
    const int lo = s.span_lo[k], hi = s.span_hi[k];
    if (hi - lo + 1 >= beams) {
      for (int b = 0; b < beams; ++b) fn(b);
      return;
    }
    int b = lo < 0 ? lo + beams : (lo >= beams ? lo - beams : lo);
    for (int n = hi - lo + 1; n > 0; --n) {
      fn(b);
      if (++b == beams) b = 0;
    }
  };
  for (size_t k = 0; k < kept; ++k) for_each_beam(k, [&](int b) { ++s.start[b + 1]; });
  for (int b = 0; b < beams; ++b) s.start[b + 1] += s.start[b];
  s.items.resize(s.start[beams]);
  s.pos.assign(s.start.begin(), s.start.end() - 1);
  for (size_t k = 0; k < kept; ++k) {
    const std::uint32_t prim = s.gathered[k];
    for_each_beam(k, [&](int b) { s.items[s.pos[b]++] = prim; });
  }
  return CastImpl(pose, rng, [&](int b, const Point2& dir) {
    double best = HUGE_VAL;
    int best_i = -1;
    for (std::uint32_t q = s.start[b]; q < s.start[b + 1]; ++q) {
      const std::uint32_t i = s.items[q];
      const double t = Intersect(prims_[i], o.x(), o.y(), dir.x(), dir.y());
      if (t < best) {  // lists are in primitive order: the first of equal t wins, as in brute force
        best = t;
        best_i = static_cast<int>(i);
      }
    }
    if (best > R) best_i = -1;
    return MakeHit(best, best_i);
  });
}

Scan SemanticLaser::CastBruteForce(const Pose2& pose, std::mt19937_64* rng) const {
  const Point2 o = pose.position();
  return CastImpl(
      pose, rng, [&](int, const Point2& dir) { return RayBruteForce(o, dir, options_.range_max); });
}

}  // namespace imaginav::sensing
