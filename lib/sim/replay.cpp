#include "sim/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "sim/figure.h"

namespace imaginav::sim {

namespace {

constexpr int kTitleHeight = 30, kTimelineRow = 14, kTimelineLabel = 80;

const cv::Scalar kText(20, 20, 20), kLaserCells(70, 70, 70), kImaginedCells(200, 120, 255),
    kFallbackPlan(0, 140, 255), kBand(180, 0, 180), kTrajectory(200, 60, 0), kUnder(0, 0, 230),
    kCursor(0, 0, 0);

// The event kinds in the order of the timeline's rows, with their colours.
struct EventRow {
  const char* kind;
  cv::Scalar color;
};
const std::vector<EventRow>& EventRows() {
  static const std::vector<EventRow> rows = {
      {"goal", {0, 150, 0}},       {"fallback", kFallbackPlan}, {"keep_out", {120, 60, 0}},
      {"recovery", {160, 0, 160}}, {"safety", {0, 0, 200}},     {"no_path", {90, 90, 90}},
      {"stuck", {0, 0, 120}}};
  return rows;
}

std::string Fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45,
          const cv::Scalar& color = kText) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

// The last element whose time is at or before t, or nullptr.
template <typename T>
const T* AtOrBefore(const std::vector<T>& items, double t) {
  const T* at = nullptr;
  for (const auto& i : items) {
    if (i.t > t + 1e-9) break;
    at = &i;
  }
  return at;
}

std::vector<const EventRow*> RowsUsed(const EpisodeRecord& r) {
  std::vector<const EventRow*> used;
  for (const auto& row : EventRows())
    if (std::any_of(r.events.begin(), r.events.end(),
                    [&](const EpisodeRecord::Event& e) { return e.kind == row.kind; }))
      used.push_back(&row);
  return used;
}

struct LegendEntry {
  const char* label;
  cv::Scalar color;
  bool line;
};
const std::vector<LegendEntry>& Legend() {
  static const std::vector<LegendEntry> entries = {{"laser", kLaserCells, false},
                                                   {"imagined", kImaginedCells, false},
                                                   {"returns", world::kTableHitColor, false},
                                                   {"global plan", world::kPathColor, true},
                                                   {"fallback plan", kFallbackPlan, true},
                                                   {"local motion", kBand, true},
                                                   {"trajectory", kTrajectory, true},
                                                   {"under an object", kUnder, true}};
  return entries;
}

// The height of the legend's lines at a frame width, as Frame wraps them.
int LegendHeight(int width) {
  int x = 8, lines = 1;
  for (const auto& e : Legend()) {
    int base = 0;
    const int text = cv::getTextSize(e.label, cv::FONT_HERSHEY_SIMPLEX, 0.38, 1, &base).width;
    if (x + 18 + text > width - 4) {
      x = 8;
      ++lines;
    }
    x += (e.line ? 18 : 14) + text + 12;
  }
  return 24 + 16 * (lines - 1);
}

int TimelineHeight(const EpisodeRecord& r) {
  // The under-object row, one row per event kind present, and the time axis.
  return 8 + kTimelineRow * (1 + static_cast<int>(RowsUsed(r).size())) + 26;
}

}  // namespace

void ReplayOptions::Validate() const {
  if (!(frame_period > 0.0) || !std::isfinite(frame_period))
    throw ValidationError("", "--frame-period", FormatDouble(frame_period),
                          "must be a positive number of simulated seconds");
  if (fps < 1 || fps > 50)
    throw ValidationError("", "--fps", std::to_string(fps), "must be 1 .. 50");
  if (width < 240 || width > 2400)
    throw ValidationError("", "--width", std::to_string(width), "must be 240 .. 2400 px");
  if (sheet_frames < 1 || sheet_frames > 64)
    throw ValidationError("", "--sheet-frames", std::to_string(sheet_frames), "must be 1 .. 64");
  if (sheet_columns < 1 || sheet_columns > 16)
    throw ValidationError("", "--sheet-columns", std::to_string(sheet_columns), "must be 1 .. 16");
}

void CheckRecordMap(const EpisodeRecord& record, const world::Map& map,
                    const std::string& map_file) {
  if (map.name() != record.map_name)
    throw ValidationError(
        record.dir + "/record.yaml", "map", record.map_name,
        "the record is of another map than " + map_file + " (" + map.name() + ")");
  if (!record.map_hash.empty() && MapFileHash(map_file) != record.map_hash)
    throw ValidationError(
        record.dir + "/record.yaml", "map_hash", record.map_hash,
        "the map file " + map_file + " has changed since the episode was recorded");
  if (!map.FindPath(record.path))
    throw ValidationError(record.dir + "/record.yaml", "path", record.path,
                          "no such path in " + map_file);
}

std::vector<double> FrameTimes(const EpisodeRecord& record, const ReplayOptions& options) {
  std::vector<double> times;
  const double end = std::max(record.end_t, record.cycles.back().t);
  const double count = std::ceil(end / options.frame_period) + 1;
  if (!(count <= kMaxReplayFrames))
    throw ValidationError("command line", "--frame-period", FormatDouble(options.frame_period),
                          "gives " + FormatDouble(count) + " frames for the episode's " +
                              FormatDouble(end) + " s, above the limit of " +
                              std::to_string(kMaxReplayFrames) + ": raise --frame-period");
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * options.frame_period;
    if (t >= end - 1e-9) break;
    times.push_back(t);
  }
  times.push_back(end);
  return times;
}

Replayer::Replayer(const world::Map& map, const EpisodeRecord& record, ReplayOptions options)
    : map_(map), record_(record), o_(options) {
  o_.Validate();
  // What the episode touches (its poses, plans, the path's goals) and 3 m around, in the map.
  Box2 box{Point2(HUGE_VAL, HUGE_VAL), Point2(-HUGE_VAL, -HUGE_VAL)};
  auto grow = [&](const Point2& p) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  };
  for (const auto& c : record.cycles) grow(c.pose.position());
  for (const auto& p : record.plans)
    for (const auto& q : p.points) grow(q);
  if (const world::MapPath* path = map.FindPath(record.path))
    for (const auto& g : path->goals) grow(g);
  const Box2& extent = map.extent();
  box.min = (box.min - Point2(3, 3)).cwiseMax(extent.min);
  box.max = (box.max + Point2(3, 3)).cwiseMin(extent.max);
  if (!(box.max.x() > box.min.x() && box.max.y() > box.min.y())) box = extent;
  const double w = box.max.x() - box.min.x(), h = box.max.y() - box.min.y();
  // As wide as the frame, but no taller than 0.8 frame widths.
  const double ppm = std::min(o_.width / w, 0.8 * o_.width / h);
  view_ = world::View{box, ppm};
  background_ = world::RenderMap(map, view_, false);
  panel_x_ = (o_.width - background_.cols) / 2;
}

cv::Mat Replayer::Frame(double t) const {
  const EpisodeRecord& r = record_;
  cv::Mat panel = background_.clone();
  // The fused map: laser and imagination slices.
  const cv::Mat fused = r.FusedAt(t);
  if (!fused.empty()) {
    Grid8 laser = r.geometry, imagined = r.geometry;
    laser.Fill(0);
    imagined.Fill(0);
    for (int row = 0; row < fused.rows; ++row)
      for (int ix = 0; ix < fused.cols; ++ix) {
        const int v = fused.at<unsigned char>(row, ix);
        const int iy = fused.rows - 1 - row;
        if (v < 120) laser.at(ix, iy) = 1;
        if (v < 40 || (v >= 120 && v < 200)) imagined.at(ix, iy) = 1;
      }
    DrawCells(panel, view_, imagined, kImaginedCells, 0.55);
    DrawCells(panel, view_, laser, kLaserCells, 0.8);
  }
  // The latest imagination window's outline.
  if (const auto* win = AtOrBefore(r.windows, t)) {
    const Box2 b = win->cells.Extent();
    cv::rectangle(panel, view_.ToPixel(b.min), view_.ToPixel(b.max), kImaginedCells, 1,
                  cv::LINE_AA);
  }
  const world::MapPath* path = map_.FindPath(r.path);
  if (path)
    for (const auto& g : path->goals) world::DrawGoal(panel, view_, g);
  if (const auto* plan = AtOrBefore(r.plans, t))
    for (size_t i = 1; i < plan->points.size(); ++i)
      cv::line(panel, view_.ToPixel(plan->points[i - 1]), view_.ToPixel(plan->points[i]),
               plan->fallback ? kFallbackPlan : world::kPathColor, plan->fallback ? 2 : 1,
               cv::LINE_AA);
  // The trajectory so far, the robot, its local motion and the latest scan's returns.
  std::vector<Cycle> so_far;
  const Cycle* now = nullptr;
  for (const auto& c : r.cycles) {
    if (c.t > t + 1e-9) break;
    so_far.push_back(Cycle::Sample(c.t, c.pose, c.v, c.w, c.under_object, 0.0));
    now = &c;
  }
  if (!r.cycles.empty()) world::DrawStart(panel, view_, r.cycles.front().pose.position());
  DrawTrajectory(panel, view_, so_far, kTrajectory);
  if (const auto* scan = AtOrBefore(r.scans, t))
    for (size_t i = 0; i < scan->points.size(); ++i) {
      const int c = scan->classes[i];
      cv::circle(panel, view_.ToPixel(scan->points[i]), 2,
                 c == sensing::kClassCodeWall    ? world::kWallHitColor
                 : c == sensing::kClassCodeChair ? world::kChairHitColor
                                                 : world::kTableHitColor,
                 cv::FILLED, cv::LINE_AA);
    }
  Pose2 pose = now ? now->pose : r.end_pose;
  if (t >= r.end_t - 1e-9) pose = r.end_pose;
  if (now)
    for (size_t i = 1; i < now->local_plan.size(); ++i)
      cv::line(panel, view_.ToPixel(now->local_plan[i - 1].position()),
               view_.ToPixel(now->local_plan[i].position()), kBand, 2, cv::LINE_AA);
  world::DrawRobot(panel, view_, pose, r.robot_radius);
  world::DrawScaleBar(panel, view_);

  const int timeline = TimelineHeight(r);
  const int legend = LegendHeight(o_.width);
  cv::Mat frame(kTitleHeight + panel.rows + legend + timeline, o_.width, CV_8UC3,
                cv::Scalar(255, 255, 255));
  panel.copyTo(frame(cv::Rect(panel_x_, kTitleHeight, panel.cols, panel.rows)));
  // Title: who, when, how fast, how it ends.
  std::string reason = r.end_reason;
  std::replace(reason.begin(), reason.end(), '_', ' ');
  const std::string title = r.map_name + " " + r.path + ", " + r.agent + " (seed " +
                            std::to_string(r.seed) + "): t " + Fmt("%.1f", t) + " of " +
                            Fmt("%.1f s", r.end_t) + ", v " +
                            Fmt("%.2f m/s", now ? now->robot_v : 0.0) + "; ends: " + reason;
  Text(frame, title, {8, 20}, 0.5);
  // Legend: one line of what the colours mean.
  int x = 8, ly = kTitleHeight + panel.rows + 14;
  auto entry = [&](const std::string& label, const cv::Scalar& color, bool line) {
    int base = 0;
    const int text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.38, 1, &base).width;
    if (x + 18 + text > o_.width - 4) {  // the next line
      x = 8;
      ly += 16;
    }
    if (line)
      cv::line(frame, {x, ly - 4}, {x + 14, ly - 4}, color, 2, cv::LINE_AA);
    else
      cv::rectangle(frame, {x, ly - 9}, {x + 10, ly + 1}, color, cv::FILLED);
    x += line ? 18 : 14;
    Text(frame, label, {x, ly}, 0.38);
    x += text + 12;
  };
  for (const auto& [label, color, line] : Legend()) entry(label, color, line);
  // Timeline: the under-object stretches, one row per kind of event, the time axis, the cursor.
  const int top = kTitleHeight + panel.rows + legend + 4;
  const int x0 = kTimelineLabel, x1 = o_.width - 12;
  const double end = std::max(r.end_t, 1e-6);
  auto tx = [&](double s) {
    return x0 + static_cast<int>(std::lround((x1 - x0) * std::clamp(s / end, 0.0, 1.0)));
  };
  int row_y = top + kTimelineRow / 2;
  Text(frame, "under object", {6, row_y + 4}, 0.35);
  for (size_t i = 1; i < r.cycles.size(); ++i)
    if (r.cycles[i - 1].under_object)
      cv::rectangle(frame, {tx(r.cycles[i - 1].t), row_y - 4}, {tx(r.cycles[i].t), row_y + 4},
                    kUnder, cv::FILLED);
  for (const EventRow* row : RowsUsed(r)) {
    row_y += kTimelineRow;
    std::string label = row->kind;
    std::replace(label.begin(), label.end(), '_', ' ');
    Text(frame, label, {6, row_y + 4}, 0.35);
    for (const auto& e : r.events)
      if (e.kind == row->kind)
        cv::line(frame, {tx(e.t), row_y - 5}, {tx(e.t), row_y + 5}, row->color, 2);
  }
  const int axis_y = row_y + kTimelineRow / 2 + 4;
  cv::line(frame, {x0, axis_y}, {x1, axis_y}, kText, 1);
  double step = 1;
  for (double s : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0})
    if (end / s <= 10) {
      step = s;
      break;
    }
  for (double s = 0; s <= end + 1e-9; s += step) {
    cv::line(frame, {tx(s), axis_y}, {tx(s), axis_y + 4}, kText, 1);
    Text(frame, Fmt("%.0f", s), {tx(s) - 6, axis_y + 16}, 0.35);
  }
  Text(frame, "t [s]", {6, axis_y + 16}, 0.35);
  cv::line(frame, {tx(t), top}, {tx(t), axis_y}, kCursor, 1);
  return frame;
}

std::vector<size_t> ContactSheetFrames(size_t count, const ReplayOptions& options) {
  const size_t n = std::min<size_t>(static_cast<size_t>(options.sheet_frames), count);
  std::vector<size_t> picked;
  for (size_t k = 0; k < n; ++k) picked.push_back(n == 1 ? count - 1 : k * (count - 1) / (n - 1));
  return picked;
}

cv::Mat ContactSheet(const std::vector<cv::Mat>& frames, const std::vector<double>& times,
                     const ReplayOptions& options) {
  IMAGINAV_CHECK(!frames.empty() && frames.size() == times.size(), "frames with their times");
  const std::vector<size_t> picked = ContactSheetFrames(frames.size(), options);
  const size_t n = picked.size();
  const int cols = std::min<int>(options.sheet_columns, static_cast<int>(n));
  const int rows =
      static_cast<int>((n + static_cast<size_t>(cols) - 1) / static_cast<size_t>(cols));
  // Tiles at most 400 px wide, the sheet at most 1600.
  const double scale =
      std::min(1.0, std::min(400.0, 1600.0 / cols) / static_cast<double>(frames[0].cols));
  const cv::Size tile(static_cast<int>(frames[0].cols * scale),
                      static_cast<int>(frames[0].rows * scale));
  const int gap = 6, label = 18;
  cv::Mat sheet(rows * (tile.height + label + gap) + gap, cols * (tile.width + gap) + gap, CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (size_t k = 0; k < n; ++k) {
    const size_t i = picked[k];
    cv::Mat small;
    cv::resize(frames[i], small, tile, 0, 0, cv::INTER_AREA);
    const int cx = static_cast<int>(k % static_cast<size_t>(cols)),
              cy = static_cast<int>(k / static_cast<size_t>(cols));
    const int x = gap + cx * (tile.width + gap), y = gap + cy * (tile.height + label + gap);
    Text(sheet, Fmt("t = %.1f s", times[i]), {x, y + 13}, 0.45);
    small.copyTo(sheet(cv::Rect(x, y + label, tile.width, tile.height)));
  }
  return sheet;
}

}  // namespace imaginav::sim
