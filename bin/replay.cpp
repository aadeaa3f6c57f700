// imaginav-replay: an episode record (imaginav-navigate --record, `episode: {record: true}`) as
// an animated PNG and a contact sheet.
#include "sim/replay.h"

#include <algorithm>
#include <filesystem>

#include "bin/common.h"
#include "core/apng.h"
#include "core/io.h"

using namespace imaginav;

namespace {

// The record folder EPISODE_DIR names: its record/, or the folder itself.
std::string RecordDir(const std::string& episode_dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(episode_dir))
    throw IoError(episode_dir, "", "", "not a folder (EPISODE_DIR is an episode's folder)");
  return fs::is_regular_file(fs::path(episode_dir) / "record" / "record.yaml")
             ? (fs::path(episode_dir) / "record").string()
             : episode_dir;
}

// Streamed: each frame goes into the animation's file `apng` as it is drawn, and only the
// contact sheet's frames stay in memory.
void WriteAnimation(const sim::Replayer& replayer, const std::vector<double>& times,
                    const sim::ReplayOptions& o, const std::string& apng,
                    std::vector<cv::Mat>& sheet_frames, std::vector<double>& sheet_times) {
  const std::vector<size_t> sheet = sim::ContactSheetFrames(times.size(), o);
  ApngFileWriter writer(apng, static_cast<int>(times.size()), 1000 / o.fps);
  Progress progress("imaginav-replay", static_cast<long long>(times.size()));
  for (size_t i = 0; i < times.size(); ++i) {
    const cv::Mat frame = replayer.Frame(times[i]);
    writer.Add(frame);
    if (std::find(sheet.begin(), sheet.end(), i) != sheet.end()) {
      sheet_frames.push_back(frame);
      sheet_times.push_back(times[i]);
    }
    progress.Update(static_cast<long long>(i) + 1);
  }
  progress.Finish();
  writer.Finish();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Turns an episode record into replay.png (an animated PNG: the map with the fused and\n"
      "imagined cells, the latest scan's returns, the global plan, the local motion, the\n"
      "trajectory and the robot, above a timeline of goals, fallback plans, keep-out zones,\n"
      "recoveries and safety stops) and contact_sheet.png (frames spread over the episode).",
      "imaginav-replay");
  app.footer(
      "Example: imaginav-navigate --map maps/test/scenario8.yaml --path p4 --agent unet60ext "
      "--record --out /tmp/episode\n         imaginav-replay /tmp/episode   (writes "
      "/tmp/episode/replay/)");
  std::string episode_dir, map_path, out_dir;
  sim::ReplayOptions o;
  app.add_option("EPISODE_DIR", episode_dir,
                 "the record: imaginav-navigate's --out folder (its record/), the record folder "
                 "itself, or an experiment's episodes/KEY.record")
      ->required();
  app.add_option("--map", map_path, "the map file")->default_str("the map file the record names");
  app.add_option("--out", out_dir, "output folder")->default_str("EPISODE_DIR/replay");
  app.add_option("--frame-period", o.frame_period, "simulated seconds between two frames");
  app.add_option("--fps", o.fps, "frames shown per second of the animation (1 .. 50)");
  app.add_option("--width", o.width, "width of a frame [px] (240 .. 2400)");
  app.add_option("--sheet-frames", o.sheet_frames, "frames on the contact sheet (1 .. 64)");
  app.add_option("--sheet-columns", o.sheet_columns, "columns of the contact sheet (1 .. 16)");

  return RunTool(app, argc, argv, [&] {
    o.Validate();
    const std::string record_dir = RecordDir(episode_dir);
    const sim::EpisodeRecord record = sim::EpisodeRecord::Load(record_dir);
    if (map_path.empty()) map_path = record.map_file;
    if (map_path.empty())
      throw ValidationError(record_dir + "/record.yaml", "map_file", "",
                            "the record names no map file: give --map");
    const world::Map map = tools::LoadMap(map_path);
    sim::CheckRecordMap(record, map, map_path);
    if (out_dir.empty()) out_dir = (std::filesystem::path(episode_dir) / "replay").string();
    CheckOutputDir(out_dir);
    CheckFolderOwner(out_dir, app.get_name());
    RemoveStaleTemporaries(out_dir);  // a killed run's partial animation
    const sim::Replayer replayer(map, record, o);
    const std::vector<double> times = sim::FrameTimes(record, o);
    OutputSet out(out_dir);
    std::vector<cv::Mat> sheet_frames;
    std::vector<double> sheet_times;
    const std::string apng = out.TempFor("replay.png");
    WriteAnimation(replayer, times, o, apng, sheet_frames, sheet_times);
    out.AddWritten("replay.png", apng);
    out.Add("contact_sheet.png", EncodePng(sim::ContactSheet(sheet_frames, sheet_times, o)));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.RefuseOverwriting({map_path, record_dir + "/record.yaml"}, "--out");
    out.Commit();
    std::fprintf(stderr, "imaginav-replay: %zu frames (%.1f s simulated) in %s\n", times.size(),
                 record.end_t, out_dir.c_str());
  });
}
