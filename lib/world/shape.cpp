#include "world/shape.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace imaginav::world {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = K::Point_2;

std::vector<CPoint> ToCgal(const std::vector<Point2>& v) {
  std::vector<CPoint> out;
  out.reserve(v.size());
  for (const auto& p : v) out.emplace_back(p.x(), p.y());
  return out;
}

}  // namespace

Shape Shape::Circle(const Point2& c, double r) {
  Shape s;
  s.kind = Kind::kCircle;
  s.center = c;
  s.radius = r;
  return s;
}

Shape Shape::Box(double xmin, double ymin, double xmax, double ymax) {
  return Polygon({{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}});
}

Shape Shape::Polygon(std::vector<Point2> vertices) {
  Shape s;
  s.kind = Kind::kPolygon;
  s.vertices = std::move(vertices);
  return s;
}

Box2 Shape::Bounds() const {
  if (kind == Kind::kCircle)
    return {center - Point2::Constant(radius), center + Point2::Constant(radius)};
  Box2 b = Box2::Empty();
  for (const auto& p : vertices) b.Extend(p);
  return b;
}

double Shape::Area() const {
  return kind == Kind::kCircle ? M_PI * radius * radius : SignedArea(vertices);
}

bool Shape::Contains(const Point2& p) const {
  if (kind == Kind::kCircle) return (p - center).squaredNorm() <= radius * radius;
  if (!Bounds().Contains(p)) return false;
  const auto poly = ToCgal(vertices);
  return CGAL::bounded_side_2(poly.begin(), poly.end(), CPoint(p.x(), p.y()), K()) !=
         CGAL::ON_UNBOUNDED_SIDE;
}

double Shape::Distance(const Point2& p) const {
  if (kind == Kind::kCircle) return std::max(0.0, (p - center).norm() - radius);
  if (Contains(p)) return 0.0;
  const CPoint q(p.x(), p.y());
  double best = HUGE_VAL;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Point2& a = vertices[i];
    const Point2& b = vertices[(i + 1) % vertices.size()];
    const K::Segment_2 seg(CPoint(a.x(), a.y()), CPoint(b.x(), b.y()));
    best = std::min(best, CGAL::to_double(CGAL::squared_distance(q, seg)));
  }
  return std::sqrt(best);
}

Shape Shape::Transformed(const Pose2& pose) const {
  Shape s = *this;
  if (kind == Kind::kCircle) {
    s.center = pose.Transform(center);
  } else {
    for (auto& v : s.vertices) v = pose.Transform(v);
  }
  return s;
}

namespace {

K::Segment_2 Edge(const std::vector<Point2>& v, size_t i) {
  const Point2& a = v[i];
  const Point2& b = v[(i + 1) % v.size()];
  return {CPoint(a.x(), a.y()), CPoint(b.x(), b.y())};
}

double PolygonDistance(const Shape& a, const Shape& b) {
  // One polygon inside the other: no edges cross, but a vertex of it is contained.
  if (a.Bounds().Intersects(b.Bounds()) &&
      (a.Contains(b.vertices.front()) || b.Contains(a.vertices.front())))
    return 0.0;
  double best = HUGE_VAL;
  for (size_t i = 0; i < a.vertices.size(); ++i) {
    const K::Segment_2 ea = Edge(a.vertices, i);
    for (size_t j = 0; j < b.vertices.size(); ++j) {
      const K::Segment_2 eb = Edge(b.vertices, j);
      if (CGAL::do_intersect(ea, eb)) return 0.0;
      best = std::min(best, CGAL::to_double(CGAL::squared_distance(ea, eb)));
    }
  }
  return std::sqrt(best);
}

}  // namespace

double ShapeDistance(const Shape& a, const Shape& b) {
  using Kind = Shape::Kind;
  if (a.kind == Kind::kCircle && b.kind == Kind::kCircle)
    return std::max(0.0, (a.center - b.center).norm() - a.radius - b.radius);
  if (a.kind == Kind::kCircle) return std::max(0.0, b.Distance(a.center) - a.radius);
  if (b.kind == Kind::kCircle) return std::max(0.0, a.Distance(b.center) - b.radius);
  return PolygonDistance(a, b);
}

std::vector<Point2> ConvexHull(const std::vector<Point2>& points) {
  const auto in = ToCgal(points);
  std::vector<CPoint> hull;
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull), K());
  std::vector<Point2> out;
  out.reserve(hull.size());
  for (const auto& p : hull) out.emplace_back(p.x(), p.y());
  return out;
}

std::vector<std::vector<Point2>> ConvexPieces(const std::vector<Point2>& polygon,
                                              size_t max_vertices) {
  IMAGINAV_CHECK(max_vertices >= 3, "a convex piece has at least 3 vertices");
  std::vector<Point2> ccw = polygon;
  if (SignedArea(ccw) < 0) std::reverse(ccw.begin(), ccw.end());
  std::vector<std::vector<Point2>> convex;
  if (ConvexHull(ccw).size() == ccw.size()) {
    convex.push_back(ccw);
  } else {
    // CGAL's optimal convex partition: the fewest convex pieces whose union is the polygon.
    using Traits = CGAL::Partition_traits_2<K>;
    std::vector<Traits::Point_2> in;
    in.reserve(ccw.size());
    for (const auto& p : ccw) in.emplace_back(p.x(), p.y());
    std::vector<Traits::Polygon_2> parts;
    CGAL::optimal_convex_partition_2(in.begin(), in.end(), std::back_inserter(parts), Traits());
    for (const auto& part : parts) {
      std::vector<Point2> v;
      for (auto it = part.vertices_begin(); it != part.vertices_end(); ++it)
        v.emplace_back(it->x(), it->y());
      convex.push_back(std::move(v));
    }
  }
  // A convex piece with too many vertices: a fan of pieces from its first vertex.
  std::vector<std::vector<Point2>> out;
  for (const auto& v : convex) {
    if (v.size() <= max_vertices) {
      out.push_back(v);
      continue;
    }
    for (size_t a = 1; a + 1 < v.size(); a += max_vertices - 2) {
      std::vector<Point2> piece = {v[0]};
      for (size_t k = a; k < v.size() && k <= a + max_vertices - 2; ++k) piece.push_back(v[k]);
      if (piece.size() >= 3) out.push_back(std::move(piece));
    }
  }
  return out;
}

bool IsSimplePolygon(const std::vector<Point2>& v) {
  const auto poly = ToCgal(v);
  return CGAL::is_simple_2(poly.begin(), poly.end(), K());
}

double SignedArea(const std::vector<Point2>& v) {
  const auto poly = ToCgal(v);
  return CGAL::to_double(CGAL::polygon_area_2(poly.begin(), poly.end(), K()));
}

}  // namespace imaginav::world
