#include "core/distance.h"

#include <opencv2/imgproc.hpp>

namespace imaginav {

GridF DistanceToSetCells(const Grid8& set) {
  cv::Mat outside(set.height(), set.width(), CV_8UC1);
  for (int iy = 0; iy < set.height(); ++iy)
    for (int ix = 0; ix < set.width(); ++ix)
      outside.at<unsigned char>(iy, ix) = set.at(ix, iy) ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(outside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  GridF out(set.width(), set.height(), set.resolution(), set.origin(), 0.f);
  for (int iy = 0; iy < set.height(); ++iy)
    for (int ix = 0; ix < set.width(); ++ix) out.at(ix, iy) = dist.at<float>(iy, ix);
  return out;
}

}  // namespace imaginav
