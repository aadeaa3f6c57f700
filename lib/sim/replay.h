// An episode record (sim/record.h) as pictures over time: frames of the map with the fused and
// imagined cells, the latest scan's returns, the global plan, the local planner's motion, the
// trajectory so far and the robot, above a timeline of the episode's events with a cursor at the
// frame's time. imaginav-replay writes them as an animated PNG and a contact sheet.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/record.h"
#include "world/map.h"
#include "world/render.h"

namespace imaginav::sim {

struct ReplayOptions {
  double frame_period = 0.5;  // simulated seconds between two frames, > 0
  int fps = 10;               // frames shown per second of the animation, 1 .. 50
  int width = 720;            // of a frame [px], 240 .. 2400
  int sheet_frames = 12;      // frames on the contact sheet, 1 .. 64, spread over the episode
  int sheet_columns = 4;      // 1 .. 16
  void Validate() const;      // throws ValidationError naming the field (as its flag)
};

// Throws ValidationError naming the record and the map when the map is not the one recorded
// (name or content hash).
void CheckRecordMap(const EpisodeRecord& record, const world::Map& map,
                    const std::string& map_file);

// The most frames of one animation (at 10 fps, close to three hours).
constexpr long kMaxReplayFrames = 100000;

// The times of the frames: 0, frame_period, ... up to the end, and the end itself.
std::vector<double> FrameTimes(const EpisodeRecord& record, const ReplayOptions& options);

// Draws the frames of one record; the map's picture is drawn once.
class Replayer {
 public:
  // `map` and `record` must outlive the replayer. Throws ValidationError for bad options.
  Replayer(const world::Map& map, const EpisodeRecord& record, ReplayOptions options);
  // The frame at simulated time `t` (8-bit BGR, options.width wide; every frame of one size).
  cv::Mat Frame(double t) const;

 private:
  const world::Map& map_;
  const EpisodeRecord& record_;
  ReplayOptions o_;
  world::View view_;
  cv::Mat background_;
  int panel_x_ = 0;
};

// The contact sheet: options.sheet_frames frames evenly spread over the episode, reduced, in a
// grid of options.sheet_columns, each labelled with its time.
cv::Mat ContactSheet(const std::vector<cv::Mat>& frames, const std::vector<double>& times,
                     const ReplayOptions& options);
// Which of `count` frames the contact sheet shows, in order: a caller that streams the frames
// keeps only these, and ContactSheet of just these gives the same sheet.
std::vector<size_t> ContactSheetFrames(size_t count, const ReplayOptions& options);

}  // namespace imaginav::sim
