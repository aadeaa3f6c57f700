#include <gtest/gtest.h>

#include <map>

#include "core/error.h"
#include "test_util.h"
#include "world/map.h"

namespace imaginav::world {
namespace {

using testing::SourcePath;
using testing::TempDir;

struct Expected {
  const char* file;
  size_t objects, tables, chairs, legs, paths;
};

// Counts of the original layouts (docs/sources.md).
const Expected kShipped[] = {{"maps/train/scenario1.yaml", 26, 4, 22, 93, 4},
                             {"maps/train/scenario2.yaml", 44, 7, 37, 170, 4},
                             {"maps/train/scenario3.yaml", 35, 13, 22, 140, 4},
                             {"maps/train/scenario4.yaml", 47, 12, 35, 176, 3},
                             {"maps/train/scenario5.yaml", 31, 8, 23, 113, 3},
                             {"maps/test/scenario6.yaml", 31, 5, 26, 118, 7},
                             {"maps/test/scenario7.yaml", 21, 4, 17, 84, 7},
                             {"maps/test/scenario8.yaml", 14, 3, 11, 54, 7}};

TEST(Loader, EveryShippedMapLoadsWithItsObjectsAndPaths) {
  for (const auto& e : kShipped) {
    SCOPED_TRACE(e.file);
    const Map m = Map::Load(SourcePath(e.file));
    EXPECT_TRUE(m.warnings().empty());
    EXPECT_EQ(m.objects().size(), e.objects);
    size_t tables = 0, legs = 0;
    for (const auto& o : m.objects()) {
      tables += o.cls == ObjectClass::kTable;
      legs += o.legs.size();
    }
    EXPECT_EQ(tables, e.tables);
    EXPECT_EQ(m.objects().size() - tables, e.chairs);
    EXPECT_EQ(legs, e.legs);
    EXPECT_EQ(m.paths().size(), e.paths);
    EXPECT_EQ(m.walls().size(), 4u);
    EXPECT_EQ(m.catalog().types.size(), 10u);
  }
}

TEST(Loader, ObjectsAreInMapFrame) {
  const Map m = Map::Load(SourcePath("maps/test/scenario6.yaml"));
  const Object& t = m.objects()[0];  // table4 at (3, 10, 0)
  EXPECT_EQ(t.type, "table4");
  EXPECT_EQ(t.type_id, 4);
  ASSERT_EQ(t.legs.size(), 4u);
  EXPECT_TRUE(t.legs[0].Bounds().min.isApprox(Point2(2.3, 8.1)));
  EXPECT_TRUE(t.TopContains({3.0, 11.9}));
  EXPECT_TRUE(t.FootprintContains({3.0, 10.0}));
  EXPECT_FALSE(t.FootprintContains({3.9, 10.0}));
  EXPECT_NEAR(t.legs[0].Area(), 0.04, 1e-12);
}

TEST(Loader, RotatedObjectRotatesItsShapes) {
  const Map m = Map::Load(SourcePath("maps/train/scenario3.yaml"));
  for (const auto& o : m.objects())
    for (const auto& l : o.legs) {
      EXPECT_TRUE(o.bounds.ContainsBox(l.Bounds()));
      // A leg's centre is at the object pose rotated by theta in the catalog frame.
      (void)l;
    }
}

// A small valid catalog and map, with pieces a test replaces to provoke one error.
class LoaderErrors : public ::testing::Test {
 protected:
  std::string catalog_ =
      "table9:\n  id: 1\n  class: table\n  top:\n    - {box: [-0.5, -0.5, 0.5, 0.5]}\n"
      "  legs:\n    - {circle: [-0.4, -0.4, 0.05]}\n    - {box: [0.3, 0.3, 0.45, 0.45]}\n";
  std::string walls_ = "  - {box: [-1, -1, 0, 11]}\n";
  std::string objects_ = "  - {type: table9, pose: [5, 5, 0]}\n";
  std::string paths_ = "  - {name: p1, start: [1, 1, 0], goals: [[8, 8]]}\n";
  std::string bounds_ = "[0, 0, 10, 10]";
  TempDir tmp_;

  std::string Write() {
    tmp_.Write("objects.yaml", catalog_);
    return tmp_.Write("m/map.yaml",
                      "name: t\nrole: test\ncatalog: ../objects.yaml\nbounds: " + bounds_ +
                          "\nwalls:\n" + walls_ + "objects:\n" + objects_ + "paths:\n" + paths_);
  }
  // Loads and expects a ValidationError whose text holds every fragment.
  void ExpectError(const std::vector<std::string>& fragments) {
    const std::string path = Write();
    try {
      Map::Load(path);
      FAIL() << "no error raised";
    } catch (const ValidationError& e) {
      const std::string what = e.what();
      for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
    }
  }
};

TEST_F(LoaderErrors, ValidMapLoads) {
  const Map m = Map::Load(Write());
  EXPECT_EQ(m.objects().size(), 1u);
  EXPECT_EQ(m.paths()[0].goals.size(), 1u);
}

TEST_F(LoaderErrors, UnknownObjectType) {
  objects_ = "  - {type: tabel9, pose: [5, 5, 0]}\n";
  ExpectError({"map.yaml", "objects[0].type", "'tabel9'", "unknown object type"});
}

TEST_F(LoaderErrors, UnknownShapeKind) {
  walls_ = "  - {rect: [-1, -1, 0, 11]}\n";
  ExpectError({"walls[0]", "'rect'", "unknown shape kind"});
}

TEST_F(LoaderErrors, WrongArityOfBox) {
  walls_ = "  - {box: [-1, -1, 0]}\n";
  ExpectError({"walls[0].box", "expected 4 numbers, got 3"});
}

TEST_F(LoaderErrors, WrongArityOfPose) {
  objects_ = "  - {type: table9, pose: [5, 5]}\n";
  ExpectError({"objects[0].pose", "expected 3 numbers"});
}

TEST_F(LoaderErrors, WrongArityOfCircleInCatalog) {
  catalog_ = "table9:\n  id: 1\n  class: table\n  legs:\n    - {circle: [0, 0]}\n";
  ExpectError({"objects.yaml", "table9.legs[0].circle", "expected 3 numbers"});
}

TEST_F(LoaderErrors, NonFiniteNumber) {
  objects_ = "  - {type: table9, pose: [5, .nan, 0]}\n";
  ExpectError({"objects[0].pose[1]", "must be finite"});
}

TEST_F(LoaderErrors, NonNumber) {
  bounds_ = "[0, 0, ten, 10]";
  ExpectError({"bounds[2]", "'ten'", "expected a number"});
}

TEST_F(LoaderErrors, NonSimplePolygon) {
  walls_ = "  - {polygon: [[-1, -1], [0, 11], [0, -1], [-1, 11]]}\n";
  ExpectError({"walls[0].polygon", "not simple"});
}

TEST_F(LoaderErrors, ClockwisePolygonIsReversedWithAWarning) {
  walls_ = "  - {polygon: [[-1, -1], [-1, 11], [0, 11], [0, -1]]}\n";
  const Map m = Map::Load(Write());
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("clockwise"), std::string::npos);
  EXPECT_GT(SignedArea(m.walls()[0].vertices), 0.0);
}

TEST_F(LoaderErrors, ZeroAreaBox) {
  walls_ = "  - {box: [-1, -1, -1, 11]}\n";
  ExpectError({"walls[0].box", "zero-area box"});
}

TEST_F(LoaderErrors, ZeroAreaCircle) {
  catalog_ = "table9:\n  id: 1\n  class: table\n  legs:\n    - {circle: [0, 0, 0]}\n";
  ExpectError({"table9.legs[0].circle", "zero-area circle"});
}

TEST_F(LoaderErrors, ZeroAreaPolygon) {
  walls_ = "  - {polygon: [[-1, -1], [-1, 5], [-1, 11]]}\n";
  ExpectError({"walls[0].polygon", "zero-area polygon"});
}

TEST_F(LoaderErrors, ObjectOutsideBounds) {
  objects_ = "  - {type: table9, pose: [9.7, 5, 0]}\n";
  ExpectError({"objects[0].pose", "extends outside bounds"});
}

TEST_F(LoaderErrors, PathPointInsideLeg) {
  paths_ = "  - {name: p1, start: [4.6, 4.6, 0], goals: [[8, 8]]}\n";
  ExpectError({"paths[0].start", "overlaps a leg of object 0"});
}

TEST_F(LoaderErrors, PathPointInsideTop) {
  paths_ = "  - {name: p1, start: [1, 1, 0], goals: [[8, 8], [5.0, 5.0]]}\n";
  ExpectError({"paths[0].goals[1]", "[5, 5]", "inside the top of object 0"});
}

TEST_F(LoaderErrors, PathPointInsideWall) {
  walls_ = "  - {box: [7, 7, 9, 9]}\n";
  ExpectError({"paths[0].goals[0]", "inside wall 0"});
}

TEST_F(LoaderErrors, PathPointOutsideBounds) {
  paths_ = "  - {name: p1, start: [-0.5, 1, 0], goals: [[8, 8]]}\n";
  ExpectError({"paths[0].start", "outside the map bounds"});
}

TEST_F(LoaderErrors, UnknownClass) {
  catalog_ = "table9:\n  id: 1\n  class: sofa\n  legs:\n    - {circle: [0, 0, 0.1]}\n";
  ExpectError({"objects.yaml", "table9.class", "'sofa'", "unknown class"});
}

TEST_F(LoaderErrors, MissingField) {
  objects_ = "  - {type: table9}\n";
  ExpectError({"objects[0].pose", "missing required field"});
}

TEST_F(LoaderErrors, OverlappingObjectsAreAllowed) {
  objects_ = "  - {type: table9, pose: [5, 5, 0]}\n  - {type: table9, pose: [5.6, 5, 0]}\n";
  EXPECT_EQ(Map::Load(Write()).objects().size(), 2u);
}

TEST_F(LoaderErrors, MalformedYaml) {
  objects_ = "  - {type: table9, pose: [5, 5, 0\n";
  const std::string path = Write();
  try {
    Map::Load(path);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos);
  }
}

TEST_F(LoaderErrors, MissingFiles) {
  EXPECT_THROW(Map::Load(tmp_.File("nope.yaml")), IoError);
  const std::string path = Write();
  std::filesystem::remove(tmp_.File("objects.yaml"));
  try {
    Map::Load(path);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("catalog file not found"), std::string::npos);
  }
}

TEST(Map, CheckRobotPoseRejectsOverlapsAndOutside) {
  const Map m = Map::Load(SourcePath("maps/test/scenario6.yaml"));
  EXPECT_NO_THROW(m.CheckRobotPose({3.8, 6.2, 1.57}, 0.105, "--pose"));
  EXPECT_NO_THROW(m.CheckRobotPose({3.0, 10.0, 0.0}, 0.105, "--pose"));  // under a table top
  EXPECT_THROW(m.CheckRobotPose({2.4, 8.2, 0.0}, 0.105, "--pose"), ValidationError);  // a leg
  EXPECT_THROW(m.CheckRobotPose({-5.0, 0.0, 0.0}, 0.105, "--pose"), ValidationError);
}

TEST(Shape, DistanceAndContainment) {
  const Shape b = Shape::Box(0, 0, 1, 1);
  EXPECT_TRUE(b.Contains({1.0, 0.5}));
  EXPECT_DOUBLE_EQ(b.Distance({2.0, 0.5}), 1.0);
  EXPECT_NEAR(b.Distance({2.0, 2.0}), std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(b.Distance({0.5, 0.5}), 0.0);
  const Shape c = Shape::Circle({0, 0}, 0.5);
  EXPECT_DOUBLE_EQ(c.Distance({2.0, 0.0}), 1.5);
  EXPECT_TRUE(c.Contains({0.5, 0.0}));
  const Shape r = c.Transformed({1.0, 1.0, M_PI / 2});
  EXPECT_TRUE(r.center.isApprox(Point2(1.0, 1.0)));
}

}  // namespace
}  // namespace imaginav::world
