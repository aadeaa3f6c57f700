// The scenario module: the room generator's rules and determinism, the committed generated sets,
// and the map_server / Flatland import and export round trips.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "cli_util.h"
#include "core/error.h"
#include "core/io.h"
#include "planning/astar.h"
#include "scenario/generator.h"
#include "scenario/interchange.h"
#include "test_util.h"
#include "world/map_writer.h"
#include "world/raster.h"

namespace imaginav {
namespace {
namespace fs = std::filesystem;
using testing::SourcePath;
using testing::TempDir;
using world::Shape;

double ObjectDistance(const world::Object& a, const world::Object& b) {
  double d = HUGE_VAL;
  for (const auto* la : {&a.legs, &a.top})
    for (const auto& s : *la)
      for (const auto* lb : {&b.legs, &b.top})
        for (const auto& t : *lb) d = std::min(d, world::ShapeDistance(s, t));
  return d;
}

TEST(ShapeDistance, CirclesBoxesTouchingAndNested) {
  const Shape c1 = Shape::Circle({0, 0}, 1), c2 = Shape::Circle({3, 0}, 1);
  EXPECT_DOUBLE_EQ(world::ShapeDistance(c1, c2), 1.0);
  const Shape a = Shape::Box(0, 0, 1, 1), b = Shape::Box(1, 0, 2, 1), c = Shape::Box(3, 0, 4, 1);
  EXPECT_EQ(world::ShapeDistance(a, b), 0.0);  // touching
  EXPECT_DOUBLE_EQ(world::ShapeDistance(a, c), 2.0);
  EXPECT_EQ(world::ShapeDistance(Shape::Box(-1, -1, 5, 5), a), 0.0);  // nested
  EXPECT_NEAR(world::ShapeDistance(Shape::Circle({0.5, 3}, 1), a), 1.0, 1e-12);
  const Shape rotated = Shape::Box(-0.5, -0.5, 0.5, 0.5).Transformed({2.0, 0.5, M_PI / 4});
  EXPECT_NEAR(world::ShapeDistance(a, rotated), 1.0 - std::sqrt(0.5), 1e-12);
}

scenario::GeneratedMap Generate(const scenario::GeneratorOptions& o, int index,
                                std::uint64_t seed = 5) {
  return scenario::GenerateMap(o, SourcePath("maps/objects.yaml"), SourcePath("maps/dev"), seed,
                               index);
}

TEST(Generator, EveryMapSatisfiesTheRules) {
  scenario::GeneratorOptions o;
  const world::Map probe = world::Map::Load(SourcePath("maps/test/scenario8.yaml"));
  int paths = 0, crossing = 0, rotated = 0;
  double longest = 0.0;
  for (int i = 0; i < 12; ++i) {
    const scenario::GeneratedMap g = Generate(o, i);
    const world::Map map = world::Map::Parse(g.text, SourcePath("maps/dev/" + g.file));
    EXPECT_EQ(map.role(), "train");
    EXPECT_EQ(g.row.objects, static_cast<int>(map.objects().size()));
    for (size_t a = 0; a < map.objects().size(); ++a) {
      const auto& oa = map.objects()[a];
      EXPECT_TRUE(map.bounds().ContainsBox(oa.bounds)) << g.file << " object " << a;
      rotated += std::abs(std::remainder(oa.pose.theta, M_PI / 2)) > 0.05;
      for (size_t b = a + 1; b < map.objects().size(); ++b)
        EXPECT_GT(ObjectDistance(oa, map.objects()[b]), 0.0) << g.file << " " << a << "/" << b;
      for (const auto& w : map.walls())
        for (const auto* list : {&oa.legs, &oa.top})
          for (const auto& s : *list) EXPECT_GT(world::ShapeDistance(s, w), 0.0) << g.file;
    }
    ASSERT_EQ(static_cast<int>(map.paths().size()), o.paths) << g.file;
    for (const auto& p : map.paths()) {
      EXPECT_GE((p.goals.back() - p.start.position()).norm(), o.min_path_distance);
      crossing += scenario::LaserPlanCrossesTop(map, p.start.position(), p.goals.back(), o);
    }
    paths += o.paths;
    EXPECT_GE(g.row.crossing_share, 0.5) << g.file;
    longest = std::max(longest, g.row.longest_table);
  }
  EXPECT_GE(2 * crossing, paths);
  EXPECT_GT(rotated, 20);   // groups at any orientation, not only axis-aligned
  EXPECT_GE(longest, 4.0);  // rows of joined tables reach 4 m
  (void)probe;
}

TEST(Generator, SameSeedSameBytesOtherSeedOtherMap) {
  scenario::GeneratorOptions o;
  EXPECT_EQ(Generate(o, 3).text, Generate(o, 3).text);
  EXPECT_NE(Generate(o, 3).text, Generate(o, 3, 6).text);
  EXPECT_NE(Generate(o, 3).text, Generate(o, 4).text);
}

TEST(Generator, UnsatisfiableOptionsFailSayingWhy) {
  scenario::GeneratorOptions o;
  o.room_min = 3.0;
  o.room_max = 3.5;
  o.min_groups = 6;
  o.attempts = 5;
  try {
    Generate(o, 0);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unsatisfiable"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min-groups"), std::string::npos) << e.what();
  }
}

// The committed sets are what `make worlds` writes: regenerated here byte for byte.
TEST(Generator, CommittedSetsRegenerateByteIdentical) {
  TempDir tmp;
  fs::copy_file(SourcePath("maps/objects.yaml"), tmp.File("objects.yaml"));
  struct Set {
    std::string dir, role, prefix;
    int count;
    std::uint64_t seed;
    double room_max;
  };
  for (const Set& s : {Set{"dev", "dev", "dev", 10, 2002, 14.0},
                       Set{"heldout", "heldout", "heldout", 20, 3003, 14.0},
                       Set{"heldout2", "heldout", "heldout2_", 20, 4004, 20.0},
                       Set{"heldout3", "heldout", "heldout3_", 20, 5005, 20.0}}) {
    scenario::GeneratorOptions o;
    o.role = s.role;
    o.prefix = s.prefix;
    o.room_max = s.room_max;
    std::vector<scenario::ManifestRow> rows;
    for (int i = 0; i < s.count; ++i) {
      const auto g = scenario::GenerateMap(o, tmp.File("objects.yaml"), tmp.File(s.dir), s.seed, i);
      EXPECT_EQ(g.text, ReadFile(SourcePath("maps/" + s.dir + "/" + g.file))) << g.file;
      rows.push_back(g.row);
    }
    EXPECT_EQ(scenario::ManifestCsv(rows), ReadFile(SourcePath("maps/" + s.dir + "/manifest.csv")));
  }
}

// Cells whose occupancy differs between two maps rasterised on the same grid.
double DifferentShare(const world::Map& a, const world::Map& b, world::Layer layer) {
  Grid8 ga = world::MapGrid(a, 0.05), gb = ga;
  world::RasteriseLayer(a, world::Layer::kWalls, ga, 1);
  world::RasteriseLayer(a, layer, ga, 1);
  world::RasteriseLayer(b, world::Layer::kWalls, gb, 1);
  world::RasteriseLayer(b, layer, gb, 1);
  size_t diff = 0;
  for (size_t i = 0; i < ga.size(); ++i) diff += ga.data()[i] != gb.data()[i];
  return static_cast<double>(diff) / ga.size();
}

void ExpectSameObjectsAndPaths(const world::Map& a, const world::Map& b) {
  ASSERT_EQ(a.objects().size(), b.objects().size());
  for (size_t i = 0; i < a.objects().size(); ++i) {
    EXPECT_EQ(a.objects()[i].type, b.objects()[i].type);
    EXPECT_LT((a.objects()[i].pose.position() - b.objects()[i].pose.position()).norm(), 1e-3);
    EXPECT_LT(std::abs(a.objects()[i].pose.theta - b.objects()[i].pose.theta), 1e-3);
  }
  ASSERT_EQ(a.paths().size(), b.paths().size());
  for (size_t i = 0; i < a.paths().size(); ++i) {
    EXPECT_EQ(a.paths()[i].name, b.paths()[i].name);
    EXPECT_LT((a.paths()[i].start.position() - b.paths()[i].start.position()).norm(), 1e-9);
    EXPECT_EQ(a.paths()[i].start.theta, b.paths()[i].start.theta);
    EXPECT_EQ(a.paths()[i].goals, b.paths()[i].goals);
  }
}

// Export to Flatland, import back: each test map keeps its objects, paths and drawing.
TEST(Flatland, TestMapsSurviveTheRoundTrip) {
  for (const char* name : {"scenario6", "scenario7", "scenario8"}) {
    TempDir tmp;
    const world::Map original =
        world::Map::Load(SourcePath(std::string("maps/test/") + name + ".yaml"));
    OutputSet out(tmp.File("fl"));
    scenario::ExportFlatland(original, {}, out);
    out.Commit();
    const auto in = scenario::ImportFlatland(tmp.File("fl/map.world.yaml"), "", {});
    world::Catalog catalog;
    for (const auto& t : in.types) catalog.types[t.name] = t;
    world::MapSpec spec;
    spec.name = name;
    spec.catalog = "x";
    spec.bounds = in.walls.bounds;
    spec.walls = in.walls.walls;
    spec.objects = in.objects;
    spec.paths = scenario::ReadScenarioJson(tmp.File("fl/scenario.json"));
    const world::Map back =
        world::Map::Parse(world::MapYaml(spec), tmp.File("back.yaml"), &catalog);
    ExpectSameObjectsAndPaths(original, back);
    EXPECT_LT(DifferentShare(original, back, world::Layer::kFootprints), 0.01) << name;
  }
}

bool SameShape(const Shape& a, const Shape& b) {
  if (a.kind != b.kind) return false;
  if (a.kind == Shape::Kind::kCircle)
    return (a.center - b.center).norm() < 1e-9 && std::abs(a.radius - b.radius) < 1e-9;
  if (a.vertices.size() != b.vertices.size()) return false;
  for (size_t shift = 0; shift < a.vertices.size(); ++shift) {  // the same cycle
    bool same = true;
    for (size_t i = 0; i < a.vertices.size() && same; ++i)
      same = (a.vertices[i] - b.vertices[(i + shift) % b.vertices.size()]).norm() < 1e-9;
    if (same) return true;
  }
  return false;
}

TEST(Flatland, CatalogRoundTripsThroughModelFiles) {
  TempDir tmp;
  const world::Catalog cat = world::Catalog::Load(SourcePath("maps/objects.yaml"));
  for (const auto& [name, t] : cat.types) {
    const std::string file = tmp.Write(std::to_string(t.id) + "_" + name + ".model.yaml",
                                       scenario::FlatlandModelYaml(t, {}));
    const world::ObjectType back = scenario::ReadFlatlandModel(file, {});
    EXPECT_EQ(back.name, name);
    EXPECT_EQ(back.id, t.id);
    EXPECT_EQ(back.cls, t.cls);
    ASSERT_EQ(back.top.size(), t.top.size()) << name;
    ASSERT_EQ(back.legs.size(), t.legs.size()) << name;
    for (size_t i = 0; i < t.top.size(); ++i) EXPECT_TRUE(SameShape(t.top[i], back.top[i])) << name;
    for (size_t i = 0; i < t.legs.size(); ++i)
      EXPECT_TRUE(SameShape(t.legs[i], back.legs[i])) << name;
  }
}

// A grid of single occupied cells traces in work that grows with the cells: 1000 x 1000 pixels,
// 249 001 blobs. Before, each blob was cut from the whole image (800 x 800 took 53 s and
// 330 MB); ctest runs it as MapServer.TracingWorkGuard with a 60 s timeout (CMakeLists.txt).
TEST(MapServer, DISABLED_TracingGrowsWithTheCellsNotCellsTimesBlobs) {
  TempDir tmp;
  const int n = 1000;
  std::string pgm = "P5\n" + std::to_string(n) + " " + std::to_string(n) + "\n255\n";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool dot = x >= 2 && y >= 2 && x < n - 2 && y < n - 2 && x % 2 == 0 && y % 2 == 0;
      pgm += static_cast<char>(dot ? 0 : 254);
    }
  tmp.Write("dots.pgm", pgm);
  const std::string yaml =
      tmp.Write("dots.yaml",
                "image: dots.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: "
                "0.65\nfree_thresh: 0.196\n");
  const world::Catalog cat = world::Catalog::Load(SourcePath("maps/objects.yaml"));
  const scenario::WallsImport w = scenario::ImportMapServerWalls(yaml, {}, cat);
  EXPECT_EQ(w.walls.size(), 498u * 498u);
  EXPECT_EQ(w.occupied_cells, 498 * 498);
}

// Box2D holds convex polygons of at most 8 vertices: an L-shaped top and a 12-gon go out as
// convex pieces of the same area (before, the L came back as its convex hull, 3.0 -> 3.5 m2, and
// the 12-gon as one polygon Box2D cannot take).
TEST(Flatland, APolygonBox2dCannotHoldGoesAsConvexPiecesOfTheSameArea) {
  TempDir tmp;
  world::ObjectType t;
  t.name = "ltable";
  t.id = 42;
  t.top.push_back(world::Shape::Polygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  std::vector<Point2> round;
  for (int k = 0; k < 12; ++k)
    round.emplace_back(4 + std::cos(k * M_PI / 6), std::sin(k * M_PI / 6));
  t.top.push_back(world::Shape::Polygon(round));
  t.legs.push_back(world::Shape::Circle({0.1, 0.1}, 0.03));
  const double round_area = world::SignedArea(round);
  const std::string yaml = scenario::FlatlandModelYaml(t, {});
  const YAML::Node root = YAML::Load(yaml);
  int polygons = 0;
  for (const auto& body : root["bodies"])
    for (const auto& fp : body["footprints"]) {
      if (fp["type"].as<std::string>() != "polygon") continue;
      ++polygons;
      std::vector<Point2> v;
      for (const auto& p : fp["points"]) v.emplace_back(p[0].as<double>(), p[1].as<double>());
      EXPECT_LE(v.size(), 8u);
      EXPECT_EQ(world::ConvexHull(v).size(), v.size()) << "a piece is not convex";
    }
  EXPECT_GE(polygons, 4);  // the L in two, the 12-gon in two
  const world::ObjectType back =
      scenario::ReadFlatlandModel(tmp.Write("42_ltable.model.yaml", yaml), {});
  double area = 0;
  for (const auto& s : back.top) area += s.Area();
  EXPECT_NEAR(area, 3.0 + round_area, 1e-9);
}

// Layer names are quoted by the YAML emitter: a quote, a backslash or a newline with a key
// after it stays inside the name, in the world file and in every model file, and the export
// imports back with the same layers.
TEST(Flatland, LayerNamesAreQuotedNotPasted) {
  TempDir tmp;
  const world::Map original = world::Map::Load(SourcePath("maps/test/scenario7.yaml"));
  scenario::FlatlandOptions o;
  o.laser_layer = "legs\"], injected: [\"x";
  o.top_layer = "tops\\\nevil: 1";
  OutputSet out(tmp.File("fl"));
  scenario::ExportFlatland(original, o, out);
  out.Commit();
  const YAML::Node world = YAML::LoadFile(tmp.File("fl/map.world.yaml"));
  ASSERT_TRUE(world["layers"].IsSequence());
  EXPECT_FALSE(world["injected"]);
  EXPECT_FALSE(world["evil"]);
  const YAML::Node names = world["layers"][0]["name"];
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[1].as<std::string>(), o.laser_layer);
  EXPECT_EQ(names[2].as<std::string>(), o.top_layer);
  for (const auto& entry : fs::directory_iterator(tmp.File("fl/models"))) {
    const YAML::Node model = YAML::LoadFile(entry.path().string());
    EXPECT_FALSE(model["evil"]) << entry.path();
    for (const auto& body : model["bodies"])
      for (const auto& f : body["footprints"]) {
        const std::string layer = f["layers"][0].as<std::string>();
        EXPECT_TRUE(layer == o.laser_layer || layer == o.top_layer) << layer;
      }
  }
  const auto in = scenario::ImportFlatland(tmp.File("fl/map.world.yaml"), "", o);
  EXPECT_EQ(in.objects.size(), original.objects().size());
}

// render -> map_server import (with the placements) -> render: under 1 % of the cells differ.
TEST(MapServer, RenderedMapImportsBack) {
  TempDir tmp;
  const world::Map original = world::Map::Load(SourcePath("maps/test/scenario7.yaml"));
  OutputSet out(tmp.path());
  AddMapServer(out, "map", world::OccupancyMap(original, 0.05));
  out.Commit();
  scenario::Placements placed;
  for (const auto& o : original.objects()) placed.emplace_back(o.type, o.pose);
  const auto walls =
      scenario::ImportMapServerWalls(tmp.File("map.yaml"), placed, original.catalog());
  world::MapSpec spec;
  spec.name = "back";
  spec.catalog = "x";
  spec.bounds = walls.bounds;
  spec.walls = walls.walls;
  spec.objects = placed;
  spec.paths = original.paths();
  const world::Map back =
      world::Map::Parse(world::MapYaml(spec), tmp.File("b.yaml"), &original.catalog());
  EXPECT_LT(DifferentShare(original, back, world::Layer::kLegs), 0.01);
  EXPECT_LT(DifferentShare(original, back, world::Layer::kFootprints), 0.01);
  ExpectSameObjectsAndPaths(original, back);
  // Without placements every occupied cell is a wall, legs included.
  const auto slam = scenario::ImportMapServerWalls(tmp.File("map.yaml"), {}, original.catalog());
  EXPECT_GT(slam.walls.size(), walls.walls.size());
}

// map_server's modes on a 4x1 image of 0, 100, 200, 255 (thresholds 0.65 / 0.196).
TEST(MapServer, ModesAndNegateAsMapServerReadsThem) {
  TempDir tmp;
  cv::Mat img(1, 4, CV_8U);
  img.at<unsigned char>(0, 0) = 0;
  img.at<unsigned char>(0, 1) = 100;
  img.at<unsigned char>(0, 2) = 200;
  img.at<unsigned char>(0, 3) = 255;
  const Bytes png = EncodePng(img);
  std::ofstream(tmp.File("m.png"), std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), png.size());
  auto read = [&](const std::string& extra) {
    tmp.Write("m.yaml", "image: m.png\nresolution: 0.1\norigin: [0, 0, 0]\n" + extra);
    const Grid8 g = ReadMapServer(tmp.File("m.yaml"));
    return std::vector<int>{g.at(0, 0), g.at(1, 0), g.at(2, 0), g.at(3, 0)};
  };
  EXPECT_EQ(read(""), (std::vector<int>{100, 255, 255, 0}));  // p = 1, 0.61, 0.22, 0
  EXPECT_EQ(read("mode: trinary\nnegate: 1\n"), (std::vector<int>{0, 255, 100, 100}));
  EXPECT_EQ(read("mode: scale\n"), (std::vector<int>{100, 89, 4, 0}));
  EXPECT_EQ(read("mode: raw\n"), (std::vector<int>{0, 100, 255, 255}));
}

TEST(Scenario, JsonRoundTripAndPaperFormat) {
  TempDir tmp;
  world::MapPath p;
  p.name = "p1";
  p.start = {1.5, -2.25, 0.5};
  p.goals = {{3, 4}, {5.125, 6}};
  const std::string f = tmp.Write("s.json", scenario::ScenarioJson({p}, "map.yaml"));
  const auto back = scenario::ReadScenarioJson(f);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "p1");
  EXPECT_EQ(back[0].start.theta, 0.5);
  EXPECT_EQ(back[0].goals, p.goals);
  // The paper's files: initial_pos without a heading, no names.
  const auto paper = scenario::ReadScenarioJson(tmp.Write(
      "paper.json",
      "{\"robot_paths\": [{\"initial_pos\": [9.03, 0.06], \"subgoals\": [[9.0, 6.4]]}]}"));
  ASSERT_EQ(paper.size(), 1u);
  EXPECT_EQ(paper[0].name, "p1");
  EXPECT_EQ(paper[0].start.theta, 0.0);
}

// Bad input: exit 2, one line naming the file and field, no output.
TEST(ImportExportTools, BadInputExitsTwoNamingFileAndField) {
  TempDir tmp;
  using testing::ExpectBadInput;
  const std::string out = tmp.File("out");
  const std::string map = out + "/m.yaml";
  tmp.Write("nomap.yaml", "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectBadInput("import", "map-server " + tmp.File("nomap.yaml") + " --out " + map, tmp, out,
                 {"nomap.yaml", "image", "not found"});
  ASSERT_EQ(testing::RunTool("render", "--map maps/test/scenario8.yaml --out " + tmp.File("r"), tmp)
                .status,
            0);
  const std::string good = ReadFile(tmp.File("r/map.yaml"));
  tmp.Write("r/mode.yaml", good + "mode: fancy\n");
  ExpectBadInput("import", "map-server " + tmp.File("r/mode.yaml") + " --out " + map, tmp, out,
                 {"mode.yaml", "mode", "fancy"});
  tmp.Write("r/nan.yaml", "image: map.pgm\nresolution: .nan\norigin: [0, 0, 0]\n");
  ExpectBadInput("import", "map-server " + tmp.File("r/nan.yaml") + " --out " + map, tmp, out,
                 {"nan.yaml", "resolution"});
  tmp.Write("place.yaml", "objects:\n  - {type: sofa, pose: [1, 1, 0]}\n");
  ExpectBadInput("import",
                 "map-server " + tmp.File("r/map.yaml") + " --placements " +
                     tmp.File("place.yaml") + " --out " + map,
                 tmp, out, {"place.yaml", "objects[0].type", "unknown catalog type"});
  tmp.Write("s.json", "{\"map_path\": \"map.yaml\"}");
  ExpectBadInput("import",
                 "map-server " + tmp.File("r/map.yaml") + " --scenario " + tmp.File("s.json") +
                     " --out " + map,
                 tmp, out, {"s.json", "robot_paths"});
  ASSERT_EQ(
      testing::RunTool("export", "flatland maps/test/scenario8.yaml --out " + tmp.File("fl"), tmp)
          .status,
      0);
  tmp.Write("fl/models/5_table5.model.yaml", "bodies:\n  - name: top\n    color: [1, 1, 1, 1]\n");
  ExpectBadInput("import", "flatland " + tmp.File("fl/map.world.yaml") + " --out " + map, tmp, out,
                 {"5_table5.model.yaml", "bodies", "no footprints"});
  ExpectBadInput(
      "generate",
      "--count 2 --seed 1 --room-max 3.5 --room-min 3 --min-groups 6 --attempts 3 --out " + out,
      tmp, out, {"unsatisfiable", "min-groups"});
}

TEST(ImportExportTools, ImportedMapRunsThroughTheTools) {
  TempDir tmp;
  ASSERT_EQ(
      testing::RunTool("export", "flatland maps/test/scenario8.yaml --out " + tmp.File("fl"), tmp)
          .status,
      0);
  const auto r =
      testing::RunTool("import",
                       "flatland " + tmp.File("fl/map.world.yaml") + " --scenario " +
                           tmp.File("fl/scenario.json") + " --out " + tmp.File("m/s8.yaml"),
                       tmp);
  ASSERT_EQ(r.status, 0) << r.err;
  const world::Map back = world::Map::Load(tmp.File("m/s8.yaml"));
  ExpectSameObjectsAndPaths(world::Map::Load(SourcePath("maps/test/scenario8.yaml")), back);
  EXPECT_EQ(testing::RunTool("plan",
                             "--map " + tmp.File("m/s8.yaml") + " --start 11,8 --goal 19,8 --out " +
                                 tmp.File("p"),
                             tmp)
                .status,
            0);
}

}  // namespace
}  // namespace imaginav

namespace imaginav {
namespace {

TEST(ImportExportTools, HelpExitsZeroWithAnExample) {
  TempDir tmp;
  for (const char* args : {"generate --help", "import --help", "import map-server --help",
                           "import flatland --help", "export --help", "export flatland --help"}) {
    const std::string a(args);
    const std::string tool = a.substr(0, a.find(' '));
    const std::string cmd =
        std::string(IMAGINAV_BIN_DIR) + "/imaginav-" + a + " > " + tmp.File("h.txt");
    ASSERT_EQ(std::system(cmd.c_str()), 0) << args;
    if (a.find(' ', tool.size() + 1) == std::string::npos || a.rfind("generate", 0) == 0) {
      EXPECT_NE(ReadFile(tmp.File("h.txt")).find("Example"), std::string::npos) << args;
    }
  }
}

}  // namespace
}  // namespace imaginav
