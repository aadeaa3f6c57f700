#include "sensing/semantic_laser.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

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

template <bool kBrute>
Scan SemanticLaser::CastImpl(const Pose2& pose, std::mt19937_64* rng) const {
  Scan scan;
  scan.pose = pose;
  scan.options = options_;
  scan.beams.resize(options_.beams);
  const Point2 origin = pose.position();
  const double ct = std::cos(pose.theta), st = std::sin(pose.theta);
  std::normal_distribution<double> noise(0.0, options_.noise_sigma);
  const bool noisy = rng != nullptr && options_.noise_sigma > 0.0;
  for (int i = 0; i < options_.beams; ++i) {
    Beam& b = scan.beams[i];
    b.angle = beam_angle_[i];
    // Beam direction = heading rotation applied to the beam's unit vector in the robot frame.
    const Point2 dir(ct * beam_cos_[i] - st * beam_sin_[i], st * beam_cos_[i] + ct * beam_sin_[i]);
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
