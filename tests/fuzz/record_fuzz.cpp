// Fuzzes imaginav-replay's reader: an episode record (record.yaml and its tables). A short
// episode of the shipped scenario8 is recorded once; then the first byte of each input picks
// which of the record's files the rest replaces, and the record is loaded, checked against its
// map, and its frame times are made, as the replay does before it draws.
#include <filesystem>

#include "core/io.h"
#include "fuzz_util.h"
#include "imagination/agent.h"
#include "sim/episode.h"
#include "sim/record.h"
#include "sim/replay.h"
#include "world/map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  namespace fs = std::filesystem;
  static const char* const kFiles[] = {"record.yaml", "cycles.csv",      "band.csv",   "plans.csv",
                                       "scans.csv",   "imagination.csv", "events.csv", "fused.csv"};
  constexpr int kCount = sizeof kFiles / sizeof kFiles[0];
  static const std::string map_file = IMAGINAV_SOURCE_DIR "/maps/test/scenario8.yaml";
  static const world::Map map = world::Map::Load(map_file);
  static const std::string dir = fuzz::Root() + "/record";
  static const std::vector<std::string> originals = [] {
    sim::EpisodeOptions o;
    o.timeout = 3.0;
    const world::MapPath& path = *map.FindPath("p1");
    const auto agent = imagination::MakeAgent("none", {}, "");
    sim::Episode episode(map, path, *agent, o);
    sim::EpisodeRecorder recorder({map_file, "p1", "none", o.seed, o.control_rate, o.robot.radius});
    episode.AddObserver(&recorder);
    while (episode.Step()) {
    }
    episode.Finish();
    fs::remove_all(dir);
    recorder.WriteFolder(dir);
    std::vector<std::string> v;
    for (const char* f : kFiles) v.push_back(ReadFile(dir + "/" + f));
    return v;
  }();
  if (size == 0) return 0;
  for (int i = 0; i < kCount; ++i) WriteFileAtomic(dir + "/" + kFiles[i], originals[i]);
  fuzz::WriteInput("record/" + std::string(kFiles[data[0] % kCount]), data + 1, size - 1);
  fuzz::Expect([&] {
    const sim::EpisodeRecord record = sim::EpisodeRecord::Load(dir);
    sim::CheckRecordMap(record, map, map_file);
    sim::ReplayOptions o;
    o.frame_period = 0.5;
    const std::vector<double> times = sim::FrameTimes(record, o);
    if (times.empty() || times.size() > static_cast<size_t>(sim::kMaxReplayFrames))
      __builtin_trap();  // FrameTimes promises a bounded, non-empty list
  });
  return 0;
}
