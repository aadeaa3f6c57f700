#include "sensing/semantic_laser.h"

#include <algorithm>
#include <cmath>

#include "core/options.h"

namespace imaginav::sensing {

using world::Map;
using world::Shape;

double LaserOptions::Increment() const {
  if (beams <= 1) return 0.0;
  return fov >= 2.0 * M_PI - 1e-12 ? fov / beams : fov / (beams - 1);
}

void LaserOptions::Validate() const {
  const std::string o = "laser options";
  RequireIntRange(o, "beams", beams, 1, 100000);
  RequireRange(o, "angle_min", angle_min, -2.0 * M_PI, 2.0 * M_PI);
  RequirePositive(o, "fov", fov);
  RequireRange(o, "fov", fov, 0.0, 2.0 * M_PI + 1e-9);
  RequireRange(o, "range_max", range_max, 1e-6, 1000.0);
  RequireNonNegative(o, "range_min", range_min);
  if (!(range_min < range_max))
    throw ValidationError(o, "range_min", FormatValue(range_min), "must be < range_max");
  RequireRange(o, "noise_sigma", noise_sigma, 0.0, 1.0);
}

std::string Beam::HitName() const {
  switch (kind) {
    case HitKind::kNone: return "none";
    case HitKind::kWall: return "wall";
    case HitKind::kObject: return world::ClassName(cls);
  }
  return "none";
}

namespace {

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
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((b.max.x() + pad - gx0_) * inv_cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.min.y() - pad - gy0_) * inv_cell_)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((b.max.y() + pad - gy0_) * inv_cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) bins[static_cast<size_t>(y) * nx_ + x].push_back(i);
  }
  start_.assign(bins.size() + 1, 0);
  for (size_t c = 0; c < bins.size(); ++c) start_[c + 1] = start_[c] + bins[c].size();
  items_.reserve(start_.back());
  for (const auto& b : bins) items_.insert(items_.end(), b.begin(), b.end());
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
  // Clip the ray to the grid box (slabs).
  double t0 = 0.0, t1 = t_max;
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
  const double px = ox + t0 * dx, py = oy + t0 * dy;
  int ix = std::clamp(static_cast<int>(std::floor((px - gx0_) * inv_cell_)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor((py - gy0_) * inv_cell_)), 0, ny_ - 1);
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double tdx = dx != 0.0 ? cell_ / std::abs(dx) : HUGE_VAL;
  const double tdy = dy != 0.0 ? cell_ / std::abs(dy) : HUGE_VAL;
  double tx = dx != 0.0 ? (gx0_ + (ix + (sx > 0)) * cell_ - ox) / dx : HUGE_VAL;
  double ty = dy != 0.0 ? (gy0_ + (iy + (sy > 0)) * cell_ - oy) / dy : HUGE_VAL;
  double best = HUGE_VAL;
  int best_i = -1;
  for (;;) {
    const size_t c = static_cast<size_t>(iy) * nx_ + ix;
    for (std::uint32_t k = start_[c], e = start_[c + 1]; k < e; ++k) {
      const std::uint32_t i = items_[k];
      const double t = Intersect(prims_[i], ox, oy, dx, dy);
      if (t < best || (t == best && static_cast<int>(i) < best_i)) {
        best = t;
        best_i = static_cast<int>(i);
      }
    }
    const double exit = std::min(tx, ty);
    if (best <= exit || exit > t1) break;
    if (tx < ty) {
      ix += sx;
      tx += tdx;
      if (ix < 0 || ix >= nx_) break;
    } else {
      iy += sy;
      ty += tdy;
      if (iy < 0 || iy >= ny_) break;
    }
  }
  if (best > t_max) best_i = -1;
  return MakeHit(best, best_i);
}

template <bool kBrute>
Scan SemanticLaser::CastImpl(const Pose2& pose, std::mt19937_64* rng) const {
  Scan scan;
  scan.pose = pose;
  scan.options = options_;
  scan.beams.resize(options_.beams);
  const double inc = options_.Increment();
  const Point2 origin = pose.position();
  std::normal_distribution<double> noise(0.0, options_.noise_sigma);
  const bool noisy = rng != nullptr && options_.noise_sigma > 0.0;
  for (int i = 0; i < options_.beams; ++i) {
    Beam& b = scan.beams[i];
    b.angle = options_.angle_min + i * inc;
    const double a = pose.theta + b.angle;
    const Point2 dir(std::cos(a), std::sin(a));
    const RayHit h = kBrute ? RayBruteForce(origin, dir, options_.range_max)
                            : Ray(origin, dir, options_.range_max);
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

Scan SemanticLaser::Cast(const Pose2& pose, std::mt19937_64* rng) const {
  return CastImpl<false>(pose, rng);
}
Scan SemanticLaser::CastBruteForce(const Pose2& pose, std::mt19937_64* rng) const {
  return CastImpl<true>(pose, rng);
}

}  // namespace imaginav::sensing
