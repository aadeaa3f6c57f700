#include "core/distance.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace imaginav {

GridF DistanceToSetCells(const Grid8& set) {
  // Grid2D and cv::Mat are both row-major (row = y), so the cells map one to one.
  cv::Mat outside(set.height(), set.width(), CV_8UC1);
  const unsigned char* in = set.data().data();
  for (size_t i = 0; i < set.size(); ++i) outside.data[i] = in[i] ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(outside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  GridF out(set.width(), set.height(), set.resolution(), set.origin(), 0.f);
  for (int iy = 0; iy < set.height(); ++iy)
    std::copy_n(dist.ptr<float>(iy), set.width(),
                out.data().data() + static_cast<size_t>(iy) * set.width());
  return out;
}

}  // namespace imaginav
