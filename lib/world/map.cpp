#include "world/map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/io.h"
#include "core/robot.h"
#include "core/yaml_reader.h"

namespace imaginav::world {
namespace fs = std::filesystem;

const char* ClassName(ObjectClass c) { return c == ObjectClass::kTable ? "table" : "chair"; }

bool IsMapRole(const std::string& role) {
  return role == "train" || role == "dev" || role == "test" || role == "heldout";
}

namespace {

// Parses one shape entry {box: [...]} | {circle: [...]} | {polygon: [[x, y], ...]}.
Shape ParseShape(const YamlReader& r, std::vector<std::string>* warnings) {
  if (!r.node().IsMap() || r.node().size() != 1)
    r.Fail(
        "expected one of {box: [xmin, ymin, xmax, ymax]}, {circle: [cx, cy, r]}, "
        "{polygon: [[x, y], ...]}");
  const std::string kind = r.KeyText(r.node().begin()->first);
  const YamlReader v = r[kind];
  if (kind == "box") {
    const auto b = v.AsDoubles(4);
    if (!(b[2] > b[0] && b[3] > b[1])) v.Fail("zero-area box (needs xmax > xmin and ymax > ymin)");
    return Shape::Box(b[0], b[1], b[2], b[3]);
  }
  if (kind == "circle") {
    const auto c = v.AsDoubles(3);
    if (!(c[2] > 0.0)) v.Fail("zero-area circle (radius must be > 0)");
    return Shape::Circle({c[0], c[1]}, c[2]);
  }
  if (kind == "polygon") {
    v.RequireSequence();
    if (v.size() < 3) v.Fail("a polygon needs at least 3 points, got " + std::to_string(v.size()));
    std::vector<Point2> pts;
    for (size_t i = 0; i < v.size(); ++i) {
      const auto xy = v[i].AsDoubles(2);
      pts.emplace_back(xy[0], xy[1]);
    }
    // All points on one line: zero area (a crossed polygon may also sum to zero area, but it
    // is reported as not simple).
    bool collinear = true;
    for (size_t i = 2; i < pts.size() && collinear; ++i) {
      const Point2 a = pts[1] - pts[0], b = pts[i] - pts[0];
      collinear = std::abs(a.x() * b.y() - a.y() * b.x()) < 1e-12;
    }
    if (collinear) v.Fail("zero-area polygon");
    if (!IsSimplePolygon(pts)) v.Fail("polygon is not simple (edges cross or touch)");
    const double area = SignedArea(pts);
    if (area < 0.0) {
      std::reverse(pts.begin(), pts.end());
      if (warnings)
        warnings->push_back(r.file() + ": " + v.Where() +
                            ": polygon is clockwise; reversed to counter-clockwise");
    }
    return Shape::Polygon(std::move(pts));
  }
  r.FailValue("'" + kind + "'", "unknown shape kind (expected box, circle or polygon)");
}

std::vector<Shape> ParseShapes(const YamlReader& r, std::vector<std::string>* warnings) {
  r.RequireSequence();
  std::vector<Shape> out;
  for (size_t i = 0; i < r.size(); ++i) out.push_back(ParseShape(r[i], warnings));
  return out;
}

Pose2 ParsePose(const YamlReader& r) {
  const auto p = r.AsDoubles(3);
  return {p[0], p[1], p[2]};
}

Point2 ParsePoint(const YamlReader& r) {
  const auto p = r.AsDoubles(2);
  return {p[0], p[1]};
}

std::string PointText(const Point2& p) {
  return "[" + FormatValue(p.x()) + ", " + FormatValue(p.y()) + "]";
}

Object MakeObject(int index, const ObjectType& type, const Pose2& pose) {
  Object obj;
  obj.index = index;
  obj.type = type.name;
  obj.type_id = type.id;
  obj.cls = type.cls;
  obj.pose = pose;
  obj.bounds = Box2::Empty();
  for (const auto& s : type.legs) obj.legs.push_back(s.Transformed(pose));
  for (const auto& s : type.top) obj.top.push_back(s.Transformed(pose));
  for (const auto* list : {&obj.legs, &obj.top})
    for (const auto& s : *list) {
      const Box2 sb = s.Bounds();
      obj.bounds.Extend(sb.min);
      obj.bounds.Extend(sb.max);
    }
  return obj;
}

}  // namespace

const char* const kSafeNameRule =
    "must be letters, digits, '_', '-' or '.', not start with '.', not contain '__' and be at "
    "most 100 characters (names become file names and episode keys)";

bool IsSafeName(const std::string& n) {
  return !n.empty() && n.size() <= 100 && n[0] != '.' && n.find("__") == std::string::npos &&
         std::all_of(n.begin(), n.end(), [](char ch) {
           return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' ||
                  ch == '.';
         });
}

Catalog Catalog::Load(const std::string& path, std::vector<std::string>* warnings) {
  Catalog cat;
  cat.file = path;
  const YamlReader root(path, LoadYamlFile(path));
  root.RequireMap();
  std::map<int, std::string> ids;
  for (const auto& kv : root.node()) {
    const std::string name = root.KeyText(kv.first);
    const YamlReader t = root[name];
    if (!IsSafeName(name))
      throw ValidationError(path, "catalog type", name, std::string("type name ") + kSafeNameRule);
    t.RequireKnownKeys({"class", "id", "top", "legs"});
    ObjectType type;
    type.name = name;
    type.id = t["id"].AsInt32();
    if (type.id <= 0 || type.id > 250) t["id"].Fail("type id must be in [1, 250]");
    if (ids.count(type.id)) t["id"].Fail("type id already used by '" + ids[type.id] + "'");
    ids[type.id] = name;
    const std::string cls = t["class"].AsString();
    if (cls == "table") {
      type.cls = ObjectClass::kTable;
    } else if (cls == "chair") {
      type.cls = ObjectClass::kChair;
    } else {
      t["class"].Fail("unknown class (expected table or chair)");
    }
    if (t.Has("top")) type.top = ParseShapes(t["top"], warnings);
    type.legs = ParseShapes(t["legs"], warnings);
    if (type.legs.empty()) t["legs"].Fail("an object type needs at least one leg");
    cat.types[name] = std::move(type);
  }
  if (cat.types.empty()) root.Fail("catalog holds no object types");
  return cat;
}

bool Object::LegsContain(const Point2& p) const {
  return std::any_of(legs.begin(), legs.end(), [&](const Shape& s) { return s.Contains(p); });
}
bool Object::TopContains(const Point2& p) const {
  return std::any_of(top.begin(), top.end(), [&](const Shape& s) { return s.Contains(p); });
}
bool Object::FootprintContains(const Point2& p) const {
  return bounds.Contains(p) && (LegsContain(p) || TopContains(p));
}
double Object::LegDistance(const Point2& p) const {
  double d = HUGE_VAL;
  for (const auto& s : legs) d = std::min(d, s.Distance(p));
  return d;
}
double Object::TopDistance(const Point2& p) const {
  double d = HUGE_VAL;
  for (const auto& s : top) d = std::min(d, s.Distance(p));
  return d;
}

const MapPath* Map::FindPath(const std::string& name) const {
  for (const auto& p : paths_)
    if (p.name == name) return &p;
  return nullptr;
}

double Map::ObstacleDistance(const Point2& p) const {
  double d = HUGE_VAL;
  for (const auto& w : walls_) d = std::min(d, w.Distance(p));
  for (const auto& o : objects_) d = std::min(d, o.LegDistance(p));
  return d;
}

double Map::TopDistance(const Point2& p) const {
  double d = HUGE_VAL;
  for (const auto& o : objects_) d = std::min(d, o.TopDistance(p));
  return d;
}

std::string Map::Blocker(const Point2& p, double radius, bool tops) const {
  for (size_t i = 0; i < walls_.size(); ++i)
    if (walls_[i].Distance(p) <= radius) return "wall " + std::to_string(i);
  for (const auto& o : objects_) {
    if (o.LegDistance(p) <= radius)
      return "a leg of object " + std::to_string(o.index) + " (" + o.type + ")";
    if (tops && o.TopDistance(p) <= radius)
      return "the top of object " + std::to_string(o.index) + " (" + o.type + ")";
  }
  return "";
}

std::string Map::RobotPoseProblem(const Point2& p, double radius) const {
  if (!bounds_.Contains(p)) return "pose is outside the map bounds";
  const std::string blocker = Blocker(p, radius, false);
  if (!blocker.empty()) return "robot (radius " + FormatValue(radius) + " m) overlaps " + blocker;
  return "";
}

std::string Map::StartProblem(const Point2& p, double radius) const {
  std::string problem = RobotPoseProblem(p, radius);
  if (!problem.empty()) return problem;
  const std::string top = Blocker(p);
  return top.empty() ? "" : "the start lies under " + top;
}

std::string Map::GoalProblem(const Point2& p) const {
  if (!bounds_.Contains(p)) return "outside the map bounds";
  const std::string blocker = Blocker(p);
  return blocker.empty() ? "" : "lies inside " + blocker;
}

namespace {

void ThrowIfProblem(const std::string& file, const std::string& field, const Pose2& pose,
                    const std::string& problem) {
  if (problem.empty()) return;
  throw ValidationError(
      file, field, FormatValue(pose.x) + "," + FormatValue(pose.y) + "," + FormatValue(pose.theta),
      problem);
}

}  // namespace

void Map::CheckRobotPose(const Pose2& pose, double radius, const std::string& field) const {
  ThrowIfProblem(file_, field, pose, RobotPoseProblem(pose.position(), radius));
}

void Map::CheckStart(const Pose2& pose, double radius, const std::string& field) const {
  ThrowIfProblem(file_, field, pose, StartProblem(pose.position(), radius));
}

void Map::CheckGoal(const Point2& goal, const std::string& field) const {
  const std::string problem = GoalProblem(goal);
  if (!problem.empty())
    throw ValidationError(file_, field, FormatValue(goal.x()) + "," + FormatValue(goal.y()),
                          problem);
}

void Map::Finish() {
  const std::string value = FormatValue(bounds_.min.x()) + "," + FormatValue(bounds_.min.y()) +
                            "," + FormatValue(bounds_.max.x()) + "," + FormatValue(bounds_.max.y());
  for (double c : {bounds_.min.x(), bounds_.min.y(), bounds_.max.x(), bounds_.max.y()})
    if (!(std::abs(c) <= kMaxMapCoordinate))
      throw ValidationError(
          file_, "bounds", value,
          "coordinates must lie within " + FormatValue(kMaxMapCoordinate) + " m of the origin");
  const double cells =
      (bounds_.max.x() - bounds_.min.x()) * (bounds_.max.y() - bounds_.min.y()) / (0.05 * 0.05);
  if (cells > kMaxMapCells)
    throw ValidationError(file_, "bounds", value,
                          "the map would be " + FormatValue(std::round(cells)) +
                              " cells of 0.05 m, more than the limit of " +
                              FormatValue(kMaxMapCells) + " (200 m x 200 m)");
  const Box2 allowed{bounds_.min - Point2(kWallMargin, kWallMargin),
                     bounds_.max + Point2(kWallMargin, kWallMargin)};
  extent_ = bounds_;
  for (size_t i = 0; i < walls_.size(); ++i) {
    const Box2 b = walls_[i].Bounds();
    if (!allowed.ContainsBox(b))
      throw ValidationError(
          file_, "walls[" + std::to_string(i) + "]", "",
          "wall reaches more than " + FormatValue(kWallMargin) + " m outside the bounds " + value);
    extent_.Extend(b.min);
    extent_.Extend(b.max);
  }
}

Map Map::Load(const std::string& path) { return Parse(ReadInput(path), path); }

Map Map::Parse(const std::string& text, const std::string& path, const Catalog* catalog) {
  Map m;
  m.file_ = path;
  const YamlReader root(path, ParseYamlText(text, path));
  root.RequireKnownKeys({"name", "role", "catalog", "bounds", "walls", "objects", "paths"});
  m.name_ = root.Has("name") ? root["name"].AsString() : fs::path(path).stem().string();
  if (!IsSafeName(m.name_)) {
    if (root.Has("name")) root["name"].Fail(std::string("map name ") + kSafeNameRule);
    throw ValidationError(
        path, "name", m.name_,
        std::string("the map's name (the file's stem) ") + kSafeNameRule + "; give a `name:`");
  }
  m.role_ = root.Has("role") ? root["role"].AsString() : "";
  if (!m.role_.empty() && !IsMapRole(m.role_))
    root["role"].Fail("unknown role (expected train, dev, test or heldout)");

  const YamlReader cat_entry = root["catalog"];
  // Relative to the folder the map file really is in, so that a map written through a
  // symlinked folder finds its catalog by whichever path it is loaded.
  fs::path dir = fs::path(path).parent_path();
  std::error_code ec;
  if (!dir.empty() && fs::is_directory(dir, ec)) {
    const fs::path real = fs::weakly_canonical(dir, ec);
    if (!ec && real != fs::absolute(dir).lexically_normal()) dir = real;
  }
  const std::string cat_path = (dir / cat_entry.AsString()).lexically_normal().string();
  if (!catalog && !fs::exists(cat_path))
    cat_entry.FailValue("'" + cat_entry.AsString() + "'",
                        "catalog file not found (resolved to " + cat_path + ")");
  m.catalog_ = catalog ? *catalog : Catalog::Load(cat_path, &m.warnings_);
  m.catalog_file_ = cat_path;

  const auto b = root["bounds"].AsDoubles(4);
  if (!(b[2] > b[0] && b[3] > b[1])) root["bounds"].Fail("bounds need xmax > xmin and ymax > ymin");
  m.bounds_ = {{b[0], b[1]}, {b[2], b[3]}};

  if (root.Has("walls")) m.walls_ = ParseShapes(root["walls"], &m.warnings_);

  if (root.Has("objects")) {
    const YamlReader objs = root["objects"].RequireSequence();
    for (size_t i = 0; i < objs.size(); ++i) {
      const YamlReader o = objs[i].RequireMap();
      o.RequireKnownKeys({"type", "pose"});
      const YamlReader type_entry = o["type"];
      const std::string type = type_entry.AsString();
      const auto it = m.catalog_.types.find(type);
      if (it == m.catalog_.types.end())
        type_entry.Fail("unknown object type (not in catalog " + cat_path + ")");
      Object obj = MakeObject(static_cast<int>(i), it->second, ParsePose(o["pose"]));
      if (!m.bounds_.ContainsBox(obj.bounds))
        o["pose"].Fail("object (" + type + ") extends outside bounds");
      m.objects_.push_back(std::move(obj));
    }
  }

  m.Finish();

  if (root.Has("paths")) {
    const YamlReader paths = root["paths"].RequireSequence();
    for (size_t i = 0; i < paths.size(); ++i) {
      const YamlReader pr = paths[i].RequireMap();
      pr.RequireKnownKeys({"name", "start", "goals"});
      MapPath p;
      p.name = pr["name"].AsString();
      if (!IsSafeName(p.name)) pr["name"].Fail(std::string("path name ") + kSafeNameRule);
      if (m.FindPath(p.name)) pr["name"].Fail("duplicate path name");
      p.start = ParsePose(pr["start"]);
      const YamlReader goals = pr["goals"].RequireSequence();
      if (goals.size() == 0) goals.Fail("a path needs at least one goal");
      for (size_t g = 0; g < goals.size(); ++g) p.goals.push_back(ParsePoint(goals[g]));
      // The shared validator: the start for the default robot (an episode checks its own robot
      // again), every goal as a goal.
      const std::string start = m.StartProblem(p.start.position(), RobotDescription{}.radius);
      if (!start.empty()) pr["start"].FailValue(PointText(p.start.position()), "start: " + start);
      for (size_t g = 0; g < goals.size(); ++g) {
        const std::string goal = m.GoalProblem(p.goals[g]);
        if (!goal.empty()) goals[g].FailValue(PointText(p.goals[g]), "goal " + goal);
      }
      m.paths_.push_back(std::move(p));
    }
  }
  return m;
}

Map Map::FromParts(std::string name, const Box2& bounds, std::vector<Shape> walls,
                   const Catalog& catalog,
                   const std::vector<std::pair<std::string, Pose2>>& objects,
                   std::vector<MapPath> paths) {
  if (!IsSafeName(name))
    throw ValidationError("(generated map)", "name", name,
                          std::string("map name ") + kSafeNameRule);
  for (const auto& p : paths)
    if (!IsSafeName(p.name))
      throw ValidationError("(generated " + name + ")", "paths", p.name,
                            std::string("path name ") + kSafeNameRule);
  Map m;
  m.file_ = "(generated " + name + ")";
  m.name_ = std::move(name);
  m.bounds_ = bounds;
  m.walls_ = std::move(walls);
  m.catalog_ = catalog;
  for (const auto& [type, pose] : objects) {
    const auto it = catalog.types.find(type);
    if (it == catalog.types.end())
      throw ValidationError(m.file_, "objects", type, "unknown object type");
    Object obj = MakeObject(static_cast<int>(m.objects_.size()), it->second, pose);
    m.objects_.push_back(std::move(obj));
  }
  m.paths_ = std::move(paths);
  m.Finish();
  return m;
}

}  // namespace imaginav::world
