#include "sim/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace imaginav::sim {

namespace {

// The agents every experiment knows, in the order of the palette and markers below.
int KnownAgent(const std::string& agent) {
  static const char* const kKnown[] = {"none",      "oracle",  "dilate",    "unet60",
                                       "unet60ext", "unet100", "unet100ext"};
  for (int i = 0; i < 7; ++i)
    if (agent == kKnown[i]) return i;
  return -1;
}

unsigned NameHash(const std::string& agent) {
  unsigned h = 2166136261u;
  for (char c : agent) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return h;
}

}  // namespace

cv::Scalar AgentColor(const std::string& agent) {
  // Okabe and Ito's palette (BGR): black, bluish green, reddish purple, orange, vermillion, sky
  // blue, blue; distinguishable with the common colour-vision deficiencies.
  static const cv::Scalar kPalette[] = {{0, 0, 0},     {115, 158, 0}, {167, 121, 204},
                                        {0, 159, 230}, {0, 94, 213},  {233, 180, 86},
                                        {178, 114, 0}};
  const int k = KnownAgent(agent);
  // Any other name: a palette colour derived from its characters (its marker tells it apart).
  return kPalette[k >= 0 ? k : static_cast<int>(NameHash(agent) % 7)];
}

int AgentMarker(const std::string& agent) {
  // gnuplot point types: open circle, filled circle, open square, open triangle, filled
  // triangle, open diamond, filled diamond; then the crosses and the inverted triangles.
  static const int kMarkers[] = {6, 7, 4, 8, 9, 12, 13, 1, 2, 10, 11, 3, 5};
  const int k = KnownAgent(agent);
  return kMarkers[k >= 0 ? k : 7 + static_cast<int>(NameHash(agent) % 6)];
}

void DrawTrajectory(cv::Mat& img, const world::View& view, const std::vector<Cycle>& trajectory,
                    const cv::Scalar& color) {
  for (size_t i = 1; i < trajectory.size(); ++i) {
    const bool under = trajectory[i - 1].under_object || trajectory[i].under_object;
    cv::line(img, view.ToPixel(trajectory[i - 1].pose.position()),
             view.ToPixel(trajectory[i].pose.position()), under ? cv::Scalar(0, 0, 230) : color,
             under ? 4 : 2, cv::LINE_AA);
  }
}

void DrawCells(cv::Mat& img, const world::View& view, const Grid8& cells, const cv::Scalar& color,
               double alpha) {
  cv::Mat layer = img.clone();
  const double h = cells.resolution() / 2;
  for (int iy = 0; iy < cells.height(); ++iy)
    for (int ix = 0; ix < cells.width(); ++ix) {
      if (!cells.at(ix, iy)) continue;
      const Point2 c = cells.CellCenter(ix, iy);
      cv::rectangle(layer, view.ToPixel(c + Point2(-h, -h)), view.ToPixel(c + Point2(h, h)), color,
                    cv::FILLED);
    }
  cv::addWeighted(layer, alpha, img, 1.0 - alpha, 0.0, img);
}

std::string EpisodeTitle(const std::string& map, const std::string& path, const std::string& agent,
                         const EpisodeResult& r) {
  std::string reason = EndReasonName(r.reason);
  std::replace(reason.begin(), reason.end(), '_', ' ');
  const Pose2 end = r.trajectory.empty() ? r.start : r.trajectory.back().pose;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s after %.1f s; final pose (%.2f, %.2f, %.0f deg)",
                reason.c_str(), r.duration, end.x, end.y, end.theta * 180.0 / M_PI);
  return map + " " + path + (agent.empty() ? "" : ", " + agent) + ": " + buf;
}

cv::Mat EpisodeFigure(const world::Map& map, const world::MapPath& path, const EpisodeResult& r,
                      const std::string& agent) {
  const world::View view{map.extent(), 40.0};
  cv::Mat img = world::RenderMap(map, view, false);
  const cv::Scalar imagination(200, 120, 255), trajectory(200, 60, 0);
  DrawCells(img, view, r.imagination, imagination, 0.5);
  for (size_t i = 1; i < r.global_path.size(); ++i)
    cv::line(img, view.ToPixel(r.global_path[i - 1]), view.ToPixel(r.global_path[i]),
             world::kPathColor, 1, cv::LINE_AA);
  DrawTrajectory(img, view, r.trajectory, trajectory);
  for (const auto& g : path.goals) world::DrawGoal(img, view, g);
  world::DrawStart(
      img, view,
      r.trajectory.empty() ? path.start.position() : r.trajectory.front().pose.position());
  // Only what is drawn: the imagination and the under-object stretches may be empty.
  std::vector<world::LegendRow> legend = {{"trajectory", trajectory, world::LegendMark::kLine}};
  if (std::any_of(r.trajectory.begin(), r.trajectory.end(),
                  [](const Cycle& t) { return t.under_object; }))
    legend.push_back({"under an object", cv::Scalar(0, 0, 230), world::LegendMark::kLine});
  if (std::any_of(r.imagination.data().begin(), r.imagination.data().end(),
                  [](unsigned char c) { return c != 0; }))
    legend.push_back({"imagination at the end", imagination});
  if (r.global_path.size() > 1)
    legend.push_back({"last global path", world::kPathColor, world::LegendMark::kLine});
  legend.push_back({"start", world::kStartColor, world::LegendMark::kSquare});
  legend.push_back({"goal", world::kGoalColor, world::LegendMark::kDisc});
  for (auto& row : world::MapLegend(map)) legend.push_back(row);
  world::DrawScaleBar(img, view);
  const cv::Mat figure = world::WithLegend(img, legend);
  // The title on one line when it fits the figure's width, else on two (the outcome, then the
  // final pose), each made smaller when it still does not fit.
  const std::string title = EpisodeTitle(map.name(), path.name, agent, r);
  const int font = cv::FONT_HERSHEY_SIMPLEX, room = figure.cols - 16;
  auto width = [&](const std::string& text, double scale) {
    int base = 0;
    return cv::getTextSize(text, font, scale, 1, &base).width;
  };
  std::vector<std::string> lines = {title};
  const size_t split = title.rfind("; ");
  if (width(title, 0.6) > room && split != std::string::npos)
    lines = {title.substr(0, split), title.substr(split + 2)};
  const int line_h = 26, top = 8 + line_h * static_cast<int>(lines.size());
  cv::Mat titled(figure.rows + top, figure.cols, figure.type(), cv::Scalar(255, 255, 255));
  figure.copyTo(titled(cv::Rect(0, top, figure.cols, figure.rows)));
  for (size_t i = 0; i < lines.size(); ++i) {
    const double scale = std::min(0.6, 0.6 * room / std::max(1, width(lines[i], 0.6)));
    cv::putText(titled, lines[i], {8, 23 + line_h * static_cast<int>(i)}, font, scale,
                cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
  return titled;
}

cv::Mat EpisodeCrop(const world::Map& map, const world::MapPath& path,
                    const std::vector<Cycle>& trajectory, const std::string& caption,
                    double margin) {
  const world::View view{map.extent(), 40.0};
  cv::Mat img = world::RenderMap(map, view, false);
  DrawTrajectory(img, view, trajectory, cv::Scalar(200, 60, 0));
  for (const auto& g : path.goals) world::DrawGoal(img, view, g);
  const Point2 start =
      trajectory.empty() ? path.start.position() : trajectory.front().pose.position();
  world::DrawStart(img, view, start);
  // What the crop holds: the start, the goals and every pose, with the margin.
  double x0 = start.x(), x1 = start.x(), y0 = start.y(), y1 = start.y();
  auto hold = [&](const Point2& p) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  };
  for (const auto& g : path.goals) hold(g);
  for (const auto& t : trajectory) hold(t.pose.position());
  const cv::Point2d a = view.ToPixel(Point2(x0 - margin, y1 + margin)),
                    b = view.ToPixel(Point2(x1 + margin, y0 - margin));
  const cv::Rect all(0, 0, img.cols, img.rows);
  const cv::Rect crop =
      cv::Rect(cv::Point(static_cast<int>(std::floor(a.x)), static_cast<int>(std::floor(a.y))),
               cv::Point(static_cast<int>(std::ceil(b.x)), static_cast<int>(std::ceil(b.y)))) &
      all;
  // At least 320 px wide where the map allows: more of the room rather than blank paper.
  cv::Rect wide = crop;
  if (wide.width < 320 && wide.area() > 0) {
    wide.x -= (320 - wide.width) / 2;
    wide.width = 320;
    wide &= all;
  }
  const cv::Mat part = wide.area() > 0 ? img(wide) : img;
  const int width = std::max(part.cols, 320);
  cv::Mat out(part.rows + 28, width, img.type(), cv::Scalar(255, 255, 255));
  part.copyTo(out(cv::Rect(0, 28, part.cols, part.rows)));
  int base = 0;
  const int text = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &base).width;
  const double scale = std::min(0.5, 0.5 * (width - 12) / std::max(1, text));
  cv::putText(out, caption, {6, 19}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(20, 20, 20), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace imaginav::sim
