#include "imagination/metrics.h"

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

void Confusion::Add(const std::vector<std::uint8_t>& predicted,
                    const std::vector<std::uint8_t>& truth) {
  IMAGINAV_CHECK(predicted.size() == truth.size(), "prediction and truth differ in size");
  for (size_t i = 0; i < truth.size(); ++i) {
    const bool p = predicted[i] != 0, t = truth[i] != 0;
    tp += p && t;
    fp += p && !t;
    fn += !p && t;
    tn += !p && !t;
  }
}

std::vector<std::uint8_t> DilatedHits(const std::vector<std::uint8_t>& labels, int size,
                                      int radius) {
  cv::Mat hits(size, size, CV_8UC1);
  for (int i = 0; i < size * size; ++i)
    hits.data[i] = labels[i] == sensing::kChair || labels[i] == sensing::kTable;
  if (radius > 0) {
    // The exact disk: every cell whose centre lies within `radius` cells of a hit.
    cv::Mat disk(2 * radius + 1, 2 * radius + 1, CV_8UC1);
    for (int y = -radius; y <= radius; ++y)
      for (int x = -radius; x <= radius; ++x)
        disk.at<unsigned char>(y + radius, x + radius) = x * x + y * y <= radius * radius;
    cv::dilate(hits, hits, disk, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  return std::vector<std::uint8_t>(hits.data, hits.data + size * size);
}

}  // namespace imaginav::imagination
