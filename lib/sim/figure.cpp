#include "sim/figure.h"

#include <opencv2/imgproc.hpp>

namespace imaginav::sim {

cv::Scalar AgentColor(const std::string& agent) {
  if (agent == "none") return {200, 60, 0};
  if (agent == "oracle") return {0, 160, 0};
  if (agent == "dilate") return {160, 0, 160};
  if (agent == "unet60") return {0, 140, 255};
  if (agent == "unet60ext") return {0, 200, 200};
  if (agent == "unet100") return {255, 120, 120};
  if (agent == "unet100ext") return {120, 60, 200};
  // Any other name: a colour derived from its characters.
  unsigned h = 2166136261u;
  for (char c : agent) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return {static_cast<double>(h & 0xff), static_cast<double>((h >> 8) & 0xff),
          static_cast<double>((h >> 16) & 0x7f)};
}

void DrawTrajectory(cv::Mat& img, const world::View& view,
                    const std::vector<TrajectorySample>& trajectory, const cv::Scalar& color) {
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

cv::Mat EpisodeFigure(const world::Map& map, const world::MapPath& path, const EpisodeResult& r) {
  const world::View view{map.extent(), 40.0};
  cv::Mat img = world::RenderMap(map, view, false);
  DrawCells(img, view, r.imagination, {200, 120, 255}, 0.5);
  for (size_t i = 1; i < r.global_path.size(); ++i)
    cv::line(img, view.ToPixel(r.global_path[i - 1]), view.ToPixel(r.global_path[i]),
             world::kPathColor, 1, cv::LINE_AA);
  for (const auto& g : path.goals) cv::circle(img, view.ToPixel(g), 6, world::kPathColor, -1);
  DrawTrajectory(img, view, r.trajectory, {200, 60, 0});
  DrawLegend(img, {{"trajectory", {200, 60, 0}},
                   {"under an object", {0, 0, 230}},
                   {"imagination (end)", {200, 120, 255}},
                   {"global path", world::kPathColor}});
  return img;
}

void DrawLegend(cv::Mat& img, const std::vector<std::pair<std::string, cv::Scalar>>& rows) {
  int y = 8;
  for (const auto& [label, color] : rows) {
    cv::rectangle(img, {8, y}, {26, y + 12}, color, cv::FILLED);
    cv::putText(img, label, {32, y + 11}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    y += 18;
  }
}

}  // namespace imaginav::sim
