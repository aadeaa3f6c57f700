#include "scenario/generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/error.h"
#include "core/io.h"
#include "core/options.h"
#include "mapping/layered_costmap.h"
#include "planning/planners.h"
#include "world/map_writer.h"
#include "world/raster.h"

namespace imaginav::scenario {
namespace fs = std::filesystem;
using world::Catalog;
using world::Map;
using world::ObjectClass;
using world::ObjectType;
using world::Shape;

void GeneratorOptions::Declare(OptionTable& t) {
  t.Enum("role", role, {"train", "dev", "test", "heldout"}, "role written into the maps")
      .Number("room_min", room_min, "m", Range::Closed(3.0, 100.0), "shortest room side")
      .Number("room_max", room_max, "m", Range::Closed(3.0, 100.0),
              "longest room side; >= room_min")
      .Number("partition_share", partition_share, "", Range::Closed(0.0, 1.0),
              "probability of a partition wall with a doorway")
      .Number("doorway", doorway, "m", Range::Closed(0.6, 5.0), "doorway width")
      .Number("density", density, "", Range::Closed(0.0, 0.6),
              "target share of the room under furniture")
      .Integer("min_groups", min_groups, Range::Closed(0, 200),
               "furniture groups every map must hold")
      .Number("clearance", clearance, "m", Range::Closed(0.0, 5.0),
              "gap between groups and to walls")
      .Number("max_table_length", max_table_length, "m", Range::Closed(1.0, 50.0),
              "longest row of joined tables")
      .Number("weight_table_chairs", weight_table_chairs, "", Range::Closed(0.0, 1000.0),
              "frequency of tables with chairs")
      .Number("weight_long_table", weight_long_table, "", Range::Closed(0.0, 1000.0),
              "frequency of joined tables")
      .Number("weight_chair_row", weight_chair_row, "", Range::Closed(0.0, 1000.0),
              "frequency of chair rows")
      .Number("weight_single", weight_single, "", Range::Closed(0.0, 1000.0),
              "frequency of single pieces; the four weights sum to > 0")
      .Integer("paths", paths, Range::Closed(0, 100), "paths per map")
      .Number("min_path_distance", min_path_distance, "m", Range::Closed(0.0, 100.0),
              "start to goal, straight")
      .Number("crossing_share", crossing_share, "", Range::Closed(0.0, 1.0),
              "least share of paths whose laser-only plan passes under a top")
      .Number("robot_clearance", robot_clearance, "m", Range::Closed(0.0, 2.0),
              "start and goal keep this from walls, legs and tops")
      .Integer("attempts", attempts, Range::Closed(1, 10000),
               "rooms drawn per map before giving up");
}

void GeneratorOptions::Validate(const std::string& owner) const {
  ValidateDeclared(*this, owner);
  if (prefix.empty() ||
      prefix.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
    throw ValidationError(owner, "prefix", prefix, "use lower-case letters, digits, _ and -");
  if (room_max < room_min)
    throw ValidationError(owner, "room_max", FormatValue(room_max),
                          "must be >= room_min (" + FormatValue(room_min) + ")");
  if (weight_table_chairs + weight_long_table + weight_chair_row + weight_single <= 0.0)
    throw ValidationError(owner, "weight_*", "0", "at least one group weight must be > 0");
  RequireRange(owner, "resolution", resolution, 0.01, 0.5);
  RequireRange(owner, "planning.resolution", planning.resolution, 0.01, 0.5);
  planning.costmap.Validate();
  planning.astar.Validate();
}

namespace {

// Uniform numbers from the raw mt19937_64 stream, so that a seed gives the same maps with every
// standard library (the <random> distributions are implementation-defined).
class Rng {
 public:
  Rng(std::uint64_t seed, int index) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(index)};
    gen_.seed(seq);
  }
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen_() >> 11) * 0x1.0p-53;
  }
  int Int(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(gen_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }
  template <class T>
  const T& Pick(const std::vector<T>& v) {
    return v[static_cast<size_t>(Int(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  std::mt19937_64 gen_;
};

// The double nearest to v rounded to `decimals` decimal places, so that maps are written with
// short numbers ("5.8396", not "5.839600000000001").
double Round(double v, int decimals = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return std::strtod(buf, nullptr);
}

struct Placed {
  std::string type;
  Pose2 pose;
};

// The footprint bounds of a type in its own frame.
Box2 TypeBounds(const ObjectType& t) {
  Box2 b = Box2::Empty();
  for (const auto* list : {&t.legs, &t.top})
    for (const auto& s : *list) {
      b.Extend(s.Bounds().min);
      b.Extend(s.Bounds().max);
    }
  return b;
}

bool IsRound(const ObjectType& t) {
  return t.top.size() == 1 && t.top[0].kind == Shape::Kind::kCircle;
}

std::vector<const ObjectType*> TypesOf(const Catalog& c, ObjectClass cls, bool rectangular) {
  std::vector<const ObjectType*> out;
  for (const auto& [name, t] : c.types)
    if (t.cls == cls && (!rectangular || !IsRound(t))) out.push_back(&t);
  return out;
}

// A chair's back is on its +y side: it faces -y. Placed against a table edge whose outward
// normal is `n`, its centre is `front` beyond the edge point and it faces the table.
Placed ChairAt(const ObjectType& chair, const Point2& edge, const Point2& n, double gap) {
  const double front = -TypeBounds(chair).min.y();
  const Point2 c = edge + n * (gap + front);
  return {chair.name, {c.x(), c.y(), std::atan2(n.y(), n.x()) - M_PI / 2}};
}

// Chairs along a straight table edge from a to b (outward normal n), evenly spread.
void ChairsAlong(const ObjectType& chair, const Point2& a, const Point2& b, const Point2& n,
                 double gap, double fill, std::vector<Placed>& out) {
  const Box2 cb = TypeBounds(chair);
  const double width = cb.max.x() - cb.min.x(), length = (b - a).norm();
  const int most = static_cast<int>(std::floor((length - 0.1) / (width + 0.12)));
  const int count = most <= 0 ? 0 : std::max(0, static_cast<int>(std::round(most * fill)));
  for (int i = 0; i < count; ++i)
    out.push_back(ChairAt(chair, a + (b - a) * ((i + 0.5) / count), n, gap));
}

// Chairs around the table `top` (a box in the group frame), on each side with probability.
void ChairsAroundBox(const ObjectType& chair, const Box2& top, double side_share, Rng& rng,
                     std::vector<Placed>& out) {
  const double gap = rng.Uniform(0.03, 0.15);
  const Point2 lo = top.min, hi = top.max;
  const Point2 corners[4] = {
      {lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
  const Point2 normals[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};
  for (int s = 0; s < 4; ++s)
    if (rng.Chance(side_share))
      ChairsAlong(chair, corners[s], corners[(s + 1) % 4], normals[s], gap, rng.Uniform(0.6, 1.0),
                  out);
}

std::vector<Placed> TableWithChairs(const Catalog& cat, Rng& rng) {
  const ObjectType& table = *rng.Pick(TypesOf(cat, ObjectClass::kTable, false));
  const ObjectType& chair = *rng.Pick(TypesOf(cat, ObjectClass::kChair, false));
  std::vector<Placed> out{{table.name, {0.0, 0.0, 0.0}}};
  if (IsRound(table)) {
    const double r = table.top[0].radius, gap = rng.Uniform(0.03, 0.15);
    const Box2 cb = TypeBounds(chair);
    const double width = cb.max.x() - cb.min.x();
    const int most = static_cast<int>(std::floor(2 * M_PI * (r + gap) / (width + 0.2)));
    const int count = rng.Int(std::min(2, most), most);
    const double phase = rng.Uniform(0.0, 2 * M_PI);
    for (int i = 0; i < count; ++i) {
      const double a = phase + 2 * M_PI * i / count;
      const Point2 n(std::cos(a), std::sin(a));
      out.push_back(ChairAt(chair, n * r, n, gap));
    }
  } else {
    ChairsAroundBox(chair, TypeBounds(table), 0.75, rng, out);
  }
  return out;
}

// 2-4 rectangular tables joined end to end along the group's x axis, with chairs along the
// long sides.
std::vector<Placed> LongTable(const Catalog& cat, const GeneratorOptions& o, Rng& rng) {
  struct Choice {
    const ObjectType* type;
    int count;
    double along, across;
    bool turn;
  };
  std::vector<Choice> choices;
  for (const ObjectType* t : TypesOf(cat, ObjectClass::kTable, true)) {
    const Box2 b = TypeBounds(*t);
    const double w = b.max.x() - b.min.x(), h = b.max.y() - b.min.y();
    const bool turn = h > w;  // join along the table's long axis
    const double along = turn ? h : w, across = turn ? w : h;
    for (int k = 2; k <= 4; ++k)
      if (k * along <= o.max_table_length) choices.push_back({t, k, along, across, turn});
  }
  if (choices.empty()) return {};
  const Choice& c = rng.Pick(choices);
  constexpr double kJoint = 0.002;  // tops touch but never overlap
  const double step = c.along + kJoint, total = c.count * c.along + (c.count - 1) * kJoint;
  std::vector<Placed> out;
  out.reserve(c.count);
  for (int i = 0; i < c.count; ++i)
    out.push_back(
        {c.type->name, {-total / 2 + c.along / 2 + i * step, 0.0, c.turn ? -M_PI / 2 : 0.0}});
  const auto chairs = TypesOf(cat, ObjectClass::kChair, false);
  if (!chairs.empty() && rng.Chance(0.8)) {
    const ObjectType& chair = *rng.Pick(chairs);
    const double gap = rng.Uniform(0.03, 0.15), hy = c.across / 2;
    for (const double side : {-1.0, 1.0})
      if (rng.Chance(0.85))
        ChairsAlong(chair, {-total / 2, side * hy}, {total / 2, side * hy}, {0.0, side}, gap,
                    rng.Uniform(0.6, 1.0), out);
  }
  return out;
}

std::vector<Placed> ChairRow(const Catalog& cat, Rng& rng) {
  const ObjectType& chair = *rng.Pick(TypesOf(cat, ObjectClass::kChair, false));
  const Box2 cb = TypeBounds(chair);
  const int count = rng.Int(2, 6);
  const double step = cb.max.x() - cb.min.x() + rng.Uniform(0.05, 0.25);
  std::vector<Placed> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i)
    out.push_back({chair.name, {(i - (count - 1) / 2.0) * step, 0.0, 0.0}});
  return out;
}

std::vector<Placed> Single(const Catalog& cat, Rng& rng) {
  std::vector<const ObjectType*> all;
  for (const auto& [name, t] : cat.types) all.push_back(&t);
  return {{rng.Pick(all)->name, {0.0, 0.0, 0.0}}};
}

// A placed object's footprint shapes in the map frame, with their bounds.
struct Footprint {
  std::vector<Shape> shapes;
  Box2 bounds = Box2::Empty();
  double area = 0.0;  // of its top (legs when it has none)
};

Footprint FootprintOf(const ObjectType& t, const Pose2& pose) {
  Footprint f;
  for (const auto* list : {&t.legs, &t.top})
    for (const auto& s : *list) {
      f.shapes.push_back(s.Transformed(pose));
      f.bounds.Extend(f.shapes.back().Bounds().min);
      f.bounds.Extend(f.shapes.back().Bounds().max);
    }
  for (const auto& s : t.top.empty() ? t.legs : t.top) f.area += s.Area();
  return f;
}

double BoxGap(const Box2& a, const Box2& b) {
  const double dx = std::max({0.0, a.min.x() - b.max.x(), b.min.x() - a.max.x()});
  const double dy = std::max({0.0, a.min.y() - b.max.y(), b.min.y() - a.max.y()});
  return std::hypot(dx, dy);
}

// Whether the footprint keeps at least `gap` (> 0: strictly more than 0 when gap is 0) from
// every shape of `others`.
bool Clear(const Footprint& f, const std::vector<Shape>& others, double gap) {
  for (const auto& o : others) {
    if (BoxGap(f.bounds, o.Bounds()) > gap) continue;
    for (const auto& s : f.shapes) {
      const double d = world::ShapeDistance(s, o);
      if (gap > 0.0 ? d < gap : d <= 0.0) return false;
    }
  }
  return true;
}

struct Room {
  Box2 bounds;
  std::vector<Shape> walls;       // border and partitions
  std::vector<Shape> partitions;  // the inner ones
  std::vector<Placed> objects;
  std::vector<Shape> furniture;  // every placed footprint shape
  double covered = 0.0;
  int groups = 0;
};

Room DrawRoom(const GeneratorOptions& o, Rng& rng) {
  Room r;
  const double w = Round(rng.Uniform(o.room_min, o.room_max), 1);
  const double h = Round(rng.Uniform(o.room_min, o.room_max), 1);
  constexpr double kWall = 0.2;
  r.bounds = {{0.0, 0.0}, {w, h}};
  r.walls = {Shape::Box(-kWall, -kWall, w + kWall, 0.0),
             Shape::Box(-kWall, h, w + kWall, h + kWall), Shape::Box(-kWall, 0.0, 0.0, h),
             Shape::Box(w, 0.0, w + kWall, h)};
  if (rng.Chance(o.partition_share)) {
    const bool vertical = w >= h;
    const double span = vertical ? h : w, across = vertical ? w : h;
    const double at = Round(rng.Uniform(0.35, 0.65) * across, 2);
    const double door = Round(rng.Uniform(0.5, std::max(0.5, span - 0.5 - o.doorway)), 2);
    constexpr double kThick = 0.1;
    if (door + o.doorway < span) {
      const auto piece = [&](double a, double b) {
        return vertical ? Shape::Box(at, a, at + kThick, b) : Shape::Box(a, at, b, at + kThick);
      };
      r.partitions = {piece(0.0, door), piece(door + o.doorway, span)};
      r.walls.insert(r.walls.end(), r.partitions.begin(), r.partitions.end());
    }
  }
  return r;
}

std::vector<Placed> DrawGroup(const Catalog& cat, const GeneratorOptions& o, Rng& rng) {
  const double weights[4] = {o.weight_table_chairs, o.weight_long_table, o.weight_chair_row,
                             o.weight_single};
  double u = rng.Uniform(0.0, weights[0] + weights[1] + weights[2] + weights[3]);
  int kind = 0;
  while (kind < 3 && u >= weights[kind]) u -= weights[kind++];
  switch (kind) {
    case 0:
      return TableWithChairs(cat, rng);
    case 1:
      return LongTable(cat, o, rng);
    case 2:
      return ChairRow(cat, rng);
    default:
      return Single(cat, rng);
  }
}

// Places `group` at a random pose where it fits; false when 20 poses did not.
bool PlaceGroup(const std::vector<Placed>& group, const Catalog& cat, const GeneratorOptions& o,
                Rng& rng, Room& room) {
  const Box2 inner{room.bounds.min + Point2::Constant(o.clearance / 2),
                   room.bounds.max - Point2::Constant(o.clearance / 2)};
  for (int attempt = 0; attempt < 20; ++attempt) {
    const Pose2 g{rng.Uniform(inner.min.x(), inner.max.x()),
                  rng.Uniform(inner.min.y(), inner.max.y()), rng.Uniform(-M_PI, M_PI)};
    std::vector<Placed> placed;
    std::vector<Footprint> prints;
    bool fits = true;
    for (const auto& p : group) {
      const Point2 c = g.Transform(p.pose.position());
      const Pose2 pose{Round(c.x()), Round(c.y()), Round(NormalizeAngle(g.theta + p.pose.theta))};
      Footprint f = FootprintOf(cat.types.at(p.type), pose);
      fits = inner.ContainsBox(f.bounds) && Clear(f, room.furniture, o.clearance) &&
             Clear(f, room.partitions, o.clearance);
      for (const auto& q : prints) fits = fits && Clear(f, q.shapes, 0.0);
      if (!fits) break;
      placed.push_back({p.type, pose});
      prints.push_back(std::move(f));
    }
    if (!fits) continue;
    for (size_t i = 0; i < placed.size(); ++i) {
      room.objects.push_back(placed[i]);
      room.furniture.insert(room.furniture.end(), prints[i].shapes.begin(), prints[i].shapes.end());
      room.covered += prints[i].area;
    }
    ++room.groups;
    return true;
  }
  return false;
}

void Furnish(const Catalog& cat, const GeneratorOptions& o, Rng& rng, Room& room) {
  const double area = (room.bounds.max - room.bounds.min).prod();
  for (int failures = 0; room.covered < o.density * area && failures < 30;) {
    const std::vector<Placed> group = DrawGroup(cat, o, rng);
    if (group.empty() || !PlaceGroup(group, cat, o, rng, room)) ++failures;
  }
}

// The path checks plan as an episode does (GlobalPlanningOptions): the global costmap's layers
// are the true walls, legs and tops, and the laser's view is the same costmap with the tops off.
class PathChecker {
 public:
  PathChecker(const Map& map, const GeneratorOptions& o)
      : map_(map),
        o_(o),
        costmap_(world::MapGrid(map, o.planning.resolution), o.planning.costmap),
        planner_(o.planning.MakePlanner()) {
    for (const world::Layer layer :
         {world::Layer::kWalls, world::Layer::kLegs, world::Layer::kTops}) {
      Grid8 cells = costmap_.lattice();
      world::RasteriseLayer(map, layer, cells, 1);
      costmap_.Add(std::make_unique<mapping::GridLayer>(LayerName(layer), std::move(cells)),
                   mapping::LayerMode::kLethal);
    }
    truth_ = costmap_.Global();
    costmap_.SetMode(LayerName(world::Layer::kTops), mapping::LayerMode::kOff);
    laser_ = costmap_.Global();
  }
  bool FreePoint(const Point2& p) const {
    const Box2 inner{map_.bounds().min + Point2::Constant(o_.robot_clearance),
                     map_.bounds().max - Point2::Constant(o_.robot_clearance)};
    return inner.Contains(p) && map_.Blocker(p, o_.robot_clearance, true).empty();
  }
  bool Reachable(const Point2& a, const Point2& b) const {
    return planner_->MakePlan(truth_, a, b).status == planning::PlanStatus::kOk;
  }
  bool LaserCrossesTop(const Point2& a, const Point2& b) const {
    const planning::Plan plan = planner_->MakePlan(laser_, a, b);
    if (plan.status != planning::PlanStatus::kOk) return false;
    return std::any_of(plan.path.begin(), plan.path.end(),
                       [&](const Point2& p) { return map_.InsideTop(p); });
  }

 private:
  static std::string LayerName(world::Layer layer) {
    return layer == world::Layer::kWalls ? "walls" : layer == world::Layer::kLegs ? "legs" : "tops";
  }
  const Map& map_;
  const GeneratorOptions& o_;
  mapping::LayeredCostmap costmap_;
  std::unique_ptr<planning::GlobalPlanner> planner_;
  Grid8 laser_, truth_;
};

// A start and goal on either side of a random table, so the straight line runs under it.
std::pair<Point2, Point2> AcrossTable(const Map& map, Rng& rng) {
  std::vector<const world::Object*> tables;
  for (const auto& ob : map.objects())
    if (ob.cls == ObjectClass::kTable) tables.push_back(&ob);
  if (tables.empty()) return {map.bounds().min, map.bounds().min};
  const world::Object& t = *rng.Pick(tables);
  const Point2 c = (t.bounds.min + t.bounds.max) / 2;
  const double reach = (t.bounds.max - t.bounds.min).norm() / 2;
  const double a = rng.Uniform(-M_PI, M_PI);
  const Point2 u(std::cos(a), std::sin(a)), side(-u.y(), u.x());
  const Point2 shift = side * rng.Uniform(-0.3, 0.3);
  return {c + shift + u * (reach + rng.Uniform(0.3, 2.5)),
          c + shift - u * (reach + rng.Uniform(0.3, 2.5))};
}

std::pair<Point2, Point2> Anywhere(const Map& map, Rng& rng) {
  const Box2& b = map.bounds();
  auto draw = [&] {
    return Point2(rng.Uniform(b.min.x(), b.max.x()), rng.Uniform(b.min.y(), b.max.y()));
  };
  const Point2 a = draw();
  return {a, draw()};
}

// Draws the map's paths: `needed` of them crossing under a top, the rest anything valid.
// Returns fewer paths than asked when 400 candidates did not satisfy the rules.
std::vector<world::MapPath> DrawPaths(const Map& map, const GeneratorOptions& o, Rng& rng) {
  const PathChecker check(map, o);
  const int needed = static_cast<int>(std::ceil(o.crossing_share * o.paths - 1e-9));
  std::vector<world::MapPath> paths;
  int crossing = 0;
  for (int k = 0; k < 400 && static_cast<int>(paths.size()) < o.paths; ++k) {
    const bool must_cross = crossing < needed;
    auto [a, b] = must_cross || rng.Chance(0.5) ? AcrossTable(map, rng) : Anywhere(map, rng);
    a = {Round(a.x()), Round(a.y())};
    b = {Round(b.x()), Round(b.y())};
    if ((a - b).norm() < o.min_path_distance || !check.FreePoint(a) || !check.FreePoint(b) ||
        !check.Reachable(a, b))
      continue;
    const bool crosses = check.LaserCrossesTop(a, b);
    if (must_cross && !crosses) continue;
    crossing += crosses;
    world::MapPath p;
    p.name = "p" + std::to_string(paths.size() + 1);
    p.start = {a.x(), a.y(), Round(rng.Uniform(-M_PI, M_PI))};
    p.goals = {b};
    paths.push_back(std::move(p));
  }
  return paths;
}

}  // namespace

bool PathReachable(const Map& map, const Point2& start, const Point2& goal,
                   const GeneratorOptions& options) {
  return PathChecker(map, options).Reachable(start, goal);
}

bool LaserPlanCrossesTop(const Map& map, const Point2& start, const Point2& goal,
                         const GeneratorOptions& options) {
  return PathChecker(map, options).LaserCrossesTop(start, goal);
}

ManifestRow DescribeMap(const Map& map, const GeneratorOptions& o) {
  ManifestRow row;
  row.file = fs::path(map.file()).filename().string();
  row.name = map.name();
  row.objects = static_cast<int>(map.objects().size());
  for (const auto& ob : map.objects()) (ob.cls == ObjectClass::kTable ? row.tables : row.chairs)++;
  Grid8 blocked = world::MapGrid(map, o.resolution), tops = blocked, table_tops = blocked;
  world::RasteriseLayer(map, world::Layer::kWalls, blocked, 1);
  world::RasteriseLayer(map, world::Layer::kFootprints, blocked, 1);
  world::RasteriseLayer(map, world::Layer::kTops, tops, 1);
  world::RasteriseLayer(map, world::Layer::kTops, table_tops, 1, world::ClassFilter::kTables);
  const double cell = o.resolution * o.resolution;
  for (int y = 0; y < blocked.height(); ++y)
    for (int x = 0; x < blocked.width(); ++x) {
      if (!map.bounds().Contains(blocked.CellCenter(x, y))) continue;
      row.free_area += blocked.at(x, y) ? 0.0 : cell;
      row.top_area += tops.at(x, y) ? cell : 0.0;
    }
  // Joined tables form one connected top; its length is the long side of its rotated box.
  cv::Mat mask(table_tops.height(), table_tops.width(), CV_8U, table_tops.data().data());
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const auto& c : contours) {
    const cv::RotatedRect r = cv::minAreaRect(c);
    row.longest_table =
        std::max(row.longest_table, (std::max(r.size.width, r.size.height) + 1.0) * o.resolution);
  }
  row.paths = static_cast<int>(map.paths().size());
  if (row.paths > 0) {
    const PathChecker check(map, o);
    int crossing = 0;
    for (const auto& p : map.paths())
      crossing += check.LaserCrossesTop(p.start.position(), p.goals.back());
    row.crossing_share = static_cast<double>(crossing) / row.paths;
  }
  return row;
}

GeneratedMap GenerateMap(const GeneratorOptions& o, const std::string& catalog_path,
                         const std::string& out_dir, std::uint64_t seed, int index) {
  const Catalog cat = Catalog::Load(catalog_path);
  if (TypesOf(cat, ObjectClass::kTable, false).empty() ||
      TypesOf(cat, ObjectClass::kChair, false).empty())
    throw ValidationError(catalog_path, "(catalog)", "",
                          "the generator needs at least one table and one chair type");
  char name[64];
  std::snprintf(name, sizeof name, "%s%04d", o.prefix.c_str(), index);
  const std::string file = std::string(name) + ".yaml";
  const std::string path = (fs::path(out_dir) / file).string();
  Rng rng(seed, index);
  std::string failure;
  for (int attempt = 1; attempt <= o.attempts; ++attempt) {
    Room room = DrawRoom(o, rng);
    Furnish(cat, o, rng, room);
    if (room.groups < o.min_groups) {
      failure = "only " + std::to_string(room.groups) + " of min-groups " +
                std::to_string(o.min_groups) + " furniture groups fit in a room of at most " +
                FormatValue(o.room_max) + " m";
      continue;
    }
    world::MapSpec spec;
    spec.name = name;
    spec.role = o.role;
    spec.catalog = RelativePath(catalog_path, out_dir);
    spec.comments = {std::string(name) + ": generated by imaginav-generate, seed " +
                         std::to_string(seed) + ", index " + std::to_string(index),
                     "a room of " + FormatValue(room.bounds.max.x()) + " x " +
                         FormatValue(room.bounds.max.y()) + " m, " +
                         std::to_string(room.objects.size()) + " objects in " +
                         std::to_string(room.groups) + " groups"};
    spec.bounds = room.bounds;
    spec.walls = room.walls;
    for (const auto& p : room.objects) spec.objects.emplace_back(p.type, p.pose);
    const Map furnished = Map::Parse(world::MapYaml(spec), path);
    spec.paths = DrawPaths(furnished, o, rng);
    if (static_cast<int>(spec.paths.size()) < o.paths) {
      failure = "found only " + std::to_string(spec.paths.size()) + " of " +
                std::to_string(o.paths) + " paths (>= " + FormatValue(o.min_path_distance) +
                " m, reachable, crossing-share " + FormatValue(o.crossing_share) + ")";
      continue;
    }
    GeneratedMap out;
    out.file = file;
    out.text = world::MapYaml(spec);
    out.row = DescribeMap(Map::Parse(out.text, path), o);  // validates like a hand-written map
    out.row.attempts = attempt;
    for (double* v : {&out.row.free_area, &out.row.top_area, &out.row.longest_table})
      *v = Round(*v, 3);
    return out;
  }
  throw ValidationError("generator options", "map " + std::string(name), "",
                        "unsatisfiable after " + std::to_string(o.attempts) + " rooms: " + failure);
}

std::string ManifestCsv(const std::vector<ManifestRow>& rows) {
  CsvWriter csv({"file", "name", "objects", "tables", "chairs", "free_area_m2", "top_area_m2",
                 "longest_table_m", "paths", "crossing_share", "attempts"});
  for (const auto& r : rows)
    csv.Col(r.file)
        .Col(r.name)
        .Col(r.objects)
        .Col(r.tables)
        .Col(r.chairs)
        .Col(r.free_area)
        .Col(r.top_area)
        .Col(r.longest_table)
        .Col(r.paths)
        .Col(r.crossing_share)
        .Col(r.attempts)
        .EndRow();
  return csv.str();
}

}  // namespace imaginav::scenario
