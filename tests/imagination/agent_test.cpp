#include "imagination/agent.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "core/error.h"
#include "core/io.h"
#include "imagination/model_info.h"
#include "sensing/egocentric.h"
#include "test_util.h"

namespace imaginav::imagination {
namespace {

namespace fs = std::filesystem;

const world::Map& Scenario6() {
  static const world::Map m = world::Map::Load(testing::SourcePath("maps/test/scenario6.yaml"));
  return m;
}

// What the robot sees at a pose among scenario6's tables.
struct Seen {
  Pose2 pose{3.8, 7.6, 1.57};
  sensing::Scan scan;
  Grid8 obs;
  Seen() {
    const sensing::SemanticLaser laser(Scenario6());
    std::mt19937_64 rng(1);
    scan = laser.Cast(pose, &rng);
    obs = sensing::ObservationGrid(scan, sensing::kObservedSize);
  }
  AgentInput Input() const { return {&Scenario6(), pose, &scan, &obs}; }
};

TEST(Agent, BuiltinsByName) {
  const std::string models = testing::SourcePath("models");
  for (const auto& name : BuiltinAgents()) {
    const auto a = MakeAgent(name, {}, models);
    EXPECT_EQ(a->name(), name);
    EXPECT_EQ(a->imagines(), name != "none");
    EXPECT_EQ(a->model(), nullptr);
  }
  EXPECT_TRUE(IsBuiltinAgent("oracle"));
  EXPECT_FALSE(IsBuiltinAgent("unet60"));
}

TEST(Agent, OracleImaginesTheTrueFootprintsWithAFullMask) {
  const Seen s;
  const ImaginationWindow w = MakeAgent("oracle", {}, "")->Imagine(s.Input());
  const Grid8 truth = sensing::GroundTruth(Scenario6(), s.pose.position(), 60, false);
  EXPECT_EQ(w.occupied.data(), truth.data());
  EXPECT_EQ(w.occupied.origin(), s.obs.origin());
  for (float m : w.mask.data()) EXPECT_EQ(m, 1.f);
}

TEST(Agent, DilateCoversEveryObjectHitAndGrowsWithItsRadius) {
  const Seen s;
  const Grid8 hits = sensing::ObjectHits(s.obs);
  ASSERT_GT(std::count(hits.data().begin(), hits.data().end(), 1), 0);
  AgentOptions small, large;
  small.dilate_radius = 0.05;
  large.dilate_radius = 0.3;
  const ImaginationWindow a = MakeAgent("dilate", small, "")->Imagine(s.Input());
  const ImaginationWindow b = MakeAgent("dilate", large, "")->Imagine(s.Input());
  for (size_t i = 0; i < hits.size(); ++i)
    if (hits.data()[i]) {
      EXPECT_EQ(a.occupied.data()[i], 1);
      EXPECT_GT(a.mask.data()[i], 0.2);  // the Gaussian hit mask is centred on the hits
    }
  EXPECT_FLOAT_EQ(*std::max_element(a.mask.data().begin(), a.mask.data().end()), 1.f);
  const auto count = [](const Grid8& g) { return std::count(g.data().begin(), g.data().end(), 1); };
  EXPECT_GT(count(b.occupied), count(a.occupied));
}

TEST(Agent, AnyModelFileIsAnAgent) {
  testing::TempDir tmp;
  // A user's model: the shipped unet60 copied under another name.
  fs::copy_file(testing::SourcePath("models/unet60.pt"), tmp.File("mine.pt"));
  fs::copy_file(testing::SourcePath("models/unet60.yaml"), tmp.File("mine.yaml"));
  EXPECT_EQ(ModelAgents(tmp.path()), std::vector<std::string>{"mine"});
  const auto a = MakeAgent("mine", {}, tmp.path());
  EXPECT_EQ(a->name(), "mine");
  ASSERT_NE(a->model(), nullptr);
  const Seen s;
  const ImaginationWindow w = a->Imagine(s.Input());
  EXPECT_EQ(w.occupied.width(), 60);
  const auto shipped = MakeAgent("unet60", {}, testing::SourcePath("models"));
  EXPECT_EQ(shipped->Imagine(s.Input()).occupied.data(), w.occupied.data());
}

TEST(Agent, UnknownNamesListWhatIsThere) {
  const std::string models = testing::SourcePath("models");
  const std::vector<std::string> found = ModelAgents(models);
  for (const char* m : {"unet60", "unet60ext", "unet100", "unet100ext"})
    EXPECT_NE(std::find(found.begin(), found.end(), m), found.end()) << m;
  try {
    MakeAgent("unet61", {}, models, "exp.yaml", "agents");
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), "exp.yaml");
    EXPECT_EQ(e.field(), "agents");
    EXPECT_NE(msg.find("unknown agent"), std::string::npos) << msg;
    EXPECT_NE(msg.find("none, dilate, oracle"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unet100ext"), std::string::npos) << msg;
  }
  // Names are file stems: nothing outside the models folder.
  EXPECT_THROW(MakeAgent("../models/unet60", {}, models), ValidationError);
  EXPECT_THROW(MakeAgent("", {}, models), ValidationError);
  // A model without its metadata is named as such.
  testing::TempDir tmp;
  fs::copy_file(testing::SourcePath("models/unet60.pt"), tmp.File("lonely.pt"));
  try {
    MakeAgent("lonely", {}, tmp.path());
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("metadata"), std::string::npos) << e.what();
  }
  AgentOptions bad;
  bad.dilate_radius = -1;
  EXPECT_THROW(MakeAgent("dilate", bad, models), ValidationError);
}

}  // namespace
}  // namespace imaginav::imagination

namespace imaginav::imagination {
namespace {

// A model file with 100 corrupted bytes inside its weights is refused when it is read, naming
// the file and the archive entry (before, it loaded and imagined something else); the intact
// file still reads.
TEST(Agent, ACorruptedModelArchiveIsRefused) {
  testing::TempDir tmp;
  namespace fs = std::filesystem;
  fs::copy_file(testing::SourcePath("models/unet60.pt"), tmp.File("m.pt"));
  fs::copy_file(testing::SourcePath("models/unet60.yaml"), tmp.File("m.yaml"));
  EXPECT_NO_THROW(ModelFiles::Read(tmp.File("m.pt")));
  std::string bytes = ReadFile(tmp.File("m.pt"));
  ASSERT_GT(bytes.size(), 100000u);
  for (size_t i = 0; i < 100; ++i) bytes[bytes.size() / 2 + i] ^= 0x5a;  // inside the weights
  WriteFileAtomic(tmp.File("m.pt"), bytes);
  try {
    ModelFiles::Read(tmp.File("m.pt"));
    FAIL() << "a corrupted archive was read";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(tmp.File("m.pt")), std::string::npos) << what;
    EXPECT_NE(what.find("checksum"), std::string::npos) << what;
    EXPECT_NE(what.find("data/"), std::string::npos) << what;  // the entry of the weights
  }
  EXPECT_THROW(MakeAgent(tmp.File("m.pt"), {}, ""), ParseError);
}

// The built-in agents' registry: each entry builds under its own name, which is reserved.
TEST(Agent, EveryBuiltInOfTheRegistryBuildsUnderItsName) {
  ASSERT_EQ(BuiltinAgents(), (std::vector<std::string>{"none", "dilate", "oracle"}));
  for (const auto& e : BuiltinAgentRegistry()) {
    const auto agent = MakeAgent(e.name, AgentOptions{}, "/nonexistent");
    EXPECT_EQ(agent->name(), e.name);
    EXPECT_EQ(agent->runs(), e.name);
    EXPECT_TRUE(IsBuiltinAgent(e.name));
    EXPECT_EQ(agent->imagines(), std::string(e.name) != "none");
  }
}

}  // namespace
}  // namespace imaginav::imagination
