#include "imagination/dataset.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/io.h"
#include "sensing/egocentric.h"
#include "test_util.h"

namespace imaginav::imagination {
namespace {

using testing::TempDir;

std::vector<DatasetSample> Generate(int samples, int jobs, unsigned long long seed = 5) {
  static const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario1.yaml"));
  DatasetOptions o;
  o.samples = samples;
  o.jobs = jobs;
  o.seed = seed;
  return GenerateDataset({&m}, o);
}

bool Same(const DatasetSample& a, const DatasetSample& b) {
  return a.map == b.map && a.x == b.x && a.y == b.y && a.theta == b.theta && a.labels == b.labels &&
         a.gt60 == b.gt60 && a.gt60ext == b.gt60ext && a.gt100 == b.gt100 &&
         a.gt100ext == b.gt100ext;
}

TEST(Dataset, DeterministicWhateverTheJobs) {
  const auto a = Generate(60, 1), b = Generate(60, 2), c = Generate(60, 1, 6);
  ASSERT_EQ(a.size(), 60u);
  for (size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(Same(a[i], b[i])) << i;
  EXPECT_FALSE(Same(a[0], c[0]));
}

TEST(Dataset, PosesAreNearObjectsAndClear) {
  const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario1.yaml"));
  int with_hits = 0;
  for (const auto& s : Generate(100, 2)) {
    const Point2 p(s.x, s.y);
    EXPECT_GT(m.ObstacleDistance(p), 0.105);
    EXPECT_GT(m.TopDistance(p), 0.105);
    double nearest = HUGE_VAL;
    for (const auto& o : m.objects())
      nearest = std::min({nearest, o.LegDistance(p), o.TopDistance(p)});
    EXPECT_LE(nearest, 2.0);
    int hits = 0, gt = 0;
    for (auto l : s.labels) hits += l >= 3;
    for (auto g : s.gt100) gt += g;
    with_hits += hits > 0;
    EXPECT_GT(gt, 0);
  }
  EXPECT_GT(with_hits, 80);
}

TEST(Dataset, WriteReadRoundTrip) {
  TempDir tmp;
  const auto samples = Generate(20, 1);
  DatasetHeader h;
  h.seed = 5;
  h.maps = {"scenario1"};
  WriteDataset(tmp.File("d.bin"), h, samples);
  const DatasetReader r(tmp.File("d.bin"));
  ASSERT_EQ(r.size(), 20u);
  EXPECT_EQ(r.header().maps, h.maps);
  EXPECT_EQ(r.header().seed, 5u);
  for (size_t i = 0; i < samples.size(); ++i) ASSERT_TRUE(Same(r.Get(i), samples[i])) << i;
  // The 100 input embeds the 60 observation in unknown cells.
  const auto in100 = samples[0].Input100();
  EXPECT_EQ(in100[0], 0);
  EXPECT_EQ(in100[20 * 100 + 20], samples[0].labels[0]);
  EXPECT_EQ(in100[79 * 100 + 79], samples[0].labels[59 * 60 + 59]);
}

// A history: every pose of the approach is collision-free, consecutive poses are one scan
// period apart at the approach speed, and the last is the sample's pose.
TEST(DatasetHistory, ApproachesAreCollisionFreeAndEndAtTheSamplePose) {
  const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario1.yaml"));
  DatasetOptions o;
  o.memory_s = 2.0;
  const Grid8 free = ApproachFreeCells(m, o.robot_radius);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(m.bounds().min.x(), m.bounds().max.x());
  std::uniform_real_distribution<double> uy(m.bounds().min.y(), m.bounds().max.y());
  int found = 0;
  const double step = o.approach_speed / o.scan_rate;
  for (int trial = 0; trial < 200 && found < 25; ++trial) {
    const Pose2 goal{ux(rng), uy(rng), 0.3};
    const auto poses = ApproachPoses(free, goal, o, rng);
    if (poses.empty()) continue;
    ++found;
    ASSERT_EQ(poses.size(), 11u);  // 2 s x 5 Hz + the current scan
    EXPECT_EQ(poses.back().x, goal.x);
    EXPECT_EQ(poses.back().y, goal.y);
    for (size_t k = 0; k < poses.size(); ++k) {
      const Point2 p = poses[k].position();
      EXPECT_GT(m.ObstacleDistance(p), o.robot_radius) << trial << " " << k;
      EXPECT_GT(m.TopDistance(p), o.robot_radius) << trial << " " << k;
      if (k > 0) {
        EXPECT_LE((p - poses[k - 1].position()).norm(), step + 1e-9);
      }
    }
    // The approach is driven: the pose 2 s earlier is at least half the way away.
    EXPECT_GT((poses.front().position() - goal.position()).norm(), 0.5 * 10 * step * 0.7);
  }
  EXPECT_GE(found, 20);
}

TEST(DatasetHistory, VersionTwoKeepsScanAndMemoryAndTheMemorySeesAtLeastTheScan) {
  static const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario1.yaml"));
  DatasetOptions o;
  o.samples = 12;
  o.jobs = 2;
  o.memory_s = 4.0;
  const auto samples = GenerateDataset({&m}, o);
  TempDir tmp;
  DatasetHeader h;
  h.version = kDatasetVersionHistory;
  h.memory_s = 4.0;
  h.maps = {"scenario1"};
  WriteDataset(tmp.File("d.bin"), h, samples);
  const DatasetReader r(tmp.File("d.bin"));
  EXPECT_EQ(r.header().version, kDatasetVersionHistory);
  EXPECT_EQ(r.header().memory_s, 4.0);
  size_t more = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const DatasetSample s = r.Get(i);
    ASSERT_TRUE(Same(s, samples[i])) << i;
    EXPECT_EQ(s.scan100, samples[i].scan100);
    EXPECT_EQ(s.memory100, samples[i].memory100);
    size_t scan_known = 0, memory_known = 0;
    for (size_t c = 0; c < s.scan100.size(); ++c) {
      scan_known += s.scan100[c] != sensing::kUnknown;
      memory_known += s.memory100[c] != sensing::kUnknown;
    }
    EXPECT_GE(memory_known, scan_known) << i;
    more += memory_known > scan_known;
    // The 60 x 60 scan is the centre of the 100 x 100 one.
    const auto c60 = s.Observation({sensing::ObservationKind::kScan, 100, 0}, 100, 4.0, "t");
    EXPECT_EQ(c60[20 * 100 + 20], s.labels[0]);
    // A memory of another length is refused naming the field.
    try {
      s.Observation({sensing::ObservationKind::kMemory, 60, 2.0}, 60, 4.0, "m.yaml");
      ADD_FAILURE();
    } catch (const ValidationError& e) {
      EXPECT_NE(std::string(e.what()).find("observation.memory_s"), std::string::npos);
    }
  }
  EXPECT_GT(more, samples.size() / 2);  // the memory has seen what the scan has not
  // A dataset without history cannot feed a memory model.
  try {
    Generate(1, 1)[0].Observation({sensing::ObservationKind::kMemory, 60, 4.0}, 60, 0.0, "m.yaml");
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("history"), std::string::npos) << e.what();
  }
}

class DatasetErrors : public ::testing::Test {
 protected:
  TempDir tmp_;
  std::string good_;
  void SetUp() override {
    DatasetHeader h;
    h.maps = {"scenario1"};
    WriteDataset(tmp_.File("d.bin"), h, Generate(3, 1));
    good_ = ReadFile(tmp_.File("d.bin"));
  }
  void Expect(const std::string& bytes, const std::string& fragment) {
    const std::string p = tmp_.File("bad.bin");
    std::ofstream(p, std::ios::binary) << bytes;
    try {
      DatasetReader r(p);
      FAIL() << "no error for " << fragment;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), p);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
};

TEST_F(DatasetErrors, WrongMagic) {
  std::string b = good_;
  b[0] = 'X';
  Expect(b, "wrong magic");
}
TEST_F(DatasetErrors, WrongVersion) {
  std::string b = good_;
  b[8] = 9;
  Expect(b, "unsupported dataset version");
}
TEST_F(DatasetErrors, Truncated) {
  Expect(good_.substr(0, good_.size() - 100), "truncated");
  Expect(good_.substr(0, 20), "truncated");
}
TEST_F(DatasetErrors, Corrupted) {
  std::string b = good_;
  b[b.size() - 7] ^= 0x5a;
  Expect(b, "checksum");
}
TEST_F(DatasetErrors, Empty) {
  TempDir t;
  DatasetHeader h;
  WriteDataset(t.File("e.bin"), h, {});
  Expect(ReadFile(t.File("e.bin")), "empty dataset");
}
TEST_F(DatasetErrors, MissingFile) {
  EXPECT_THROW(DatasetReader r(tmp_.File("nope.bin")), IoError);
}

}  // namespace
}  // namespace imaginav::imagination
