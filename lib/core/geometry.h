// Planar poses and points in the map frame: x right, y up, theta counter-clockwise from +x [rad].
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace imaginav {

using Point2 = Eigen::Vector2d;

struct Pose2 {
  double x = 0.0;      // [m]
  double y = 0.0;      // [m]
  double theta = 0.0;  // [rad]

  Point2 position() const { return {x, y}; }
  // Maps a point from this pose's frame into the parent frame.
  Point2 Transform(const Point2& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
};

// Wraps an angle into (-pi, pi].
inline double NormalizeAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

// Index of the point of `points` nearest to p (the first of equals); 0 for an empty list.
inline size_t NearestIndex(const std::vector<Point2>& points, const Point2& p) {
  size_t k = 0;
  double best = HUGE_VAL;
  for (size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - p).squaredNorm();
    if (d < best) {
      best = d;
      k = i;
    }
  }
  return k;
}

// Axis-aligned box [min, max] in the plane.
struct Box2 {
  Point2 min{0.0, 0.0};
  Point2 max{0.0, 0.0};
  bool Contains(const Point2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  bool ContainsBox(const Box2& b) const { return Contains(b.min) && Contains(b.max); }
  bool Intersects(const Box2& b) const {
    return b.min.x() <= max.x() && b.max.x() >= min.x() && b.min.y() <= max.y() &&
           b.max.y() >= min.y();
  }
  void Extend(const Point2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  static Box2 Empty() { return {Point2::Constant(HUGE_VAL), Point2::Constant(-HUGE_VAL)}; }
};

}  // namespace imaginav
