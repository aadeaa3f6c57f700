// A picture of one scan in its local window: tops and legs of the map, the beams, and the
// returns coloured by what they hit (table, chair, wall).
#pragma once

#include <opencv2/core.hpp>

#include "sensing/semantic_laser.h"

namespace imaginav::sensing {

// `half_size` is half the side of the square window around the robot [m].
cv::Mat RenderScene(const world::Map& map, const Scan& scan, double half_size = 2.5,
                    double pixels_per_meter = 100.0);

}  // namespace imaginav::sensing
