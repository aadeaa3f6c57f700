#include "sim/record.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/apng.h"
#include "core/error.h"
#include "sim/bag_recorder.h"
#include "sim/replay.h"
#include "sim/table_room.h"
#include "test_util.h"

namespace imaginav::sim {
namespace {

using testing_rooms::TableRoom;

struct Recorded {
  EpisodeResult plain, recorded;
  EpisodeRecord record;
};

Recorded RecordEpisode(const world::Map& m, const std::string& dir) {
  EpisodeOptions o;
  o.timeout = 60.0;
  const auto agent = imagination::MakeAgent("dilate", {}, "");
  Recorded out;
  out.plain = RunEpisode(m, m.paths()[0], *agent, o);
  Episode episode(m, m.paths()[0], *agent, o);
  EpisodeRecorder recorder({"", "p1", "dilate", o.seed, o.control_rate, o.robot.radius});
  episode.AddObserver(&recorder);
  while (episode.Step()) {
  }
  out.recorded = episode.Finish();
  recorder.WriteFolder(dir);
  out.record = EpisodeRecord::Load(dir);
  return out;
}

// The record holds every cycle, scan, imagination step and plan, its events end with the goal,
// and recording changes nothing of the episode.
TEST(Record, HoldsEveryStepAndChangesNothing) {
  const testing::TempDir tmp;
  const world::Map m = TableRoom();
  const Recorded r = RecordEpisode(m, tmp.File("rec"));
  EXPECT_EQ(r.recorded.path_length, r.plain.path_length);
  EXPECT_EQ(r.recorded.duration, r.plain.duration);
  ASSERT_TRUE(r.recorded.success);
  const EpisodeRecord& rec = r.record;
  const size_t cycles = r.recorded.trajectory.size() - 1;  // the goal adds a last sample
  EXPECT_EQ(rec.cycles.size(), cycles);
  EXPECT_EQ(rec.scans.size(), (cycles + 1) / 2);  // 5 Hz scans at 10 Hz control
  EXPECT_EQ(rec.windows.size(), static_cast<size_t>(r.recorded.imaginations));
  EXPECT_GE(rec.plans.size(), 1u);
  EXPECT_EQ(rec.end_reason, "goal_reached");
  EXPECT_DOUBLE_EQ(rec.end_t, r.recorded.duration);
  ASSERT_FALSE(rec.events.empty());
  EXPECT_EQ(rec.events.back().kind, "goal");
  EXPECT_NEAR(rec.events.back().t, rec.end_t, 1e-9);
  for (size_t i = 0; i < cycles; ++i)
    EXPECT_NEAR(rec.cycles[i].pose.x, r.recorded.trajectory[i].pose.x, 1e-4);
  size_t with_band = 0;
  for (const auto& c : rec.cycles) with_band += c.local_plan.empty() ? 0 : 1;
  EXPECT_GT(with_band, cycles / 2);
  // dilate imagines around the legs it sees: some window cells are occupied.
  size_t imagined = 0;
  for (const auto& w : rec.windows)
    for (unsigned char c : w.cells.data()) imagined += c == 1;
  EXPECT_GT(imagined, 0u);
  // A fused image every 0.5 s of scans (the first at t = 0).
  EXPECT_EQ(rec.fused.size(), static_cast<size_t>(std::floor(rec.scans.back().t / 0.5)) + 1);
  EXPECT_FALSE(rec.FusedAt(1.0).empty());
  EXPECT_TRUE(rec.FusedAt(-1.0).empty());
}

// The replay draws frames of one size over the whole episode; they make a valid animation.
TEST(Record, ReplaysAsFramesOfOneSize) {
  const testing::TempDir tmp;
  const world::Map m = TableRoom();
  const Recorded r = RecordEpisode(m, tmp.File("rec"));
  ReplayOptions o;
  o.frame_period = 2.0;
  o.width = 400;
  CheckRecordMap(r.record, m, "table_room");
  const Replayer replayer(m, r.record, o);
  const std::vector<double> times = FrameTimes(r.record, o);
  ASSERT_GE(times.size(), 2u);
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_DOUBLE_EQ(times.back(), r.record.end_t);
  std::vector<cv::Mat> frames;
  for (double t : times) frames.push_back(replayer.Frame(t));
  for (const auto& f : frames) {
    EXPECT_EQ(f.cols, 400);
    EXPECT_EQ(f.size(), frames[0].size());
  }
  EXPECT_GT(cv::norm(frames.front(), frames.back(), cv::NORM_L1), 0.0);  // the robot moved
  const ApngInfo info = InspectApng(EncodeApng(frames, 100), "replay");
  EXPECT_EQ(info.frames, static_cast<int>(frames.size()));
  EXPECT_EQ(info.delay_ms, 100);
  const cv::Mat sheet = ContactSheet(frames, times, o);
  EXPECT_GT(sheet.cols, frames[0].cols);
  o.fps = 0;
  EXPECT_THROW(o.Validate(), ValidationError);
}

// A broken record is refused naming the file and the field.
TEST(Record, RefusesABrokenRecord) {
  const testing::TempDir tmp;
  const world::Map m = TableRoom();
  const std::string dir = tmp.File("rec");
  RecordEpisode(m, dir);
  const std::string steps = dir + "/imagination.csv";
  const std::string good = ReadFile(steps);
  std::string bad = good;
  bad.insert(bad.find('\n', bad.find('\n') + 1), "1");  // one cell too many in the first step
  WriteFileAtomic(steps, bad);
  // The table is not the one record.yaml hashed.
  try {
    EpisodeRecord::Load(dir);
    FAIL() << "a changed table loaded";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("imagination.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hash"), std::string::npos) << e.what();
  }
  // Without the hashes (a record of an earlier version), the table is read and checked itself.
  const std::string meta = ReadFile(dir + "/record.yaml");
  std::string unhashed = meta;
  unhashed.erase(unhashed.find("hashes:"),
                 unhashed.find('\n', unhashed.find("hashes:")) + 1 - unhashed.find("hashes:"));
  WriteFileAtomic(dir + "/record.yaml", unhashed);
  try {
    EpisodeRecord::Load(dir);
    FAIL() << "a window of the wrong size loaded";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("imagination.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cells (line 2)"), std::string::npos) << e.what();
  }
  WriteFileAtomic(steps, good);
  WriteFileAtomic(dir + "/record.yaml", meta);
  // A table cut in half, cycles out of time order, an end outside the cycles, a wrong count.
  const std::string cycles = ReadFile(dir + "/cycles.csv");
  const auto expect_refused = [&](const std::string& file, const std::string& text,
                                  const std::string& words) {
    const std::string before = ReadFile(dir + "/" + file);
    WriteFileAtomic(dir + "/" + file, text);
    try {
      EpisodeRecord::Load(dir);
      ADD_FAILURE() << file << " loaded: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
    WriteFileAtomic(dir + "/" + file, before);
  };
  expect_refused("cycles.csv", cycles.substr(0, cycles.size() / 2), "hash");
  std::string swapped = cycles;  // the first two cycles' lines exchanged
  const size_t l1 = swapped.find('\n') + 1, l2 = swapped.find('\n', l1) + 1,
               l3 = swapped.find('\n', l2) + 1;
  swapped = swapped.substr(0, l1) + swapped.substr(l2, l3 - l2) + swapped.substr(l1, l2 - l1) +
            swapped.substr(l3);
  WriteFileAtomic(dir + "/record.yaml", unhashed);
  expect_refused("cycles.csv", swapped, "time order");
  const size_t end_t = unhashed.find("t: ", unhashed.find("end:"));
  std::string early = unhashed;
  early.replace(end_t, early.find(',', end_t) - end_t, "t: -5");
  expect_refused("record.yaml", early, "outside its cycles");
  const size_t at = unhashed.find("events: ", unhashed.find("counts:"));
  std::string counted = unhashed;
  counted.replace(at, counted.find('}', at) - at, "events: 999");
  expect_refused("record.yaml", counted, "counts.events");
  WriteFileAtomic(dir + "/record.yaml", meta);
  EXPECT_NO_THROW(EpisodeRecord::Load(dir));
  const std::string band = ReadFile(dir + "/band.csv");
  std::filesystem::remove(dir + "/band.csv");
  EXPECT_THROW(EpisodeRecord::Load(dir), IoError);
  WriteFileAtomic(dir + "/band.csv", band);
  EXPECT_THROW(EpisodeRecord::Load(tmp.File("none")), IoError);
  // Another map than the recorded one.
  const EpisodeRecord rec = EpisodeRecord::Load(dir);
  const world::Map other =
      world::Map::FromParts("other_room", m.extent(), {}, m.catalog(), {}, m.paths());
  EXPECT_THROW(CheckRecordMap(rec, other, "other.yaml"), ValidationError);
  EXPECT_NO_THROW(CheckRecordMap(rec, m, "table_room"));
}

// The bag writer's Python package is found at run time: $IMAGINAV_PYTHON_DIR first when it holds
// the package, else the tree beside the program or the one it was built from.
TEST(BagRecorder, FindsItsPythonPackageAtRunTime) {
  testing::TempDir tmp;
  tmp.Write("py/imaginav/rosbag_writer.py", "");
  const char* before = std::getenv("IMAGINAV_PYTHON_DIR");
  const std::string saved = before ? before : "";
  ::setenv("IMAGINAV_PYTHON_DIR", tmp.File("py").c_str(), 1);
  EXPECT_EQ(BagRecorder::PythonDir(), tmp.File("py"));
  // A folder without the package is passed over: the tree's python/ is next.
  ::setenv("IMAGINAV_PYTHON_DIR", tmp.File("empty").c_str(), 1);
  const std::string found = BagRecorder::PythonDir();
  EXPECT_TRUE(std::filesystem::is_regular_file(found + "/imaginav/rosbag_writer.py")) << found;
  EXPECT_NE(found, tmp.File("empty"));
  if (before)
    ::setenv("IMAGINAV_PYTHON_DIR", saved.c_str(), 1);
  else
    ::unsetenv("IMAGINAV_PYTHON_DIR");
}

}  // namespace
}  // namespace imaginav::sim
