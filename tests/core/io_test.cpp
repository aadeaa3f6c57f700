#include "core/io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "core/error.h"
#include "core/options.h"
#include "core/yaml_reader.h"
#include "test_util.h"

namespace imaginav {
namespace {

using testing::TempDir;

TEST(Grid2D, IndexAndWorldConversions) {
  Grid8 g(4, 3, 0.5, Point2(-1.0, 2.0), 7);
  EXPECT_EQ(g.size(), 12u);
  EXPECT_EQ(g.at(3, 2), 7);
  EXPECT_EQ(g.WorldToCell({-1.0, 2.0}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(g.WorldToCell({0.74, 3.26}), Eigen::Vector2i(3, 2));
  EXPECT_EQ(g.WorldToCell({-1.01, 2.0}), Eigen::Vector2i(-1, 0));
  EXPECT_TRUE(g.CellCenter(1, 1).isApprox(Point2(-0.25, 2.75)));
  EXPECT_FALSE(g.InBounds(4, 0));
}

TEST(Pgm, RowZeroIsTopOfGrid) {
  Grid8 g(3, 2, 0.05, Point2(0, 0), 0);
  g.at(0, 1) = 9;  // top-left in the image
  const cv::Mat img = GridToImage(g);
  EXPECT_EQ(img.at<unsigned char>(0, 0), 9);
  EXPECT_EQ(img.at<unsigned char>(1, 0), 0);
  const Grid8 back = ImageToGrid(img, 0.05, Point2(0, 0));
  EXPECT_EQ(back.data(), g.data());
}

// An image's size is checked from its header before anything is decoded: a PGM or PNG claiming
// 100000 x 100000 pixels is an input error naming the file and the size (before, OpenCV's
// allocation failed as an internal error), and a 16-bit PGM is refused by name.
TEST(Pgm, HeaderSizesAreCheckedBeforeDecoding) {
  testing::TempDir tmp;
  auto refused = [&](const std::string& name, const std::string& bytes, const std::string& why) {
    const std::string file = tmp.Write(name, bytes);
    try {
      DecodeImageFile(file);
      ADD_FAILURE() << name << " decoded";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused("huge.pgm", "P5\n100000 100000\n255\n" + std::string(64, '\0'), "100000 x 100000");
  refused("comment.pgm", "P5 # a comment\n5000 # width\n5000\n255\n" + std::string(64, '\0'),
          "beyond the image limit");
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\x00\x01\x86\xa0\x00\x01\x86\xa0", 8);  // 100000 x 100000
  png += std::string(32, '\0');
  refused("huge.png", png, "100000 x 100000");
  refused("deep.pgm", "P5\n4 4\n65535\n" + std::string(32, '\0'), "16-bit");
  // Other formats OpenCV would decode without the size check (a colour PPM of 100000 x 100000
  // made OpenCV throw its own exception: found by the compare fuzz target).
  refused("huge.ppm", "P6\n100000 100000\n255\n", "not a PGM or PNG image");
  refused("image.bmp", "BM" + std::string(64, '\0'), "not a PGM or PNG image");
  // A small 8-bit image still decodes.
  const cv::Mat ok = DecodeImageFile(tmp.Write("ok.pgm", "P5\n3 2\n255\n" + std::string(6, 'x')));
  EXPECT_EQ(ok.cols, 3);
  EXPECT_EQ(ok.rows, 2);
}

TEST(MapServer, RoundTripKeepsOccupancyResolutionAndOrigin) {
  TempDir tmp;
  Grid8 occ(7, 5, 0.05, Point2(-6.0, -6.0), kOccFree);
  occ.at(1, 1) = kOccOccupied;
  occ.at(6, 4) = kOccOccupied;
  occ.at(2, 3) = kOccUnknown;
  OutputSet out(tmp.path());
  AddMapServer(out, "m", occ);
  out.Commit();
  MapServerInfo info;
  const Grid8 back = ReadMapServer(tmp.File("m.yaml"), &info);
  EXPECT_TRUE(back.SameGeometry(occ));
  EXPECT_EQ(back.data(), occ.data());
  EXPECT_EQ(info.image, "m.pgm");
  EXPECT_DOUBLE_EQ(info.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(info.free_thresh, 0.196);
  EXPECT_EQ(info.negate, 0);
}

TEST(MapServer, MissingFieldIsNamed) {
  TempDir tmp;
  const std::string y = tmp.Write("m.yaml", "image: m.pgm\norigin: [0, 0, 0]\n");
  try {
    ReadMapServer(y);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "resolution");
    EXPECT_NE(std::string(e.what()).find(y), std::string::npos);
  }
}

TEST(OutputSet, CommitWritesAllFilesAndNoTemporaries) {
  TempDir tmp;
  OutputSet out(tmp.File("a/b"));
  out.Add("x.txt", std::string("hello"));
  out.Add("y.txt", std::string("world"));
  out.Commit();
  EXPECT_EQ(ReadFile(tmp.File("a/b/x.txt")), "hello");
  EXPECT_EQ(ReadFile(tmp.File("a/b/y.txt")), "world");
  int n = 0;
  for (auto& e : std::filesystem::directory_iterator(tmp.File("a/b"))) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 2);
}

TEST(OutputSet, UnwritableFolderFailsWithoutCreatingAnything) {
  if (geteuid() == 0) GTEST_SKIP() << "root ignores permissions; the tools test covers a file path";
  TempDir tmp;
  const std::string ro = tmp.File("ro");
  std::filesystem::create_directories(ro);
  chmod(ro.c_str(), 0555);
  OutputSet out(ro + "/sub");
  out.Add("x", std::string("1"));
  EXPECT_THROW(out.Commit(), IoError);
  EXPECT_FALSE(std::filesystem::exists(ro + "/sub"));
}

TEST(OutputSet, OutputPathThatIsAFileFails) {
  TempDir tmp;
  const std::string f = tmp.Write("file", "x");
  OutputSet out(f + "/sub");
  out.Add("x", std::string("1"));
  EXPECT_THROW(out.Commit(), IoError);
  EXPECT_THROW(CheckOutputDir(f), IoError);
}

TEST(ReadFile, MissingFileNamesIt) {
  try {
    ReadFile("/nonexistent/imaginav.yaml");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/imaginav.yaml");
  }
}

TEST(Csv, DoublesRoundTripAndRowsAreChecked) {
  CsvWriter w({"a", "b", "c"});
  w.Col(0.1).Col(1e300).Col("x,y").EndRow();
  w.Col(HUGE_VAL).Col(3).Col("q").EndRow();
  EXPECT_EQ(w.str(), "a,b,c\n0.1,1e+300,\"x,y\"\ninf,3,q\n");
  EXPECT_EQ(std::strtod(FormatDouble(0.1 + 0.2).c_str(), nullptr), 0.1 + 0.2);
}

TEST(ParsePose, AcceptsThreeNumbersAndRejectsTheRest) {
  const Pose2 p = ParsePose("3.8,6.2,1.5708", "--pose");
  EXPECT_DOUBLE_EQ(p.x, 3.8);
  EXPECT_DOUBLE_EQ(p.theta, 1.5708);
  EXPECT_THROW(ParsePose("1,2", "--pose"), ValidationError);
  EXPECT_THROW(ParsePose("1,2,x", "--pose"), ValidationError);
  EXPECT_THROW(ParsePose("1,nan,0", "--pose"), ValidationError);
  EXPECT_THROW(ParsePose("1,2,3,4", "--pose"), ValidationError);
}

TEST(Options, ValidationNamesFieldAndValue) {
  try {
    RequireRange("laser options", "range_max", -1.0, 0.0, 10.0);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "range_max");
    EXPECT_EQ(e.value(), "-1");
    EXPECT_EQ(std::string(e.what()), "laser options: range_max = -1: must be in [0, 10]");
  }
  EXPECT_THROW(RequireFinite("o", "f", NAN), ValidationError);
  EXPECT_THROW(RequirePositive("o", "f", 0.0), ValidationError);
  EXPECT_NO_THROW(RequireNonNegative("o", "f", 0.0));
}

TEST(Geometry, TransformAndNormalize) {
  const Pose2 p{1.0, 2.0, M_PI / 2};
  EXPECT_TRUE(p.Transform({1.0, 0.0}).isApprox(Point2(1.0, 3.0)));
  EXPECT_NEAR(NormalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-M_PI / 2 - 2 * M_PI), -M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace imaginav

namespace imaginav {
namespace {

TEST(Temporaries, OnlyStaleOnesOfTheExactPatternAreRemoved) {
  testing::TempDir tmp;
  // A pid that is gone: a child that has exited and was reaped.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  waitpid(child, nullptr, 0);
  const std::string dead = std::to_string(child), live = std::to_string(getpid());
  const std::string host = HostName();
  const std::string stale = ".episodes.csv.tmp~" + host + "~" + dead + "~0123abcd";
  const std::string mine = ".episodes.csv.tmp~" + host + "~" + live + "~0123abcd";
  const std::string remote = ".episodes.csv.tmp~elsewhere" + host + "~" + dead + "~0123abcd";
  EXPECT_TRUE(IsStaleTemporary(stale));
  // With the extension kept last, as a model file's temporary is named.
  EXPECT_TRUE(IsStaleTemporary(".m.tmp~" + host + "~" + dead + "~0123abcd.pt"));
  EXPECT_FALSE(IsStaleTemporary(".m.tmp~" + host + "~" + live + "~0123abcd.pt"));
  const std::string kept =
      std::filesystem::path(TempName("/some/dir/m.pt", true)).filename().string();
  EXPECT_EQ(kept.rfind(".m.tmp~" + host + "~" + live + "~", 0), 0u) << kept;
  EXPECT_EQ(std::filesystem::path(kept).extension(), ".pt") << kept;
  EXPECT_FALSE(IsStaleTemporary(kept));
  EXPECT_FALSE(IsStaleTemporary(mine));    // this process is alive
  EXPECT_FALSE(IsStaleTemporary(remote));  // another host's process: not ours to judge
  for (const std::string& other :
       {std::string(".notes.tmp.txt"), ".x.tmp~" + host + "~" + dead + "~12",
        "x.tmp~" + host + "~" + dead + "~0123abcd", ".x.tmp~" + host + "~" + dead + "~0123abcg",
        ".x.tmp~" + host + "~~0123abcd", std::string("plain.csv")})
    EXPECT_FALSE(IsStaleTemporary(other)) << other;
  for (const std::string& n :
       {stale, mine, remote, std::string(".notes.tmp.txt"), std::string("keep.csv")})
    tmp.Write(n, "x");
  RemoveStaleTemporaries(tmp.path());
  EXPECT_FALSE(std::filesystem::exists(tmp.File(stale)));
  EXPECT_TRUE(std::filesystem::exists(tmp.File(mine)));
  EXPECT_TRUE(std::filesystem::exists(tmp.File(remote)));
  EXPECT_TRUE(std::filesystem::exists(tmp.File(".notes.tmp.txt")));
  EXPECT_TRUE(std::filesystem::exists(tmp.File("keep.csv")));
}

}  // namespace
}  // namespace imaginav

namespace imaginav {
namespace {

// Strict inputs: special files, repeated keys, alias amplification, integers wider than int.
TEST(StrictInput, SpecialFilesAreRefusedWithoutBlocking) {
  testing::TempDir tmp;
  const std::string fifo = tmp.File("fifo.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(LoadYamlFile(fifo), IoError);  // would block forever if opened
  EXPECT_THROW(ReadFile("/dev/zero"), IoError);
}

TEST(StrictInput, DuplicateKeysFailNamingTheKeyAndLine) {
  try {
    ParseYamlText("a: 1\nb: {c: 2, c: 3}\n", "f.yaml");
    FAIL() << "accepted a repeated key";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("c"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ParseYamlText("a: {c: 1}\nb: {c: 2}\n", "f.yaml"));
}

TEST(StrictInput, AliasAmplificationIsBounded) {
  // Seven levels of ten aliases each: 10^7 nodes once expanded.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 6; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *l" : "*l") + std::to_string(i - 1);
    text += "]\n";
  }
  try {
    ParseYamlText(text, "bomb.yaml");
    FAIL() << "accepted an alias bomb";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("aliases"), std::string::npos) << e.what();
  }
}

// An alias inside the node it names is a cycle (found by the map fuzzer: the walk recursed until
// the stack ran out); deep nesting is bounded too. A node aliased many times is fine.
TEST(StrictInput, AliasCyclesAndDeepNestingAreRefused) {
  EXPECT_THROW(ParseYamlText("a: &a [1, *a]\n", "cycle.yaml"), ParseError);
  try {
    ParseYamlText("a: &a {b: [*a]}\n", "cycle.yaml");
    FAIL() << "accepted a cycle";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseYamlText(std::string(600, '[') + std::string(600, ']'), "deep.yaml"),
               ParseError);
  EXPECT_NO_THROW(ParseYamlText("a: &a [1, 2]\nb: [*a, *a, *a]\nc: *a\n", "ok.yaml"));
}

TEST(StrictInput, IntegersWiderThanIntAreRefused) {
  const YamlReader r("f.yaml", ParseYamlText("n: 4294967297\nm: 7\n", "f.yaml"));
  EXPECT_THROW(r["n"].AsInt32(), ValidationError);
  EXPECT_EQ(r["m"].AsInt32(), 7);
  EXPECT_EQ(r["n"].AsInt(), 4294967297LL);
}

// RFC 4648's test vectors.
TEST(Base64, TheStandardsVectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\xfe\x00", 3)), "//4A");
}

}  // namespace
}  // namespace imaginav
