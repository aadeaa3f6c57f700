#include "world/map_writer.h"

#include <yaml-cpp/yaml.h>

#include "core/io.h"

namespace imaginav::world {
namespace {

std::string Num(double v) { return FormatDouble(v); }

std::string Quoted(const std::string& s) {
  YAML::Emitter e;
  e << s;
  return e.c_str();
}

// A 4-vertex polygon that is the box [min, max], counter-clockwise from (min.x, min.y).
bool IsBox(const Shape& s) {
  if (s.kind != Shape::Kind::kPolygon || s.vertices.size() != 4) return false;
  const Box2 b = s.Bounds();
  const Shape box = Shape::Box(b.min.x(), b.min.y(), b.max.x(), b.max.y());
  return box.vertices == s.vertices;
}

std::string PointYaml(const Point2& p) { return "[" + Num(p.x()) + ", " + Num(p.y()) + "]"; }
std::string PoseYaml(const Pose2& p) {
  return "[" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.theta) + "]";
}

}  // namespace

std::string ShapeYaml(const Shape& s) {
  if (s.kind == Shape::Kind::kCircle)
    return "{circle: [" + Num(s.center.x()) + ", " + Num(s.center.y()) + ", " + Num(s.radius) +
           "]}";
  if (IsBox(s)) {
    const Box2 b = s.Bounds();
    return "{box: [" + Num(b.min.x()) + ", " + Num(b.min.y()) + ", " + Num(b.max.x()) + ", " +
           Num(b.max.y()) + "]}";
  }
  std::string out = "{polygon: [";
  for (size_t i = 0; i < s.vertices.size(); ++i) out += (i ? ", " : "") + PointYaml(s.vertices[i]);
  return out + "]}";
}

std::string MapYaml(const MapSpec& spec) {
  std::string out;
  for (const auto& c : spec.comments) out += "# " + c + "\n";
  out += "name: " + Quoted(spec.name) + "\n";
  if (!spec.role.empty()) out += "role: " + spec.role + "\n";
  out += "catalog: " + Quoted(spec.catalog) + "\n";
  out += "bounds: [" + Num(spec.bounds.min.x()) + ", " + Num(spec.bounds.min.y()) + ", " +
         Num(spec.bounds.max.x()) + ", " + Num(spec.bounds.max.y()) + "]\n";
  out += "walls:\n";
  for (const auto& w : spec.walls) out += "  - " + ShapeYaml(w) + "\n";
  if (spec.walls.empty()) out.replace(out.size() - 1, 1, " []\n");
  out += "objects:\n";
  for (const auto& [type, pose] : spec.objects)
    out += "  - {type: " + Quoted(type) + ", pose: " + PoseYaml(pose) + "}\n";
  if (spec.objects.empty()) out.replace(out.size() - 1, 1, " []\n");
  if (!spec.paths.empty()) {
    out += "paths:\n";
    for (const auto& p : spec.paths) {
      out += "  - name: " + Quoted(p.name) + "\n    start: " + PoseYaml(p.start) + "\n    goals: [";
      for (size_t i = 0; i < p.goals.size(); ++i) out += (i ? ", " : "") + PointYaml(p.goals[i]);
      out += "]\n";
    }
  }
  return out;
}

MapSpec SpecOf(const Map& map, const std::string& catalog) {
  MapSpec spec;
  spec.name = map.name();
  spec.role = map.role();
  spec.catalog = catalog;
  spec.bounds = map.bounds();
  spec.walls = map.walls();
  for (const auto& o : map.objects()) spec.objects.emplace_back(o.type, o.pose);
  spec.paths = map.paths();
  return spec;
}

}  // namespace imaginav::world
