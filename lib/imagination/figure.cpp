#include "imagination/figure.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/io.h"
#include "core/robot.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

cv::Mat MaskPanel(const Grid8& mask) {
  cv::Mat g = GridToImage(mask), bgr;
  g = 255 - (g > 0);
  cv::cvtColor(g, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat ProbabilityPanel(const GridF& p) {
  Grid8 q(p.width(), p.height(), p.resolution(), p.origin(), 0);
  for (size_t i = 0; i < q.size(); ++i)
    q.data()[i] = static_cast<unsigned char>(255.0f - 255.0f * std::clamp(p.data()[i], 0.f, 1.f));
  cv::Mat bgr;
  cv::cvtColor(GridToImage(q), bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat LabelPanel(const Grid8& labels) {
  const cv::Mat g = GridToImage(labels);
  cv::Mat out(g.rows, g.cols, CV_8UC3);
  const cv::Vec3b colors[sensing::kNumChannels] = {
      {170, 170, 170}, {255, 255, 255}, {90, 160, 0}, {0, 60, 220}, {200, 90, 0}};
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) out.at<cv::Vec3b>(r, c) = colors[g.at<unsigned char>(r, c)];
  return out;
}

cv::Mat ScanPanel(const Grid8& labels) {
  Grid8 hits = labels;
  for (auto& v : hits.data()) v = v >= sensing::kWall;
  return MaskPanel(hits);
}

cv::Mat FigureRow(const std::vector<std::pair<std::string, cv::Mat>>& panels, int scale) {
  const int title = 22, gap = 8;
  int width = gap, height = 0;
  for (const auto& p : panels) {
    width += p.second.cols * scale + gap;
    height = std::max(height, p.second.rows * scale);
  }
  cv::Mat out(height + title + gap, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int x = gap;
  for (const auto& [name, img] : panels) {
    cv::Mat big;
    cv::resize(img, big, cv::Size(img.cols * scale, img.rows * scale), 0, 0, cv::INTER_NEAREST);
    big.copyTo(out(cv::Rect(x, title, big.cols, big.rows)));
    cv::rectangle(out, cv::Rect(x - 1, title - 1, big.cols + 2, big.rows + 2), cv::Scalar(0, 0, 0));
    cv::putText(out, name, cv::Point(x, title - 6), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    x += big.cols + gap;
  }
  return out;
}

cv::Mat FigureGrid(const std::vector<std::pair<std::string, cv::Mat>>& panels, int columns,
                   int panel_px, double robot_theta) {
  IMAGINAV_CHECK(columns > 0 && panel_px > 0, "a grid has columns and a panel size");
  const int title = 22, gap = 10;
  std::vector<cv::Mat> rows;
  for (size_t first = 0; first < panels.size(); first += static_cast<size_t>(columns)) {
    const size_t last = std::min(panels.size(), first + static_cast<size_t>(columns));
    int height = 0;
    std::vector<cv::Mat> big;
    for (size_t i = first; i < last; ++i) {
      const cv::Mat& img = panels[i].second;
      const int scale = std::max(1, static_cast<int>(std::lround(panel_px / double(img.cols))));
      cv::Mat b;
      cv::resize(img, b, cv::Size(img.cols * scale, img.rows * scale), 0, 0, cv::INTER_NEAREST);
      if (std::isfinite(robot_theta)) {
        const int half = img.cols / 2;  // the robot's cell: (n/2, n/2), row 0 at the top
        const cv::Point2d c((half + 0.5) * scale, (img.rows - 1 - half + 0.5) * scale);
        const double r = RobotDescription{}.radius / sensing::kEgoResolution * scale;
        cv::circle(b, c, static_cast<int>(std::lround(r)), cv::Scalar(0, 140, 255), 2, cv::LINE_AA);
        cv::line(b, c, c + cv::Point2d(std::cos(robot_theta), -std::sin(robot_theta)) * (2.2 * r),
                 cv::Scalar(0, 140, 255), 2, cv::LINE_AA);
      }
      height = std::max(height, b.rows);
      big.push_back(b);
    }
    int width = gap;
    for (const auto& b : big) width += b.cols + gap;
    cv::Mat row(height + title + gap, width, CV_8UC3, cv::Scalar(255, 255, 255));
    int x = gap;
    for (size_t k = 0; k < big.size(); ++k) {
      big[k].copyTo(row(cv::Rect(x, title, big[k].cols, big[k].rows)));
      cv::rectangle(row, cv::Rect(x - 1, title - 1, big[k].cols + 2, big[k].rows + 2),
                    cv::Scalar(0, 0, 0));
      cv::putText(row, panels[first + k].first, cv::Point(x, title - 6), cv::FONT_HERSHEY_SIMPLEX,
                  0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      x += big[k].cols + gap;
    }
    rows.push_back(row);
  }
  return StackRows(rows);
}

cv::Mat StackRows(const std::vector<cv::Mat>& rows) {
  int width = 0, height = 0;
  for (const auto& r : rows) {
    width = std::max(width, r.cols);
    height += r.rows;
  }
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int y = 0;
  for (const auto& r : rows) {
    r.copyTo(out(cv::Rect(0, y, r.cols, r.rows)));
    y += r.rows;
  }
  return out;
}

}  // namespace imaginav::imagination
