// Planar shapes of the map: exact circles and simple counter-clockwise polygons (boxes become
// 4-vertex polygons). Circles stay exact everywhere: in the ray caster (analytic intersection),
// in rasterisation (cell centre within r) and in distance queries, so sensing and ground truth
// see the same shape. Polygon predicates (simplicity, orientation, area, containment, distance)
// are computed with CGAL's Epick kernel in shape.cpp; this header stays free of CGAL so that
// modules outside world/ and sensing/ can use maps without compiling CGAL.
#pragma once

#include <string>
#include <vector>

#include "core/geometry.h"

namespace imaginav::world {

struct Shape {
  enum class Kind { kCircle, kPolygon };
  Kind kind = Kind::kPolygon;
  Point2 center{0.0, 0.0};       // circle centre [m]
  double radius = 0.0;           // circle radius [m]
  std::vector<Point2> vertices;  // polygon: simple, counter-clockwise, no repeated last vertex

  static Shape Circle(const Point2& c, double r);
  static Shape Box(double xmin, double ymin, double xmax, double ymax);
  static Shape Polygon(std::vector<Point2> vertices);

  Box2 Bounds() const;
  double Area() const;
  // Boundary counts as inside.
  bool Contains(const Point2& p) const;
  // Euclidean distance from p to the shape; 0 when p is inside or on the boundary.
  double Distance(const Point2& p) const;
  // The shape moved from an object frame into the map frame by `pose`.
  Shape Transformed(const Pose2& pose) const;
  std::string KindName() const { return kind == Kind::kCircle ? "circle" : "polygon"; }
};

// Euclidean distance between two shapes; 0 when they touch or overlap. Exact predicates decide
// whether polygon edges cross or one polygon holds the other.
double ShapeDistance(const Shape& a, const Shape& b);

// The convex hull of the points, counter-clockwise (CGAL); fewer than 3 points when they are
// all on one line.
std::vector<Point2> ConvexHull(const std::vector<Point2>& points);

// A simple polygon as convex pieces of at most `max_vertices` vertices each (>= 3), counter-
// clockwise, whose union is the polygon (CGAL's optimal convex partition, then fans): how a
// footprint is given to a physics engine that takes only small convex polygons (Box2D: 8).
std::vector<std::vector<Point2>> ConvexPieces(const std::vector<Point2>& polygon,
                                              size_t max_vertices);

// Polygon checks used by the loader (CGAL predicates).
bool IsSimplePolygon(const std::vector<Point2>& v);
double SignedArea(const std::vector<Point2>& v);  // > 0 when counter-clockwise

}  // namespace imaginav::world
