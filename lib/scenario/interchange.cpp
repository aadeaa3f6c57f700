#include "scenario/interchange.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/error.h"
#include "core/yaml_reader.h"
#include "world/raster.h"

namespace imaginav::scenario {
namespace fs = std::filesystem;
using world::Shape;

namespace {

// Coordinates from cell arithmetic, rounded to a micrometre: "-4.55", not "-4.550000000000001".
double Micro(double v) { return std::round(v * 1e6) / 1e6; }
Point2 Micro(const Point2& p) { return {Micro(p.x()), Micro(p.y())}; }

// Cell (ix, iy) of `grid` at its centre.
Point2 Centre(const Grid8& g, const cv::Point& p) { return Micro(g.CellCenter(p.x, p.y)); }

// Boxes of whole cells covering the mask exactly: runs of a row, merged with the identical runs
// of the rows above. The mask's pixel (x, y) is the grid's cell (x, y) + `at`.
void AddBoxes(const cv::Mat& mask, const cv::Point& at, const Grid8& g, std::vector<Shape>& out) {
  struct Open {
    int x0, x1, y0;
  };
  std::vector<Open> open;
  const double r = g.resolution();
  auto close = [&](const Open& o, int y1) {
    out.push_back(Shape::Box(
        Micro(g.origin().x() + (o.x0 + at.x) * r), Micro(g.origin().y() + (o.y0 + at.y) * r),
        Micro(g.origin().x() + (o.x1 + 1 + at.x) * r), Micro(g.origin().y() + (y1 + at.y) * r)));
  };
  for (int y = 0; y <= mask.rows; ++y) {
    std::vector<Open> runs;
    for (int x = 0; y < mask.rows && x < mask.cols;) {
      if (!mask.at<unsigned char>(y, x)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < mask.cols && mask.at<unsigned char>(y, x)) ++x;
      runs.push_back({x0, x - 1, y});
    }
    std::vector<Open> next;
    for (const auto& o : open) {
      const auto same = std::find_if(runs.begin(), runs.end(),
                                     [&](const Open& n) { return n.x0 == o.x0 && n.x1 == o.x1; });
      if (same != runs.end()) {
        next.push_back(o);
        runs.erase(same);
      } else {
        close(o, y);
      }
    }
    next.insert(next.end(), runs.begin(), runs.end());
    open = std::move(next);
  }
}

// One blob: its contour simplified to within one cell when that is a simple polygon of the
// blob without holes, else exact boxes. `blob` is the blob's bounding box with a border of one
// empty pixel; its pixel (x, y) is the grid's cell (x, y) + `at`.
void AddBlob(const cv::Mat& blob, const cv::Point& at, const Grid8& g, std::vector<Shape>& out) {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(blob.clone(), contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  if (contours.size() == 1) {
    std::vector<cv::Point> approx;
    cv::approxPolyDP(contours[0], approx, 1.0, true);
    std::vector<Point2> v;
    v.reserve(approx.size());
    for (const auto& p : approx) v.push_back(Centre(g, p + at));
    if (v.size() >= 3 && world::IsSimplePolygon(v) && std::abs(world::SignedArea(v)) > 1e-12) {
      if (world::SignedArea(v) < 0) std::reverse(v.begin(), v.end());
      out.push_back(Shape::Polygon(std::move(v)));
      return;
    }
  }
  AddBoxes(blob, at, g, out);
}

// Each blob is traced within its own bounding box, so the work grows with the cells, not with
// the cells times the blobs (a grid of single occupied pixels took minutes).
std::vector<Shape> TraceWalls(const Grid8& occupied) {
  cv::Mat mask(occupied.height(), occupied.width(), CV_8U,
               const_cast<unsigned char*>(occupied.data().data()));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Shape> walls;
  for (int label = 1; label < n; ++label) {
    const cv::Rect box(
        stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
        stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    cv::Mat blob;
    cv::copyMakeBorder(labels(box) == label, blob, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    AddBlob(blob, box.tl() - cv::Point(1, 1), occupied, walls);
  }
  return walls;
}

Pose2 PoseOf(const YamlReader& r, bool theta_optional) {
  r.RequireSequence();
  if (theta_optional && r.size() == 2) {
    const auto p = r.AsDoubles(2);
    return {p[0], p[1], 0.0};
  }
  const auto p = r.AsDoubles(3);
  return {p[0], p[1], p[2]};
}

Point2 PointOf(const YamlReader& r) {
  r.RequireSequence();
  if (r.size() != 2 && r.size() != 3) r.Fail("expected [x, y] or [x, y, theta]");
  const auto p = r.AsDoubles(static_cast<int>(r.size()));
  return {p[0], p[1]};
}

// A path's goals (map files: goals; scenario JSON: subgoals), at least one.
std::vector<Point2> GoalsOf(const YamlReader& r) {
  r.RequireSequence();
  if (r.size() == 0) r.Fail("a path needs at least one goal");
  std::vector<Point2> goals;
  goals.reserve(r.size());
  for (size_t g = 0; g < r.size(); ++g) goals.push_back(PointOf(r[g]));
  return goals;
}

std::string Num(double v) { return FormatDouble(v); }

}  // namespace

WallsImport ImportMapServerWalls(const std::string& yaml_path, const Placements& clear,
                                 const world::Catalog& catalog) {
  const Grid8 occ = ReadMapServer(yaml_path);
  Grid8 occupied(occ.width(), occ.height(), occ.resolution(), occ.origin());
  WallsImport out;
  out.bounds = Box2::Empty();
  for (int y = 0; y < occ.height(); ++y)
    for (int x = 0; x < occ.width(); ++x) {
      const unsigned char v = occ.at(x, y);
      occupied.at(x, y) = v == kOccOccupied ? 1 : 0;
      if (v == kOccFree) {
        const Point2 c = occ.CellCenter(x, y), h = Point2::Constant(occ.resolution() / 2);
        out.bounds.Extend(Micro(c - h));
        out.bounds.Extend(Micro(c + h));
      }
    }
  if (!(out.bounds.max.x() > out.bounds.min.x()))
    throw ValidationError(yaml_path, "image", "", "the map has no free cells");
  if (!clear.empty()) {  // the legs of placed furniture are objects, not walls
    const world::Map placed = world::Map::FromParts("placements", out.bounds, {}, catalog, clear);
    Grid8 legs(occ.width(), occ.height(), occ.resolution(), occ.origin());
    world::RasteriseLayer(placed, world::Layer::kLegs, legs, 1);
    cv::Mat m(legs.height(), legs.width(), CV_8U, legs.data().data());
    cv::dilate(m, m, cv::Mat::ones(3, 3, CV_8U));
    for (size_t i = 0; i < legs.size(); ++i)
      if (legs.data()[i]) occupied.data()[i] = 0;
  }
  for (const auto v : occupied.data()) out.occupied_cells += v;
  out.walls = TraceWalls(occupied);
  return out;
}

Placements ReadPlacements(const std::string& path, const world::Catalog& catalog) {
  const YamlReader root(path, LoadYamlFile(path));
  root.RequireMap();
  root.RequireKnownKeys({"objects"});
  const YamlReader objs = root["objects"].RequireSequence();
  Placements out;
  for (size_t i = 0; i < objs.size(); ++i) {
    const YamlReader o = objs[i].RequireMap();
    o.RequireKnownKeys({"type", "pose"});
    const std::string type = o["type"].AsString();
    if (!catalog.types.count(type))
      o["type"].Fail("unknown catalog type (not in " + catalog.file + ")");
    out.emplace_back(type, PoseOf(o["pose"], false));
  }
  return out;
}

std::vector<world::MapPath> ReadPathsYaml(const std::string& path) {
  const YamlReader root(path, LoadYamlFile(path));
  root.RequireMap();
  root.RequireKnownKeys({"paths"});
  const YamlReader paths = root["paths"].RequireSequence();
  std::vector<world::MapPath> out;
  for (size_t i = 0; i < paths.size(); ++i) {
    const YamlReader p = paths[i].RequireMap();
    p.RequireKnownKeys({"name", "start", "goals"});
    world::MapPath mp;
    mp.name = p["name"].AsString();
    mp.start = PoseOf(p["start"], false);
    mp.goals = GoalsOf(p["goals"]);
    out.push_back(std::move(mp));
  }
  return out;
}

std::vector<world::MapPath> ReadScenarioJson(const std::string& path) {
  const YamlReader root(path, LoadYamlFile(path));
  root.RequireMap();
  if (!root.Has("robot_paths")) root.Fail("a scenario needs robot_paths");
  const YamlReader paths = root["robot_paths"].RequireSequence();
  if (paths.size() == 0) paths.Fail("robot_paths is empty");
  std::vector<world::MapPath> out;
  for (size_t i = 0; i < paths.size(); ++i) {
    const YamlReader p = paths[i].RequireMap();
    world::MapPath mp;
    mp.name = p.Has("name") ? p["name"].AsString() : "p" + std::to_string(i + 1);
    mp.start = PoseOf(p["initial_pos"], true);
    mp.goals = GoalsOf(p["subgoals"]);
    out.push_back(std::move(mp));
  }
  return out;
}

std::string ScenarioJson(const std::vector<world::MapPath>& paths, const std::string& map_path) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "map_path" << YAML::Value << map_path;
  e << YAML::Key << "robot_paths" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : paths) {
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.name;
    e << YAML::Key << "initial_pos" << YAML::Value << YAML::BeginSeq;
    for (const double v : {p.start.x, p.start.y, p.start.theta}) e << YAML::Value << Num(v);
    e << YAML::EndSeq << YAML::Key << "subgoals" << YAML::Value << YAML::BeginSeq;
    for (const auto& g : p.goals) e << YAML::BeginSeq << Num(g.x()) << Num(g.y()) << YAML::EndSeq;
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  // The emitter quotes every scalar; numbers must be bare in JSON.
  std::string text = e.c_str(), out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '"') {
      const size_t end = text.find('"', i + 1);
      const std::string inner = text.substr(i + 1, end - i - 1);
      const bool number =
          !inner.empty() && inner.find_first_not_of("0123456789+-.e") == std::string::npos;
      out += number ? inner : text.substr(i, end - i + 1);
      i = end;
    } else {
      out += text[i];
    }
  }
  return out + "\n";
}

world::ObjectType ReadFlatlandModel(const std::string& path, const FlatlandOptions& o) {
  std::string stem = fs::path(path).filename().string();
  for (const std::string ext : {".model.yaml", ".yaml"})
    if (stem.size() > ext.size() && stem.compare(stem.size() - ext.size(), ext.size(), ext) == 0) {
      stem.resize(stem.size() - ext.size());
      break;
    }
  world::ObjectType t;
  const size_t us = stem.find('_');
  const std::string first = stem.substr(0, us);
  const bool numbered = us != std::string::npos && !first.empty() &&
                        std::all_of(first.begin(), first.end(), ::isdigit) && first.size() <= 3;
  t.id = numbered ? std::stoi(first) : 0;
  const std::string rest = numbered ? stem.substr(us + 1) : stem;
  t.name = rest.substr(0, rest.find('_'));
  if (!world::IsSafeName(t.name))
    throw ValidationError(path, "file name", fs::path(path).filename().string(),
                          "the type name it gives ('" + t.name + "') " + world::kSafeNameRule);
  if (t.id > 250)
    throw ValidationError(
        path, "file name", fs::path(path).filename().string(),
        "the type id it gives (" + std::to_string(t.id) + ") must be in [1, 250]");
  t.cls = t.name.rfind("chair", 0) == 0 ? world::ObjectClass::kChair : world::ObjectClass::kTable;
  const YamlReader root(path, LoadYamlFile(path));
  root.RequireMap();
  const YamlReader bodies = root["bodies"].RequireSequence();
  for (size_t b = 0; b < bodies.size(); ++b) {
    const YamlReader body = bodies[b].RequireMap();
    if (!body.Has("footprints")) continue;
    const YamlReader fps = body["footprints"].RequireSequence();
    for (size_t f = 0; f < fps.size(); ++f) {
      const YamlReader fp = fps[f].RequireMap();
      const std::string type = fp["type"].AsString();
      Shape s;
      if (type == "circle") {
        const auto c = fp.Has("center") ? fp["center"].AsDoubles(2) : std::vector<double>{0, 0};
        const double r = fp["radius"].AsDouble();
        if (!(r > 0.0)) fp["radius"].Fail("radius must be > 0");
        s = Shape::Circle({c[0], c[1]}, r);
      } else if (type == "polygon") {
        const YamlReader pts = fp["points"].RequireSequence();
        std::vector<Point2> v;
        for (size_t i = 0; i < pts.size(); ++i) {
          const auto xy = pts[i].AsDoubles(2);
          v.emplace_back(xy[0], xy[1]);
        }
        v = world::ConvexHull(v);  // as Box2D takes it
        if (v.size() < 3) fp["points"].Fail("a polygon footprint needs 3 points not on one line");
        const Box2 bb = Shape::Polygon(v).Bounds();
        const Shape box = Shape::Box(bb.min.x(), bb.min.y(), bb.max.x(), bb.max.y());
        s = std::abs(box.Area() - world::SignedArea(v)) < 1e-12 ? box : Shape::Polygon(v);
      } else {
        fp["type"].Fail("unknown footprint type (expected circle or polygon)");
      }
      const YamlReader layers = fp["layers"].RequireSequence();
      bool laser = false;
      for (size_t l = 0; l < layers.size(); ++l)
        laser = laser || layers[l].AsString() == o.laser_layer;
      (laser ? t.legs : t.top).push_back(s);
    }
  }
  if (t.legs.empty() && t.top.empty()) root["bodies"].Fail("the model has no footprints");
  if (t.legs.empty())
    root["bodies"].Fail("the model has no footprint on the laser layer '" + o.laser_layer + "'");
  return t;
}

namespace {

constexpr size_t kBox2dMaxVertices = 8;  // b2_maxPolygonVertices

// `text` as one double-quoted YAML scalar (quotes, backslashes and control characters escaped
// by yaml-cpp's emitter), so a layer name can neither break the file nor add keys to it.
std::string Quoted(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

}  // namespace

std::string FlatlandModelYaml(const world::ObjectType& t, const FlatlandOptions& o) {
  std::string out = "# imaginav catalog type " + t.name + " (" + world::ClassName(t.cls) + ", id " +
                    std::to_string(t.id) + "): the top on layer " + Quoted(o.top_layer) +
                    " (sensor), the legs on the laser's layer " + Quoted(o.laser_layer) +
                    "\nbodies:\n";
  // A polygon footprint as Box2D holds it: convex, at most 8 vertices. Any other polygon (an
  // L-shaped top, a round one of many vertices) goes as convex pieces of the same union.
  auto footprint = [&](const Shape& s, const std::string& layer, bool sensor) {
    const std::string tail = "        density: 1\n        layers: [" + Quoted(layer) +
                             "]\n        collision: " + (sensor ? "false" : "true") +
                             "\n        sensor: " + (sensor ? "true" : "false") + "\n";
    if (s.kind == Shape::Kind::kCircle)
      return "      - type: circle\n        center: [" + Num(s.center.x()) + ", " +
             Num(s.center.y()) + "]\n        radius: " + Num(s.radius) + "\n" + tail;
    std::string f;
    for (const auto& piece : world::ConvexPieces(s.vertices, kBox2dMaxVertices)) {
      f += "      - type: polygon\n        points: [";
      for (size_t i = 0; i < piece.size(); ++i)
        f += (i ? ", [" : "[") + Num(piece[i].x()) + ", " + Num(piece[i].y()) + "]";
      f += "]\n" + tail;
    }
    return f;
  };
  if (!t.top.empty()) {
    out += "  - name: top\n    color: [0.1, 0.6, 1.0, 0.5]\n    footprints:\n";
    for (const auto& s : t.top) out += footprint(s, o.top_layer, true);
  }
  for (size_t i = 0; i < t.legs.size(); ++i) {
    out += "  - name: leg_" + std::to_string(i + 1) +
           "\n    color: [0.1, 0.6, 1.0, 1.0]\n    footprints:\n";
    out += footprint(t.legs[i], o.laser_layer, false);
  }
  return out;
}

std::string CatalogYaml(const std::vector<world::ObjectType>& types) {
  std::string out = "# Object catalog imported from Flatland models (imaginav-import flatland)\n";
  for (const auto& t : types) {
    out += "\n" + t.name + ":\n  id: " + std::to_string(t.id) +
           "\n  class: " + world::ClassName(t.cls) + "\n";
    if (!t.top.empty()) {
      out += "  top:\n";
      for (const auto& s : t.top) out += "    - " + world::ShapeYaml(s) + "\n";
    }
    out += "  legs:\n";
    for (const auto& s : t.legs) out += "    - " + world::ShapeYaml(s) + "\n";
  }
  return out;
}

std::string ModelFileName(const world::ObjectType& t) {
  return std::to_string(t.id) + "_" + t.name + ".model.yaml";
}

void ExportFlatland(const world::Map& map, const FlatlandOptions& o, OutputSet& out) {
  Grid8 walls = world::MapGrid(map, o.resolution);
  world::RasteriseLayer(map, world::Layer::kWalls, walls, kOccOccupied);
  AddMapServer(out, "map", walls);
  std::string world =
      "# " + map.name() + " exported by imaginav-export for Flatland / arena-rosnav\n";
  world += "properties:\n  velocity_iterations: 10\n  position_iterations: 10\n";
  world += "layers:\n  - name: [\"static\", " + Quoted(o.laser_layer) + ", " + Quoted(o.top_layer) +
           "]\n    map: \"map.yaml\"\n    color: [0.0, 1.0, 0.0, 1.0]\n";
  world += "models:\n";
  for (const auto& [name, t] : map.catalog().types)
    out.Add("models/" + ModelFileName(t), FlatlandModelYaml(t, o));
  for (const auto& ob : map.objects())
    world += "  - name: " + ob.type + "_" + std::to_string(ob.index) + "\n    pose: [" +
             Num(ob.pose.x) + ", " + Num(ob.pose.y) + ", " + Num(ob.pose.theta) +
             "]\n    model: \"models/" + ModelFileName(map.catalog().types.at(ob.type)) + "\"\n";
  if (map.objects().empty()) world += "  []\n";
  out.Add("map.world.yaml", world);
  out.Add("scenario.json", ScenarioJson(map.paths(), "map.yaml"));
}

FlatlandImport ImportFlatland(const std::string& world_path, const std::string& models_dir,
                              const FlatlandOptions& o) {
  const YamlReader root(world_path, LoadYamlFile(world_path));
  root.RequireMap();
  const fs::path dir = fs::path(world_path).parent_path();
  const YamlReader layers = root["layers"].RequireSequence();
  if (layers.size() == 0) layers.Fail("a world needs a layer with a map");
  const std::string map_yaml = (dir / layers[0]["map"].AsString()).string();
  FlatlandImport in;
  std::map<std::string, size_t> by_file;
  const YamlReader models = root.Has("models") ? root["models"].RequireSequence() : root;
  for (size_t i = 0; root.Has("models") && i < models.size(); ++i) {
    const YamlReader m = models[i].RequireMap();
    const std::string rel = m["model"].AsString();
    const std::string file = models_dir.empty()
                                 ? (dir / rel).string()
                                 : (fs::path(models_dir) / fs::path(rel).filename()).string();
    if (!fs::is_regular_file(file))
      m["model"].Fail("model file not found (resolved to " + file + ")");
    if (!by_file.count(file)) {
      by_file[file] = in.types.size();
      in.types.push_back(ReadFlatlandModel(file, o));
    }
    in.objects.emplace_back(in.types[by_file[file]].name,
                            m.Has("pose") ? PoseOf(m["pose"], false) : Pose2{});
  }
  // Unnumbered model files get the next free ids; names and ids must be unique.
  world::Catalog catalog;
  catalog.file = world_path;
  std::map<int, std::string> ids;
  for (auto& t : in.types) {
    if (catalog.types.count(t.name))
      root["models"].Fail("two model files give the type name '" + t.name + "'");
    if (t.id > 0 && ids.count(t.id))
      root["models"].Fail("two model files give the type id " + std::to_string(t.id) + " ('" +
                          ids[t.id] + "' and '" + t.name + "')");
    if (t.id > 0) ids[t.id] = t.name;
    catalog.types[t.name] = t;
  }
  for (auto& t : in.types)
    for (int id = 1; t.id == 0; ++id) {
      if (id > 250) root["models"].Fail("more than 250 model types (ids are 1 .. 250)");
      if (!ids.count(id)) ids[t.id = id] = t.name;
    }
  for (const auto& t : in.types) catalog.types[t.name].id = t.id;
  std::sort(in.types.begin(), in.types.end(),
            [](const world::ObjectType& a, const world::ObjectType& b) { return a.id < b.id; });
  in.walls = ImportMapServerWalls(map_yaml, in.objects, catalog);
  return in;
}

}  // namespace imaginav::scenario
