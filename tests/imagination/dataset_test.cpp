#include "imagination/dataset.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/io.h"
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
